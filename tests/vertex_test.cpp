// The vertex stage (vertex.hpp): the model-view and projection transforms,
// the normal matrix, normal normalisation and per-vertex lighting.
//
// Expected transforms are evaluated in double precision in this file from
// the same float matrices; expected colours come from the lighting equations
// by hand (in the comments) or from illuminate() at the expected eye-space
// point and normal.

#include <doctest/doctest.h>

#include "support/check.hpp"

#include <scanrast/light.hpp>
#include <scanrast/lighting.hpp>
#include <scanrast/material.hpp>
#include <scanrast/mesh.hpp>
#include <scanrast/vertex.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace {

using scanrast::ClipVertex;
using scanrast::Light;
using scanrast::LightingEnvironment;
using scanrast::LightingModel;
using scanrast::Material;
using scanrast::Mesh;
using scanrast::Transform;
using scanrast::VertexShading;
using scanrast::VertexTransform;

constexpr double tol = 1e-5;
constexpr float qnan = std::numeric_limits<float>::quiet_NaN();
constexpr float infinity = std::numeric_limits<float>::infinity();
constexpr std::array<LightingModel, 2> models{LightingModel::phong, LightingModel::opengl};

const char* model_name(LightingModel m) { return m == LightingModel::phong ? "phong" : "opengl"; }

glm::dvec3 d(glm::vec3 v) { return glm::dvec3(v); }

bool all_finite(glm::vec4 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// A model, view and projection with rotation, non-uniform scale and
// translation in them, and a perspective projection.
Transform test_transform() {
    Transform t;
    t.model = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, -1.0f, 2.0f)) *
              glm::rotate(glm::mat4(1.0f), glm::radians(35.0f), glm::normalize(glm::vec3(1.0f, 2.0f, 0.5f))) *
              glm::scale(glm::mat4(1.0f), glm::vec3(1.5f, 0.75f, 2.0f));
    t.view = glm::lookAt(glm::vec3(2.0f, 3.0f, 9.0f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    t.projection = glm::perspective(glm::radians(50.0f), 1.25f, 0.5f, 40.0f);
    return t;
}

// The expected eye-space normal: normalize((M_mv^-1)^T n), in double.
glm::dvec3 expected_eye_normal(const Transform& t, glm::vec3 n) {
    const glm::dmat3 mv = glm::dmat3(glm::dmat4(t.view) * glm::dmat4(t.model));
    return glm::normalize(glm::transpose(glm::inverse(mv)) * d(n));
}

glm::dvec4 expected_eye(const Transform& t, glm::vec3 p) {
    return glm::dmat4(t.view) * glm::dmat4(t.model) * glm::dvec4(d(p), 1.0);
}

glm::dvec4 expected_clip(const Transform& t, glm::vec3 p) {
    return glm::dmat4(t.projection) * glm::dmat4(t.view) * glm::dmat4(t.model) * glm::dvec4(d(p), 1.0);
}

// Tolerance for a transformed coordinate: 1e-5 relative to its size.
double rel(double x) { return 1e-5 * (1.0 + std::abs(x)); }

Material shiny() {
    Material m;
    m.ambient = {0.2f, 0.15f, 0.1f};
    m.diffuse = {0.7f, 0.5f, 0.3f};
    m.specular = {0.6f, 0.6f, 0.6f};
    m.emission = {0.02f, 0.01f, 0.0f};
    m.shininess = 24.0f;
    return m;
}

std::vector<Light> eye_lights(const glm::mat4& view) {
    Light key = scanrast::point_light({3.0f, 4.0f, 5.0f}, {0.8f, 0.8f, 0.7f}, {1.0f, 0.02f, 0.001f});
    key.ambient = {0.1f, 0.1f, 0.1f};
    Light fill = scanrast::directional_light({-1.0f, 0.5f, 1.0f}, {0.3f, 0.3f, 0.4f});
    const Light spot = scanrast::spot_light({0.0f, 6.0f, 1.0f}, {0.0f, -1.0f, -0.1f}, 40.0f, 4.0f, glm::vec3(0.5f));
    return {scanrast::to_eye_space(key, view), scanrast::to_eye_space(fill, view), scanrast::to_eye_space(spot, view)};
}

}  // namespace

