#pragma once
// The vertex stage: model-view transform to eye space, the normal matrix,
// lighting in eye space, projection to clip space.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "detail/numeric.hpp"
#include "lighting.hpp"
#include "material.hpp"
#include "mesh.hpp"
#include "program.hpp"

namespace scanrast {

// What the vertex stage hands on: the clip-space position and the
// attributes interpolated across the triangle.
struct ClipVertex {
    glm::vec4 position{0.0f, 0.0f, 0.0f, 1.0f};  // clip space
    glm::vec4 colour{1.0f};                      // lit (or given) RGBA
    glm::vec3 eye_position{0.0f};                // for per-fragment lighting
    glm::vec3 eye_normal{0.0f};
    std::array<float, max_varyings> varyings{};  // a user program's (program.hpp)
};

// The point a fraction t of the way from a to b, every attribute alike.
inline ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, float t) noexcept {
    ClipVertex c{a.position + t * (b.position - a.position), a.colour + t * (b.colour - a.colour),
                 a.eye_position + t * (b.eye_position - a.eye_position),
                 a.eye_normal + t * (b.eye_normal - a.eye_normal)};
    for (std::size_t k = 0; k < c.varyings.size(); ++k)
        c.varyings[k] = a.varyings[k] + t * (b.varyings[k] - a.varyings[k]);
    return c;
}

struct Transform {
    glm::mat4 model{1.0f};
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
};

// The normal matrix: the inverse transpose of the model-view's upper 3x3,
// which keeps normals perpendicular to surfaces under non-uniform scaling.
inline glm::mat3 normal_matrix(const glm::mat4& model_view) noexcept {
    return glm::transpose(glm::inverse(glm::mat3(model_view)));
}

// A unit normal, or the zero vector for a NaN, infinite or zero-length one
// (which lighting then treats as receiving no directional light). Scaled by
// its largest component first, so that no finite length over- or underflows.
inline glm::vec3 unit_or_zero(glm::vec3 n) noexcept {
    const float m = std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)});
    if (!(m > 0.0f) || !std::isfinite(m)) return glm::vec3(0.0f);
    const glm::vec3 s = n / m;
    return s / std::sqrt(glm::dot(s, s));
}

// The clip-space position M p of a point, computed so that it is the same
// on every path and with or without fused multiply-add: each product of two
// floats is exact in double, and the sums are taken in a fixed order. Coverage
// depends on these bits, so the fast path computes them the same way, and
// the rounding to float is pinned (see detail::to_float_pinned).
inline glm::vec4 transform_point(const glm::mat4& m, glm::vec3 p) noexcept {
    const double x = p.x, y = p.y, z = p.z;
    glm::vec4 r;
    for (int i = 0; i < 4; ++i)
        r[i] = detail::to_float_pinned(((double(m[0][i]) * x + double(m[1][i]) * y) + double(m[2][i]) * z) +
                                       double(m[3][i]));
    return r;
}

// The matrices of one draw, combined once.
struct VertexTransform {
    glm::mat4 model_view;
    glm::mat3 normal;
    glm::mat4 model_view_projection;

    explicit VertexTransform(const Transform& t)
        : model_view(t.view * t.model),
          normal(normal_matrix(t.view * t.model)),
          model_view_projection(t.projection * (t.view * t.model)) {}
};

// How the vertex stage colours vertices: lit by `environment` with
// `material`, or (lighting off) with the mesh's vertex colours, or the
// material's diffuse colour where the mesh has none.
struct VertexShading {
    bool lighting = true;
    const Material* material = nullptr;
    LightingEnvironment environment{};
};

// One vertex through the stage.
inline ClipVertex shade_vertex(const VertexTransform& t, const VertexShading& s, glm::vec3 position, glm::vec3 normal,
                               glm::vec3 unlit_colour) noexcept {
    ClipVertex out;
    const glm::vec4 eye = t.model_view * glm::vec4(position, 1.0f);
    out.eye_position = glm::vec3(eye);
    out.eye_normal = unit_or_zero(t.normal * normal);
    out.position = transform_point(t.model_view_projection, position);
    out.colour = glm::vec4(s.lighting ? illuminate(s.environment, *s.material, out.eye_position, out.eye_normal)
                                      : detail::saturate(unlit_colour),
                           s.lighting ? s.material->alpha : 1.0f);
    return out;
}

// The vertex stage over a whole mesh: out[i] is vertex i. The mesh must be
// valid (see validate(Mesh)); with lighting on, s.material must be set.
inline void vertex_stage(const Mesh& mesh, const Transform& transform, const VertexShading& s,
                         std::vector<ClipVertex>& out) {
    const VertexTransform t(transform);
    out.resize(mesh.positions.size());
    const glm::vec3 fallback = s.material ? s.material->diffuse : glm::vec3(1.0f);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 n = mesh.normals.empty() ? glm::vec3(0.0f) : mesh.normals[i];
        const glm::vec3 c = mesh.colours.empty() ? fallback : mesh.colours[i];
        out[i] = shade_vertex(t, s, mesh.positions[i], n, c);
    }
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
