// Meshes (mesh.hpp): what validate_structure and validate refuse, and the
// meshes uv_sphere, quad and append build. How draw() refuses a bad mesh is
// in pipeline_test.cpp.

#include <doctest/doctest.h>

#include "support/check.hpp"

#include <scanrast/error.hpp>
#include <scanrast/mesh.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace {

using scanrast::Mesh;
using test_support::contains;
using test_support::error_message;

Mesh unit_quad() { return scanrast::quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}); }

}  // namespace

TEST_CASE("validate_structure: index count, normal and colour counts; not the index values") {
    Mesh m = unit_quad();
    CHECK_NOTHROW(scanrast::validate_structure(m));
    CHECK_NOTHROW(scanrast::validate(m));
    CHECK(error_message([&] { scanrast::validate_structure(Mesh{}); }).empty());  // empty is drawable

    m.indices.push_back(1);
    CHECK(
        contains(error_message([&] { scanrast::validate_structure(m); }), "mesh index count 7 is not a multiple of 3"));
    m = unit_quad();
    m.normals.pop_back();
    CHECK(contains(error_message([&] { scanrast::validate_structure(m); }), "mesh has 3 normals for 4 positions"));
    m.normals.clear();
    CHECK(contains(error_message([&] { scanrast::validate_structure(m); }), "0 normals for 4 positions"));
    CHECK_NOTHROW(scanrast::validate_structure(m, false));  // unlit: no normals is fine...
    m.normals.assign(5, glm::vec3(0, 0, 1));
    CHECK(contains(error_message([&] { scanrast::validate_structure(m, false); }), "5 normals for 4 positions"));
    m = unit_quad();
    m.colours.assign(3, glm::vec3(1.0f));
    CHECK(contains(error_message([&] { scanrast::validate_structure(m); }), "mesh has 3 colours for 4 positions"));
    m.colours.assign(4, glm::vec3(1.0f));
    CHECK_NOTHROW(scanrast::validate_structure(m));
    // The arrays programs read: alphas, texture coordinates, attributes of 1 to 4 floats, at most 8.
    m.alphas.assign(5, 1.0f);
    CHECK(contains(error_message([&] { scanrast::validate_structure(m); }), "mesh has 5 alphas for 4 positions"));
    m.alphas.assign(4, 0.5f);
    m.texcoords.assign(2, glm::vec2(0.0f));
    CHECK(contains(error_message([&] { scanrast::validate_structure(m); }),
                   "mesh has 2 texture coordinates for 4 positions"));
    m.texcoords.assign(4, glm::vec2(0.0f));
    CHECK_NOTHROW(scanrast::validate_structure(m));
    m.attributes = {{0, {}}};
    CHECK(contains(error_message([&] { scanrast::validate_structure(m); }),
                   "mesh attribute 0 has size 0 (1 to 4 floats per vertex)"));
    m.attributes = {{2, std::vector<float>(8)}, {5, std::vector<float>(20)}};
    CHECK(contains(error_message([&] { scanrast::validate_structure(m); }), "mesh attribute 1 has size 5"));
    m.attributes = {{2, std::vector<float>(8)}, {3, std::vector<float>(11)}};
    CHECK(contains(error_message([&] { scanrast::validate_structure(m); }),
                   "mesh attribute 1 has 11 values for 4 positions of 3"));
    m.attributes.assign(9, {1, std::vector<float>(4)});
    CHECK(contains(error_message([&] { scanrast::validate_structure(m); }), "mesh has 9 attributes, more than 8"));
    m.attributes.assign(8, {4, std::vector<float>(16)});
    CHECK_NOTHROW(scanrast::validate_structure(m));

    // Index values are validate()'s: the first index out of range, its position and the vertex count.
    m = unit_quad();
    m.indices = {0, 1, 2, 0, 2, 4, 9, 1, 2};
    CHECK_NOTHROW(scanrast::validate_structure(m));
    const std::string what = error_message([&] { scanrast::validate(m); });
    CHECK(contains(what, "mesh index 4 at position 5"));
    CHECK(contains(what, "vertex count 4"));
    CHECK(!contains(what, "index 9"));
    CHECK(what == std::string(scanrast::index_error(4, 5, 4).what()));
    m.indices = {0, 1, 2, 3, 3, 4294967295u};
    CHECK(contains(error_message([&] { scanrast::validate(m); }), "mesh index 4294967295 at position 5"));
    // The structure is checked first.
    m.indices.push_back(0);
    CHECK(contains(error_message([&] { scanrast::validate(m); }), "index count 7"));
}