// ===========================================================================
// The normal matrix
// ===========================================================================

TEST_CASE("The normal matrix (M^-1)^T keeps normals perpendicular to surfaces under non-uniform scaling") {
    // A surface with normal n has tangents t (n.t = 0). A transform M moves
    // tangents to M t; normals must go to N n with N = (M^-1)^T, because
    // (N n).(M t) = n^T M^-1 M t = n.t = 0.
    glm::mat4 shear(1.0f);
    shear[1][0] = 0.7f;   // x += 0.7 y
    shear[2][1] = -0.4f;  // y -= 0.4 z
    const std::array<glm::mat4, 5> matrices{
        glm::scale(glm::mat4(1.0f), glm::vec3(3.0f, 1.0f, 0.25f)),
        glm::rotate(glm::mat4(1.0f), glm::radians(40.0f), glm::normalize(glm::vec3(1, 2, 3))) *
            glm::scale(glm::mat4(1.0f), glm::vec3(2.0f, 0.5f, 1.0f)),
        glm::translate(glm::mat4(1.0f), glm::vec3(5.0f, -6.0f, 7.0f)) *
            glm::scale(glm::mat4(1.0f), glm::vec3(0.1f, 4.0f, 1.0f)),
        shear,
        test_transform().view * test_transform().model,
    };
    const std::array<glm::dvec3, 4> normals{glm::dvec3(1, 1, 1), glm::dvec3(0, 0, 1), glm::dvec3(-0.3, 0.8, 0.2),
                                            glm::dvec3(1, -2, 0.5)};
    for (std::size_t k = 0; k < matrices.size(); ++k) {
        const glm::mat4& M = matrices[k];
        const glm::mat3 N = scanrast::normal_matrix(M);
        for (const glm::dvec3& n0 : normals) {
            INFO("matrix ", k, ", normal (", n0.x, ", ", n0.y, ", ", n0.z, ")");
            const glm::dvec3 n = glm::normalize(n0);
            const glm::dvec3 t1 = glm::normalize(glm::cross(n, glm::dvec3(0.3, 0.5, 0.7)));
            const glm::dvec3 t2 = glm::cross(n, t1);
            const glm::dvec3 n_out = d(N * glm::vec3(n));
            for (const glm::dvec3& t : {t1, t2}) {
                const glm::dvec3 t_out = d(glm::mat3(M) * glm::vec3(t));
                const double cos_angle = glm::dot(n_out, t_out) / (glm::length(n_out) * glm::length(t_out));
                CHECK(std::abs(cos_angle) <= 1e-5);
            }
        }
    }

    SUBCASE("the plain upper 3x3 does not: why the normal matrix is needed") {
        // scale(3, 1, 0.25) on n = (1, 1, 1)/sqrt3, t = (1, -1, 0)/sqrt2:
        // M n = (3, 1, 0.25)/sqrt3, M t = (3, -1, 0)/sqrt2, (M n).(M t) = 8/sqrt6 != 0.
        const glm::mat3 M = glm::mat3(matrices[0]);
        const glm::vec3 n = glm::normalize(glm::vec3(1.0f, 1.0f, 1.0f));
        const glm::vec3 t = glm::normalize(glm::vec3(1.0f, -1.0f, 0.0f));
        CHECK(std::abs(glm::dot(M * n, M * t) - 8.0f / std::sqrt(6.0f)) <= 1e-5f);
        CHECK(std::abs(glm::dot(scanrast::normal_matrix(matrices[0]) * n, M * t)) <= 1e-6f);
    }

    SUBCASE("hand-computed cases") {
        // scale(3, 1, 0.25): N = diag(1/3, 1, 4).
        const glm::mat3 N = scanrast::normal_matrix(matrices[0]);
        const glm::dmat3 want(glm::dvec3(1.0 / 3.0, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 4));
        for (int c = 0; c < 3; ++c) CHECK_NEAR3(N[c], want[c], tol);
        // A rotation is its own inverse transpose; translation plays no part.
        const glm::mat4 R = glm::translate(glm::mat4(1.0f), glm::vec3(9.0f, 8.0f, 7.0f)) *
                            glm::rotate(glm::mat4(1.0f), glm::radians(70.0f), glm::normalize(glm::vec3(1, -1, 2)));
        const glm::mat3 NR = scanrast::normal_matrix(R);
        for (int c = 0; c < 3; ++c) CHECK_NEAR3(NR[c], d(glm::mat3(R)[c]), tol);
        // Uniform scale by 2: N = I / 2 (a direction, not a length, is what matters).
        const glm::mat3 N2 = scanrast::normal_matrix(glm::scale(glm::mat4(1.0f), glm::vec3(2.0f)));
        for (int c = 0; c < 3; ++c) {
            glm::dvec3 col(0.0);
            col[c] = 0.5;
            CHECK_NEAR3(N2[c], col, tol);
        }
        // The shear, against the inverse transpose in double.
        const glm::dmat3 S = glm::transpose(glm::inverse(glm::dmat3(glm::dmat4(shear))));
        const glm::mat3 NS = scanrast::normal_matrix(shear);
        for (int c = 0; c < 3; ++c) CHECK_NEAR3(NS[c], S[c], tol);
    }
}

