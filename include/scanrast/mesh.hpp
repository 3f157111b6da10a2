#pragma once
// Indexed triangle meshes (32-bit indices, counter-clockwise front faces)
// and the generators the examples and benchmark scenes use.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "error.hpp"
#include "program.hpp"

namespace scanrast {

// A user attribute: `size` floats (1 to 4) per vertex, vertex i's at
// values[size i ...].
struct VertexAttribute {
    int size = 4;
    std::vector<float> values;
};

struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;      // one per position (may be empty when drawn unlit)
    std::vector<glm::vec3> colours;      // optional: one per position, used when lighting is off
    std::vector<std::uint32_t> indices;  // a triangle list
    // Read by user programs (program.hpp), each optional (empty), else one per position:
    std::vector<float> alphas;                // colour alpha (1 where empty)
    std::vector<glm::vec2> texcoords;         // texture coordinates
    std::vector<VertexAttribute> attributes;  // up to max_attributes of 1-4 floats

    std::size_t vertex_count() const noexcept { return positions.size(); }
    std::size_t triangle_count() const noexcept { return indices.size() / 3; }
};

// The errors for a bad index list: one message each, whichever path or
// entry point (validate, draw_indexed, the fast path's binning) finds it.
inline error index_count_error(std::size_t count) {
    return error("mesh index count " + std::to_string(count) + " is not a multiple of 3");
}
inline error index_error(std::uint32_t index, std::size_t position, std::size_t vertex_count) {
    return error("mesh index " + std::to_string(index) + " at position " + std::to_string(position) +
                 " is out of range (vertex count " + std::to_string(vertex_count) + ")");
}

// Throws index_count_error or, for the first index at or past vertex_count,
// index_error.
inline void validate_indices(std::span<const std::uint32_t> indices, std::size_t vertex_count) {
    if (indices.size() % 3 != 0) throw index_count_error(indices.size());
    // The largest index first (a loop that vectorises); the position of a bad one only if there is one.
    std::uint32_t largest = 0;
    for (const std::uint32_t i : indices) largest = i > largest ? i : largest;
    if (indices.empty() || largest < vertex_count) return;
    for (std::size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= vertex_count) throw index_error(indices[i], i, vertex_count);
}

// Everything validate() checks except the index values (which the fast
// path checks while it reads them anyway).
inline void validate_structure(const Mesh& mesh, bool need_normals = true) {
    const std::size_t n = mesh.positions.size();
    if (mesh.indices.size() % 3 != 0) throw index_count_error(mesh.indices.size());
    if (n > 0xffffffffu) throw error("mesh has more than 2^32 - 1 vertices");
    if ((need_normals || !mesh.normals.empty()) && mesh.normals.size() != n)
        throw error("mesh has " + std::to_string(mesh.normals.size()) + " normals for " + std::to_string(n) +
                    " positions");
    const auto check_count = [n](std::size_t count, const char* what) {
        if (count != 0 && count != n)
            throw error("mesh has " + std::to_string(count) + " " + what + " for " + std::to_string(n) + " positions");
    };
    check_count(mesh.colours.size(), "colours");
    check_count(mesh.alphas.size(), "alphas");
    check_count(mesh.texcoords.size(), "texture coordinates");
    if (mesh.attributes.size() > std::size_t(max_attributes))
        throw error("mesh has " + std::to_string(mesh.attributes.size()) + " attributes, more than " +
                    std::to_string(max_attributes));
    for (std::size_t k = 0; k < mesh.attributes.size(); ++k) {
        const VertexAttribute& a = mesh.attributes[k];
        if (a.size < 1 || a.size > 4)
            throw error("mesh attribute " + std::to_string(k) + " has size " + std::to_string(a.size) +
                        " (1 to 4 floats per vertex)");
        if (a.values.size() != std::size_t(a.size) * n)
            throw error("mesh attribute " + std::to_string(k) + " has " + std::to_string(a.values.size()) +
                        " values for " + std::to_string(n) + " positions of " + std::to_string(a.size));
    }
}

// Throws scanrast::error, naming what is wrong and where, for a mesh that
// cannot be drawn: an index count that is not a multiple of 3, an index at
// or past the vertex count (the first one, with its position in the index
// list), normals or colours whose count differs from the positions'.
// `need_normals`: lighting is on, so normals must be present.
inline void validate(const Mesh& mesh, bool need_normals = true) {
    validate_structure(mesh, need_normals);
    validate_indices(mesh.indices, mesh.positions.size());
}

// The UV sphere of the benchmark scenes: vertex (i, j) for i = 0..stacks,
// j = 0..slices at theta = pi i / stacks, phi = 2 pi j / slices,
// n = (sin theta cos phi, cos theta, -sin theta sin phi), p = r n; per quad
// the triangles (a, b, a + 1) and (a + 1, b, b + 1), counter-clockwise seen
// from outside. The degenerate triangles at the poles stay in. Computed in
// double, stored as float.
inline Mesh uv_sphere(int stacks, int slices, double radius = 1.0) {
    if (stacks < 1 || slices < 1) throw error("uv_sphere needs stacks >= 1 and slices >= 1");
    if (double(stacks + 1) * double(slices + 1) > 2.0e9) throw error("uv_sphere is too large");
    Mesh m;
    const std::size_t nv = std::size_t(stacks + 1) * std::size_t(slices + 1);
    m.positions.reserve(nv);
    m.normals.reserve(nv);
    for (int i = 0; i <= stacks; ++i) {
        const double theta = std::numbers::pi * i / stacks;
        for (int j = 0; j <= slices; ++j) {
            const double phi = 2.0 * std::numbers::pi * j / slices;
            const double nx = std::sin(theta) * std::cos(phi);
            const double ny = std::cos(theta);
            const double nz = -std::sin(theta) * std::sin(phi);
            m.normals.emplace_back(float(nx), float(ny), float(nz));
            m.positions.emplace_back(float(radius * nx), float(radius * ny), float(radius * nz));
        }
    }
    m.indices.reserve(std::size_t(stacks) * std::size_t(slices) * 6);
    for (int i = 0; i < stacks; ++i) {
        for (int j = 0; j < slices; ++j) {
            const std::uint32_t a = std::uint32_t(i) * std::uint32_t(slices + 1) + std::uint32_t(j);
            const std::uint32_t b = a + std::uint32_t(slices) + 1;
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    }
    return m;
}

// A planar quad from four corners in counter-clockwise order (seen from the
// side its normal points to), as the two triangles (0, 1, 2) and (0, 2, 3).
inline Mesh quad(glm::vec3 c0, glm::vec3 c1, glm::vec3 c2, glm::vec3 c3) {
    Mesh m;
    m.positions = {c0, c1, c2, c3};
    const glm::vec3 n = glm::normalize(glm::cross(c1 - c0, c2 - c0));
    m.normals.assign(4, n);
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

// Appends `b` to `a` (indices rebased).
inline void append(Mesh& a, const Mesh& b) {
    const auto base = std::uint32_t(a.positions.size());
    if (!a.colours.empty() || !b.colours.empty()) {
        a.colours.resize(a.positions.size(), glm::vec3(1.0f));
        if (b.colours.empty())
            a.colours.insert(a.colours.end(), b.positions.size(), glm::vec3(1.0f));
        else
            a.colours.insert(a.colours.end(), b.colours.begin(), b.colours.end());
    }
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
    for (std::uint32_t i : b.indices) a.indices.push_back(base + i);
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