TEST_CASE("uv_sphere: (stacks + 1)(slices + 1) vertices on the sphere, 2 stacks slices triangles") {
    // Pairs, not structured bindings: clang 14 cannot capture those in CAPTURE's lambda.
    for (const std::pair<int, int>& s : {std::pair{1, 1}, std::pair{2, 3}, std::pair{4, 8}, std::pair{17, 5}}) {
        const int stacks = s.first, slices = s.second;
        CAPTURE(stacks);
        CAPTURE(slices);
        const double r = 0.5 + stacks;
        const Mesh m = scanrast::uv_sphere(stacks, slices, r);
        const std::size_t nv = std::size_t(stacks + 1) * std::size_t(slices + 1);
        CHECK(m.vertex_count() == nv);
        CHECK(m.normals.size() == nv);
        CHECK(m.colours.empty());
        CHECK(m.triangle_count() == std::size_t(2 * stacks * slices));
        CHECK(m.indices.size() == std::size_t(6 * stacks * slices));
        CHECK_NOTHROW(scanrast::validate(m));
        for (std::size_t i = 0; i < nv; ++i) {
            CHECK_NEAR(glm::length(glm::dvec3(m.normals[i])), 1.0, 1e-6);
            CHECK_NEAR3(m.positions[i], glm::dvec3(m.normals[i]) * r, 1e-5 * r);
        }
        // Vertex (i, j) is at theta = pi i / stacks from the +y pole: the first row at +y, the last at -y.
        CHECK_NEAR3(m.positions.front(), glm::dvec3(0, r, 0), 1e-5 * r);
        CHECK_NEAR3(m.positions.back(), glm::dvec3(0, -r, 0), 1e-5 * r);
        // Every vertex is used.
        const std::set<std::uint32_t> used(m.indices.begin(), m.indices.end());
        CHECK(used.size() == nv);
    }
    // Triangles away from the poles are counter-clockwise seen from outside: their normal points outwards.
    const Mesh m = scanrast::uv_sphere(6, 9);
    int outward = 0, inward = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const glm::dvec3 a(m.positions[m.indices[3 * t]]), b(m.positions[m.indices[3 * t + 1]]),
            c(m.positions[m.indices[3 * t + 2]]);
        const glm::dvec3 n = glm::cross(b - a, c - a);
        if (glm::length(n) < 1e-9) continue;  // the degenerate triangles at the poles
        (glm::dot(n, a + b + c) > 0.0 ? outward : inward) += 1;
    }
    CHECK(outward == 2 * 6 * 9 - 2 * 9);
    CHECK(inward == 0);
    CHECK_THROWS_AS(scanrast::uv_sphere(0, 4), scanrast::error);
    CHECK_THROWS_AS(scanrast::uv_sphere(4, -1), scanrast::error);
    CHECK_THROWS_AS(scanrast::uv_sphere(100000, 100000), scanrast::error);
}

TEST_CASE("quad and append: two triangles with the face normal; append rebases indices and fills colours") {
    const Mesh q = scanrast::quad({0, 0, 0}, {2, 0, 0}, {2, 0, -3}, {0, 0, -3});
    CHECK(q.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
    for (const glm::vec3 n : q.normals) CHECK_NEAR3(n, glm::dvec3(0, 1, 0), 1e-7);

    Mesh a = unit_quad();
    Mesh b = scanrast::uv_sphere(2, 3);
    b.colours.assign(b.positions.size(), glm::vec3(0.5f, 0.25f, 0.0f));
    scanrast::append(a, b);
    CHECK(a.vertex_count() == 4 + b.vertex_count());
    CHECK(a.normals.size() == a.vertex_count());
    REQUIRE(a.indices.size() == 6 + b.indices.size());
    for (std::size_t i = 0; i < b.indices.size(); ++i) CHECK(a.indices[6 + i] == b.indices[i] + 4);
    // The quad had no colours: white for its vertices, b's own for b's.
    REQUIRE(a.colours.size() == a.vertex_count());
    CHECK(a.colours[0] == glm::vec3(1.0f));
    CHECK(a.colours[3] == glm::vec3(1.0f));
    CHECK(a.colours[4] == glm::vec3(0.5f, 0.25f, 0.0f));
    CHECK_NOTHROW(scanrast::validate(a));
    // Neither with colours: none after.
    Mesh c = unit_quad();
    scanrast::append(c, unit_quad());
    CHECK(c.colours.empty());
    CHECK(c.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7});
}