// ===========================================================================
// Normalising normals
// ===========================================================================

TEST_CASE("unit_or_zero: a unit vector, or zero for NaN, infinite and zero-length input") {
    SUBCASE("unit output in the same direction") {
        CHECK_NEAR3(scanrast::unit_or_zero({3.0f, 4.0f, 0.0f}), glm::dvec3(0.6, 0.8, 0.0), 1e-6);
        CHECK_NEAR3(scanrast::unit_or_zero({0.0f, 0.0f, -2.0f}), glm::dvec3(0.0, 0.0, -1.0), 1e-6);
        CHECK_NEAR3(scanrast::unit_or_zero({1.0f, 1.0f, 1.0f}), glm::dvec3(1.0 / std::sqrt(3.0)), 1e-6);
        CHECK_NEAR3(scanrast::unit_or_zero({0.0f, -0.01f, 0.0f}), glm::dvec3(0.0, -1.0, 0.0), 1e-6);
        for (glm::vec3 n : {glm::vec3(0.2f, -0.7f, 0.1f), glm::vec3(120.0f, 5.0f, -33.0f),
                            glm::vec3(1e-3f, 2e-3f, 0.0f), glm::vec3(1e6f, -1e6f, 3e6f)}) {
            const glm::dvec3 u = d(scanrast::unit_or_zero(n));
            CHECK(std::abs(glm::length(u) - 1.0) <= 1e-6);
            CHECK_NEAR3(u, glm::normalize(d(n)), 1e-6);
        }
    }
    SUBCASE("zero for NaN, infinity, zero length") {
        const std::array<glm::vec3, 8> bad{glm::vec3(qnan, 0.0f, 1.0f),
                                           glm::vec3(0.0f, qnan, 0.0f),
                                           glm::vec3(qnan),
                                           glm::vec3(infinity, 0.0f, 0.0f),
                                           glm::vec3(1.0f, -infinity, 0.0f),
                                           glm::vec3(infinity, qnan, 1.0f),
                                           glm::vec3(0.0f),
                                           glm::vec3(-0.0f, 0.0f, -0.0f)};
        for (const glm::vec3& n : bad) {
            INFO("input (", n.x, ", ", n.y, ", ", n.z, ")");
            CHECK(scanrast::unit_or_zero(n) == glm::vec3(0.0f));
        }
    }
}

TEST_CASE("unit_or_zero: a finite non-zero normal of any length gives a unit vector") {
    // Neither NaN, nor infinite, nor zero-length: the result must be the
    // unit vector in its direction, even where |n|^2 is out of float range.
    // (1e20, 0, 0): |n|^2 = 1e40 > FLT_MAX;  (0, 3e-30, 4e-30): |n|^2 = 2.5e-59 < the smallest float.
    CHECK_NEAR3(scanrast::unit_or_zero({1e20f, 0.0f, 0.0f}), glm::dvec3(1.0, 0.0, 0.0), 1e-6);
    CHECK_NEAR3(scanrast::unit_or_zero({3e19f, -4e19f, 0.0f}), glm::dvec3(0.6, -0.8, 0.0), 1e-6);
    CHECK_NEAR3(scanrast::unit_or_zero({0.0f, 3e-30f, 4e-30f}), glm::dvec3(0.0, 0.6, 0.8), 1e-6);
}

// ===========================================================================
// One vertex through the stage
// ===========================================================================

TEST_CASE("shade_vertex: clip = P V M p, eye = V M p, colour = illuminate at the eye-space point and normal") {
    const Transform tr = test_transform();
    const VertexTransform vt(tr);
    const Material m = shiny();
    const std::vector<Light> lights = eye_lights(tr.view);

    SUBCASE("VertexTransform combines the matrices once") {
        const glm::dmat4 mv = glm::dmat4(tr.view) * glm::dmat4(tr.model);
        for (int c = 0; c < 4; ++c) CHECK_NEAR4(vt.model_view[c], mv[c], rel(glm::length(mv[c])));
        const glm::dmat3 nm = glm::transpose(glm::inverse(glm::dmat3(mv)));
        for (int c = 0; c < 3; ++c) CHECK_NEAR3(vt.normal[c], nm[c], rel(glm::length(nm[c])));
    }

    const std::array<glm::vec3, 4> positions{glm::vec3(0.0f), glm::vec3(1.0f, 0.5f, -0.25f),
                                             glm::vec3(-0.8f, 1.2f, 0.6f), glm::vec3(0.3f, -0.9f, 1.1f)};
    const std::array<glm::vec3, 4> normals{glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(0.6f, 0.8f, 0.0f),
                                           glm::vec3(-1.0f, 2.0f, 2.0f),  // not unit: the stage normalises
                                           glm::vec3(0.2f, -0.3f, 0.9f)};
    for (LightingModel model : models) {
        const VertexShading shading{true, &m, {lights, {0.2f, 0.2f, 0.2f}, model}};
        for (std::size_t i = 0; i < positions.size(); ++i) {
            INFO("model ", model_name(model), ", vertex ", i);
            const ClipVertex v = scanrast::shade_vertex(vt, shading, positions[i], normals[i], glm::vec3(0.5f));
            const glm::dvec4 clip = expected_clip(tr, positions[i]);
            const glm::dvec4 eye = expected_eye(tr, positions[i]);
            const glm::dvec3 n = expected_eye_normal(tr, normals[i]);
            for (int c = 0; c < 4; ++c) CHECK(std::abs(double(v.position[c]) - clip[c]) <= rel(clip[c]));
            for (int c = 0; c < 3; ++c) CHECK(std::abs(double(v.eye_position[c]) - eye[c]) <= rel(eye[c]));
            CHECK_NEAR3(v.eye_normal, n, tol);
            const glm::vec3 lit =
                scanrast::illuminate(shading.environment, m, glm::vec3(glm::dvec3(eye)), glm::vec3(n));
            CHECK_NEAR3(glm::vec3(v.colour), d(lit), tol);
            CHECK(v.colour.a == 1.0f);
        }
    }
}

TEST_CASE("shade_vertex: a hand-computed lit vertex") {
    // The eye 5 in front of the origin (view = translate(0, 0, -5)); the
    // vertex at the origin facing the eye; a white directional light from
    // behind the eye. Default material (ka 0.2, kd 0.8, ks 0), global ambient 0.2:
    //   colour = 0.2 x 0.2 + 0.8 x 1 x cos 0 = 0.84 in every channel;
    // the eye-space point is (0, 0, -5), the normal (0, 0, 1), and with the
    // identity projection the clip position is (0, 0, -5, 1).
    Transform tr;
    tr.view = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, -5.0f));
    const Material m;
    const Light sun = scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(1.0f));
    for (LightingModel model : models) {
        INFO("model ", model_name(model));
        const VertexShading s{true, &m, {{&sun, 1}, {0.2f, 0.2f, 0.2f}, model}};
        const ClipVertex v =
            scanrast::shade_vertex(VertexTransform(tr), s, glm::vec3(0.0f), {0.0f, 0.0f, 1.0f}, glm::vec3(0.0f));
        CHECK_NEAR3(glm::vec3(v.colour), glm::dvec3(0.84), tol);
        CHECK_NEAR3(v.eye_position, glm::dvec3(0.0, 0.0, -5.0), tol);
        CHECK_NEAR3(v.eye_normal, glm::dvec3(0.0, 0.0, 1.0), tol);
        CHECK_NEAR4(v.position, glm::dvec4(0.0, 0.0, -5.0, 1.0), tol);
        // Turned away from the light: 0.04 (the global ambient term only).
        const ClipVertex away =
            scanrast::shade_vertex(VertexTransform(tr), s, glm::vec3(0.0f), {0.0f, 0.0f, -1.0f}, glm::vec3(0.0f));
        CHECK_NEAR3(glm::vec3(away.colour), glm::dvec3(0.04), tol);
    }
    // A model scaled by (1, 1, 4) leaves the normal (0, 0, 1) pointing the same way
    // (the normal matrix gives (0, 0, 1/4), renormalised).
    tr.model = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 1.0f, 4.0f));
    const VertexShading s{true, &m, {{&sun, 1}, {0.2f, 0.2f, 0.2f}, LightingModel::opengl}};
    const ClipVertex v =
        scanrast::shade_vertex(VertexTransform(tr), s, glm::vec3(0.0f), {0.0f, 0.0f, 1.0f}, glm::vec3(0.0f));
    CHECK_NEAR3(v.eye_normal, glm::dvec3(0.0, 0.0, 1.0), tol);
    CHECK_NEAR3(glm::vec3(v.colour), glm::dvec3(0.84), tol);
}

TEST_CASE("shade_vertex: lighting off passes the given colour through, clamped, alpha 1") {
    const Transform tr = test_transform();
    const Material m = shiny();
    const VertexShading off{false, &m, {}};
    const glm::vec3 p{0.2f, 0.3f, 0.4f};
    const ClipVertex a = scanrast::shade_vertex(VertexTransform(tr), off, p, {0.0f, 1.0f, 0.0f}, {0.1f, 0.6f, 0.9f});
    CHECK_NEAR4(a.colour, glm::dvec4(0.1, 0.6, 0.9, 1.0), 1e-7);
    const ClipVertex b = scanrast::shade_vertex(VertexTransform(tr), off, p, {0.0f, 1.0f, 0.0f}, {1.5f, -0.25f, 0.5f});
    CHECK_NEAR4(b.colour, glm::dvec4(1.0, 0.0, 0.5, 1.0), 1e-7);
    // The transform still applies.
    const glm::dvec4 clip = expected_clip(tr, p);
    for (int c = 0; c < 4; ++c) CHECK(std::abs(double(a.position[c]) - clip[c]) <= rel(clip[c]));
    // A null material is fine with lighting off.
    const VertexShading bare{false, nullptr, {}};
    const ClipVertex c = scanrast::shade_vertex(VertexTransform(tr), bare, p, {0.0f, 1.0f, 0.0f}, {0.3f, 0.2f, 0.1f});
    CHECK_NEAR4(c.colour, glm::dvec4(0.3, 0.2, 0.1, 1.0), 1e-7);
}

TEST_CASE("shade_vertex: a NaN, infinite or zero normal gives a finite colour, emission + ambient") {
    // ka (0.2, 0.3, 0.4), ke (0.05, 0.1, 0), global ambient 0.2, one
    // directional light with ambient (0.1, 0.2, 0.3) (no attenuation):
    //   ke + ga ka + ka Ia = (0.05 + 0.04 + 0.02, 0.1 + 0.06 + 0.06, 0 + 0.08 + 0.12) = (0.11, 0.22, 0.2).
    Material m;
    m.ambient = {0.2f, 0.3f, 0.4f};
    m.diffuse = {0.9f, 0.9f, 0.9f};
    m.specular = {1.0f, 1.0f, 1.0f};
    m.emission = {0.05f, 0.1f, 0.0f};
    m.shininess = 10.0f;
    Light sun = scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(1.0f));
    sun.ambient = {0.1f, 0.2f, 0.3f};
    const Transform tr = test_transform();
    const std::array<glm::vec3, 4> normals{glm::vec3(qnan, 0.0f, 1.0f), glm::vec3(qnan),
                                           glm::vec3(0.0f, infinity, 0.0f), glm::vec3(0.0f)};
    for (LightingModel model : models) {
        const VertexShading s{true, &m, {{&sun, 1}, {0.2f, 0.2f, 0.2f}, model}};
        for (const glm::vec3& n : normals) {
            INFO("model ", model_name(model), ", normal (", n.x, ", ", n.y, ", ", n.z, ")");
            const ClipVertex v = scanrast::shade_vertex(VertexTransform(tr), s, {0.1f, 0.2f, 0.3f}, n, glm::vec3(0.0f));
            CHECK(all_finite(v.colour));
            CHECK_NEAR3(glm::vec3(v.colour), glm::dvec3(0.11, 0.22, 0.2), tol);
            CHECK(v.eye_normal == glm::vec3(0.0f));
            CHECK(all_finite(v.position));
        }
    }
}

// ===========================================================================
// The stage over a mesh
// ===========================================================================

TEST_CASE("vertex_stage: every vertex through shade_vertex; unlit colours from the mesh or the material") {
    const Transform tr = test_transform();
    const Material m = shiny();
    const std::vector<Light> lights = eye_lights(tr.view);
    Mesh mesh = scanrast::uv_sphere(4, 6, 0.8);
    // Lengthen some normals: the stage must normalise them.
    for (std::size_t i = 0; i < mesh.normals.size(); i += 3) mesh.normals[i] *= 2.5f;

    SUBCASE("lit: out[i] = shade_vertex of vertex i; clip, eye and colour as expected") {
        for (LightingModel model : models) {
            const VertexShading s{true, &m, {lights, {0.2f, 0.2f, 0.2f}, model}};
            std::vector<ClipVertex> out(3);  // resized by the stage
            scanrast::vertex_stage(mesh, tr, s, out);
            REQUIRE(out.size() == mesh.positions.size());
            for (std::size_t i = 0; i < out.size(); ++i) {
                INFO("model ", model_name(model), ", vertex ", i);
                const glm::dvec4 clip = expected_clip(tr, mesh.positions[i]);
                const glm::dvec4 eye = expected_eye(tr, mesh.positions[i]);
                const glm::dvec3 n = expected_eye_normal(tr, mesh.normals[i]);
                for (int c = 0; c < 4; ++c) CHECK(std::abs(double(out[i].position[c]) - clip[c]) <= rel(clip[c]));
                for (int c = 0; c < 3; ++c) CHECK(std::abs(double(out[i].eye_position[c]) - eye[c]) <= rel(eye[c]));
                CHECK_NEAR3(out[i].eye_normal, n, tol);
                const glm::vec3 lit = scanrast::illuminate(s.environment, m, glm::vec3(glm::dvec3(eye)), glm::vec3(n));
                CHECK_NEAR3(glm::vec3(out[i].colour), d(lit), tol);
                CHECK(out[i].colour.a == 1.0f);
            }
        }
    }

    SUBCASE("lit: mesh colours are ignored") {
        Mesh coloured = mesh;
        coloured.colours.assign(coloured.positions.size(), glm::vec3(1.0f, 0.0f, 1.0f));
        const VertexShading s{true, &m, {lights, {0.2f, 0.2f, 0.2f}, LightingModel::opengl}};
        std::vector<ClipVertex> plain, with_colours;
        scanrast::vertex_stage(mesh, tr, s, plain);
        scanrast::vertex_stage(coloured, tr, s, with_colours);
        REQUIRE(plain.size() == with_colours.size());
        for (std::size_t i = 0; i < plain.size(); ++i) CHECK(with_colours[i].colour == plain[i].colour);
    }

    SUBCASE("lit without normals: emission + ambient at every vertex") {
        Mesh no_normals = mesh;
        no_normals.normals.clear();
        Light sun = scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(1.0f));
        sun.ambient = {0.5f, 0.5f, 0.5f};
        const VertexShading s{true, &m, {{&sun, 1}, {0.2f, 0.2f, 0.2f}, LightingModel::phong}};
        std::vector<ClipVertex> out;
        scanrast::vertex_stage(no_normals, tr, s, out);
        REQUIRE(out.size() == mesh.positions.size());
        // ke + ga ka + ka Ia = (0.02 + 0.04 + 0.1, 0.01 + 0.03 + 0.075, 0 + 0.02 + 0.05) = (0.16, 0.115, 0.07).
        for (const ClipVertex& v : out) CHECK_NEAR3(glm::vec3(v.colour), glm::dvec3(0.16, 0.115, 0.07), tol);
    }

    SUBCASE("unlit with mesh colours: the mesh colours, clamped") {
        Mesh coloured = mesh;
        coloured.colours.resize(coloured.positions.size());
        for (std::size_t i = 0; i < coloured.colours.size(); ++i) {
            const float x = float(i) / float(coloured.colours.size());
            coloured.colours[i] = {x, 1.0f - x, 2.0f * x - 0.5f};  // blue runs from -0.5 to 1.5
        }
        const VertexShading s{false, &m, {}};
        std::vector<ClipVertex> out;
        scanrast::vertex_stage(coloured, tr, s, out);
        REQUIRE(out.size() == coloured.positions.size());
        for (std::size_t i = 0; i < out.size(); ++i) {
            INFO("vertex ", i);
            const glm::dvec3 c = d(coloured.colours[i]);
            CHECK_NEAR4(out[i].colour, glm::dvec4(c.x, c.y, std::clamp(c.z, 0.0, 1.0), 1.0), 1e-7);
            const glm::dvec4 clip = expected_clip(tr, coloured.positions[i]);
            for (int k = 0; k < 4; ++k) CHECK(std::abs(double(out[i].position[k]) - clip[k]) <= rel(clip[k]));
        }
    }

    SUBCASE("unlit without mesh colours: the material's diffuse colour, or white without a material") {
        std::vector<ClipVertex> out;
        scanrast::vertex_stage(mesh, tr, VertexShading{false, &m, {}}, out);
        REQUIRE(out.size() == mesh.positions.size());
        for (const ClipVertex& v : out) CHECK_NEAR4(v.colour, glm::dvec4(0.7, 0.5, 0.3, 1.0), 1e-7);

        Mesh bare;
        bare.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
        bare.indices = {0, 1, 2};
        scanrast::vertex_stage(bare, tr, VertexShading{false, nullptr, {}}, out);
        REQUIRE(out.size() == 3);
        for (const ClipVertex& v : out) CHECK(v.colour == glm::vec4(1.0f));
    }

    SUBCASE("an empty mesh gives no vertices") {
        std::vector<ClipVertex> out(5);
        scanrast::vertex_stage(Mesh{}, tr, VertexShading{true, &m, {lights, {0.2f, 0.2f, 0.2f}, LightingModel::phong}},
                               out);
        CHECK(out.empty());
    }
}

// ===========================================================================
// Interpolation of vertex attributes
// ===========================================================================

TEST_CASE("lerp: every attribute a fraction t of the way from a to b") {
    const ClipVertex a{{1.0f, 2.0f, 3.0f, 4.0f}, {0.0f, 0.2f, 0.4f, 1.0f}, {-1.0f, 0.0f, -5.0f}, {0.0f, 0.0f, 1.0f}};
    const ClipVertex b{{5.0f, -2.0f, 7.0f, 8.0f}, {1.0f, 0.6f, 0.0f, 0.5f}, {3.0f, 4.0f, -9.0f}, {1.0f, 0.0f, 0.0f}};
    for (double t : {0.0, 0.25, 0.5, 1.0}) {
        INFO("t = ", t);
        const ClipVertex v = scanrast::lerp(a, b, float(t));
        // e.g. t = 0.25: position (2, 1, 4, 5), colour (0.25, 0.3, 0.3, 0.875).
        CHECK_NEAR4(v.position, glm::dvec4(a.position) + t * (glm::dvec4(b.position) - glm::dvec4(a.position)), 1e-6);
        CHECK_NEAR4(v.colour, glm::dvec4(a.colour) + t * (glm::dvec4(b.colour) - glm::dvec4(a.colour)), 1e-6);
        CHECK_NEAR3(v.eye_position, d(a.eye_position) + t * (d(b.eye_position) - d(a.eye_position)), 1e-6);
        CHECK_NEAR3(v.eye_normal, d(a.eye_normal) + t * (d(b.eye_normal) - d(a.eye_normal)), 1e-6);
    }
    const ClipVertex q = scanrast::lerp(a, b, 0.25f);
    CHECK_NEAR4(q.position, glm::dvec4(2.0, 1.0, 4.0, 5.0), 1e-6);
    CHECK_NEAR4(q.colour, glm::dvec4(0.25, 0.3, 0.3, 0.875), 1e-6);
}
