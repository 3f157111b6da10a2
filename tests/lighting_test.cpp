// The lighting equations (lighting.hpp), the light sources (light.hpp) and
// the materials (material.hpp).
//
// Every expected value comes from the formula in the header comments, either
// worked out by hand (shown in the comments) or evaluated in double precision
// in this file from the same inputs. The lighting code runs in float, so
// comparisons allow an absolute error of 1e-5 on colours and unit vectors
// unless a test says otherwise.

#include <doctest/doctest.h>

#include "support/check.hpp"

#include <scanrast/error.hpp>
#include <scanrast/light.hpp>
#include <scanrast/lighting.hpp>
#include <scanrast/material.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace {

using scanrast::Attenuation;
using scanrast::Light;
using scanrast::LightingEnvironment;
using scanrast::LightingModel;
using scanrast::LightTerms;
using scanrast::Material;

constexpr double pi = std::numbers::pi;
constexpr double tol = 1e-5;
constexpr std::array<LightingModel, 2> models{LightingModel::phong, LightingModel::opengl};

const char* model_name(LightingModel m) { return m == LightingModel::phong ? "phong" : "opengl"; }

double radians(double degrees) { return degrees * pi / 180.0; }

// The unit vector `degrees` away from +z, turned towards +x (in the xz plane).
glm::dvec3 at_angle(double degrees) { return {std::sin(radians(degrees)), 0.0, std::cos(radians(degrees))}; }

glm::vec3 f(glm::dvec3 v) { return glm::vec3(v); }
glm::dvec3 d(glm::vec3 v) { return glm::dvec3(v); }

std::span<const Light> one(const Light& l) { return {&l, 1}; }

Material matte(glm::vec3 kd) {
    Material m;
    m.ambient = glm::vec3(0.0f);
    m.diffuse = kd;
    m.specular = glm::vec3(0.0f);
    return m;
}

// ---------------------------------------------------------------------------
// The equations of lighting.hpp's header comment, in double precision.
// ---------------------------------------------------------------------------
struct Terms {
    glm::dvec3 ambient{0.0};
    glm::dvec3 diffuse{0.0};
    glm::dvec3 specular{0.0};
    glm::dvec3 sum() const { return ambient + diffuse + specular; }
};

Terms expected_terms(LightingModel model, const Light& light, const Material& m, glm::dvec3 p, glm::dvec3 n) {
    const bool directional = light.position.w == 0.0f;
    const glm::dvec3 lp = d(glm::vec3(light.position));
    const glm::dvec3 towards = directional ? lp : lp - p;
    const double dist = glm::length(towards);
    const glm::dvec3 l = towards / dist;
    const double att = directional
                           ? 1.0
                           : 1.0 / (double(light.attenuation.constant) + double(light.attenuation.linear) * dist +
                                    double(light.attenuation.quadratic) * dist * dist);
    double spot = 1.0;
    if (!directional && light.spot_cutoff != 180.0f) {
        const double c = glm::dot(-l, glm::normalize(d(light.spot_direction)));
        spot =
            c >= std::cos(radians(light.spot_cutoff)) ? std::pow(std::max(c, 0.0), double(light.spot_exponent)) : 0.0;
    }
    const glm::dvec3 v = glm::normalize(-p);
    Terms t;
    // phong: ambient unattenuated; opengl: att spot on all three terms.
    t.ambient = (model == LightingModel::opengl ? att * spot : 1.0) * d(m.ambient) * d(light.ambient);
    const double ln = glm::dot(l, n);
    if (ln > 0.0) {
        const double base = model == LightingModel::phong ? glm::dot(v, 2.0 * ln * n - l)        // v.r
                                                          : glm::dot(n, glm::normalize(l + v));  // n.h
        t.diffuse = att * spot * d(m.diffuse) * d(light.diffuse) * ln;
        t.specular =
            att * spot * d(m.specular) * d(light.specular) * std::pow(std::max(base, 0.0), double(m.shininess));
    }
    return t;
}

// emission + global ambient x ka + the sum over the lights, unclamped.
glm::dvec3 expected_colour(const LightingEnvironment& env, const Material& m, glm::dvec3 p, glm::dvec3 n) {
    glm::dvec3 c = d(m.emission) + d(env.global_ambient) * d(m.ambient);
    for (const Light& l : env.lights) c += expected_terms(env.model, l, m, p, n).sum();
    return c;
}

using test_support::error_message;

bool contains(const std::string& s, std::string_view part) { return s.find(part) != std::string::npos; }

bool same_material(const Material& a, const Material& b) {
    return a.ambient == b.ambient && a.diffuse == b.diffuse && a.specular == b.specular && a.emission == b.emission &&
           a.shininess == b.shininess;
}

constexpr float qnan = std::numeric_limits<float>::quiet_NaN();
constexpr float infinity = std::numeric_limits<float>::infinity();

}  // namespace

// ===========================================================================
// Lambert's cosine law
// ===========================================================================

TEST_CASE("Lambert's cosine law: directional diffuse = kd Id max(cos theta, 0) at 0, 30, 60, 90, 120 degrees") {
    // cos 0 = 1, cos 30 = 0.866025, cos 60 = 0.5, cos 90 = 0, cos 120 = -0.5 -> 0.
    const glm::dvec3 kd{0.8, 0.6, 0.4};
    const glm::dvec3 Id{1.0, 0.5, 0.25};
    const Material m = matte(f(kd));
    const glm::vec3 p{0.3f, -0.2f, -4.0f};
    for (LightingModel model : models) {
        INFO("model ", model_name(model));
        for (double deg : {0.0, 30.0, 60.0, 90.0, 120.0}) {
            INFO("angle ", deg, " degrees");
            const double cos_law = std::max(std::cos(radians(deg)), 0.0);
            // The normal along +z.
            {
                const Light light = scanrast::directional_light(f(at_angle(deg)), f(Id));
                const LightTerms t = scanrast::light_terms(model, light, m, p, {0.0f, 0.0f, 1.0f});
                CHECK_NEAR3(t.diffuse, kd * Id * cos_law, tol);
            }
            // The same angle about a tilted normal n = (1, 2, 2) / 3, with u a
            // unit vector perpendicular to it: l = cos(theta) n + sin(theta) u.
            {
                const glm::dvec3 n = glm::dvec3(1.0, 2.0, 2.0) / 3.0;
                const glm::dvec3 u = glm::normalize(glm::cross(n, glm::dvec3(1.0, 0.0, 0.0)));
                const glm::dvec3 l = std::cos(radians(deg)) * n + std::sin(radians(deg)) * u;
                const Light light = scanrast::directional_light(f(l), f(Id));
                const LightTerms t = scanrast::light_terms(model, light, m, p, f(n));
                CHECK_NEAR3(t.diffuse, kd * Id * cos_law, tol);
            }
        }
    }
}

TEST_CASE("Lambert's cosine law: lambert(n, l) = max(l.n, 0)") {
    const glm::vec3 n{0.0f, 0.0f, 1.0f};
    CHECK_NEAR(scanrast::lambert(n, n), 1.0, tol);
    CHECK_NEAR(scanrast::lambert(n, f(at_angle(60.0))), 0.5, tol);
    CHECK_NEAR(scanrast::lambert(n, f(at_angle(-60.0))), 0.5, tol);
    CHECK_NEAR(scanrast::lambert(n, {1.0f, 0.0f, 0.0f}), 0.0, tol);  // grazing
    // Light from behind: cos 120 = -0.5 is clamped to 0, not returned.
    CHECK(scanrast::lambert(n, f(at_angle(120.0))) == 0.0f);
    CHECK(scanrast::lambert(n, -n) == 0.0f);
    // No normalisation inside: (0, 0, 2) . (0, 1, 3) = 6.
    CHECK_NEAR(scanrast::lambert({0.0f, 0.0f, 2.0f}, {0.0f, 1.0f, 3.0f}), 6.0, tol);
    // Symmetric in its arguments: (1, 2, 2)/3 . (2, 1, 2)/3 = 8/9.
    CHECK_NEAR(scanrast::lambert(glm::vec3(1, 2, 2) / 3.0f, glm::vec3(2, 1, 2) / 3.0f), 8.0 / 9.0, tol);
    CHECK_NEAR(scanrast::lambert(glm::vec3(2, 1, 2) / 3.0f, glm::vec3(1, 2, 2) / 3.0f), 8.0 / 9.0, tol);
}

// ===========================================================================
// The mirror direction
// ===========================================================================

TEST_CASE("Mirror direction r = 2 (l.n) n - l") {
    SUBCASE("hand-computed reflections") {
        const double s = 1.0 / std::sqrt(2.0);
        // l at 45 degrees to n = +y: l.n = 1/sqrt2, r = sqrt2 (0,1,0) - (1,1,0)/sqrt2 = (-1, 1, 0)/sqrt2.
        CHECK_NEAR3(scanrast::mirror_direction(f(glm::dvec3(s, s, 0.0)), {0.0f, 1.0f, 0.0f}), glm::dvec3(-s, s, 0.0),
                    tol);
        // l = n reflects onto itself.
        CHECK_NEAR3(scanrast::mirror_direction({0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}), glm::dvec3(0.0, 0.0, 1.0), tol);
        // l perpendicular to n: l.n = 0, r = -l.
        CHECK_NEAR3(scanrast::mirror_direction({1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}), glm::dvec3(-1.0, 0.0, 0.0),
                    tol);
        // n = (1, 2, 2)/3, l = +z: l.n = 2/3, r = (4/3)(1, 2, 2)/3 - (0, 0, 1) = (4, 8, -1)/9.
        CHECK_NEAR3(scanrast::mirror_direction({0.0f, 0.0f, 1.0f}, glm::vec3(1, 2, 2) / 3.0f),
                    glm::dvec3(4.0, 8.0, -1.0) / 9.0, tol);
        // l behind the surface, n = +z, l = (0, 0.6, -0.8): r = -1.6 n - l = (0, -0.6, -0.8).
        CHECK_NEAR3(scanrast::mirror_direction({0.0f, 0.6f, -0.8f}, {0.0f, 0.0f, 1.0f}), glm::dvec3(0.0, -0.6, -0.8),
                    tol);
    }

    SUBCASE("for unit l and n: |r| = |l|, r.n = l.n, r in the plane of l and n") {
        const std::array<glm::dvec3, 5> ls{glm::dvec3(1, 2, 3), glm::dvec3(-0.5, 0.1, 0.9), glm::dvec3(0, 0, 1),
                                           glm::dvec3(0.3, -0.7, -0.2), glm::dvec3(-4, 1, 1)};
        const std::array<glm::dvec3, 4> ns{glm::dvec3(0, 0, 1), glm::dvec3(1, 1, 1), glm::dvec3(-2, 0.5, 1),
                                           glm::dvec3(0.1, -1, 0.3)};
        for (const glm::dvec3& l0 : ls)
            for (const glm::dvec3& n0 : ns) {
                const glm::dvec3 l = glm::normalize(l0), n = glm::normalize(n0);
                const glm::dvec3 r = d(scanrast::mirror_direction(f(l), f(n)));
                CHECK_NEAR(glm::length(r), 1.0, tol);
                CHECK_NEAR(glm::dot(r, n), glm::dot(l, n), tol);      // angle of reflection = angle of incidence
                CHECK_NEAR(glm::dot(glm::cross(l, n), r), 0.0, tol);  // coplanar with l and n
            }
    }

    SUBCASE("the phong specular peak is where v = r") {
        // n = +z, l at 30 degrees, so r is at -30 degrees. The viewer sits at
        // the origin; the surface point p = -6 v makes normalize(-p) = v.
        Material m;
        m.specular = {1.0f, 0.5f, 0.25f};
        m.shininess = 30.0f;
        const Light light = scanrast::directional_light(f(at_angle(30.0)), glm::vec3(1.0f));
        const glm::vec3 n{0.0f, 0.0f, 1.0f};
        const auto specular_seen_from = [&](double degrees) {
            const glm::vec3 p = f(-6.0 * at_angle(degrees));
            return scanrast::phong_terms(light, m, p, n).specular;
        };
        const glm::vec3 peak = specular_seen_from(-30.0);
        CHECK_NEAR3(peak, d(m.specular), 1e-6 * (1.0 + double(m.shininess)));  // ks Is (v.r)^s with v.r = 1
        for (double off : {-20.0, -10.0, -5.0, -1.0, 1.0, 5.0, 10.0, 20.0}) {
            INFO("viewer ", off, " degrees off the mirror direction");
            const glm::vec3 s = specular_seen_from(-30.0 + off);
            CHECK(s.x < peak.x);
            CHECK(s.y < peak.y);
            CHECK(s.z < peak.z);
        }
    }
}

// ===========================================================================
// Shininess
// ===========================================================================

TEST_CASE("Shininess falloff: phong specular = ks Is cos(a)^shininess at angle a between v and r") {
    // n = +z, l at 30 degrees, r at -30 degrees (in the xz plane); the viewer
    // is turned a degrees from r towards +y: v = cos(a) r + sin(a) y, which
    // makes the angle between v and r exactly a. The point is p = -5 v.
    const glm::dvec3 ks{1.0, 0.5, 0.25};
    const glm::dvec3 Is{0.9, 0.8, 0.7};
    Light light = scanrast::directional_light(f(at_angle(30.0)), glm::vec3(1.0f));
    light.specular = f(Is);
    const glm::dvec3 r = at_angle(-30.0);
    const glm::vec3 n{0.0f, 0.0f, 1.0f};
    const std::array<float, 4> shininesses{1.0f, 10.0f, 30.0f, 90.0f};
    for (double a : {0.0, 5.0, 15.0, 30.0, 60.0}) {
        INFO("a = ", a, " degrees");
        const glm::dvec3 v = std::cos(radians(a)) * r + std::sin(radians(a)) * glm::dvec3(0.0, 1.0, 0.0);
        const glm::vec3 p = f(-5.0 * v);
        float previous = 0.0f;
        for (float s : shininesses) {
            INFO("shininess ", s);
            Material m;
            m.specular = f(ks);
            m.shininess = s;
            const glm::vec3 got = scanrast::phong_terms(light, m, p, n).specular;
            // The float cosine carries ~1e-7 relative error, which the power multiplies by s.
            CHECK_NEAR3(got, ks * Is * std::pow(std::cos(radians(a)), double(s)), 1e-6 * (1.0 + double(s)));
            if (a > 0.0 && s > shininesses.front()) CHECK(got.x < previous);  // sharper: smaller off the peak
            previous = got.x;
        }
    }
}

TEST_CASE("Specular is 0 where l.n <= 0 (light behind the surface), in both models, even where v.r > 0") {
    Material m;
    m.diffuse = glm::vec3(0.7f);
    m.specular = glm::vec3(1.0f);
    m.shininess = 5.0f;
    const glm::vec3 n{0.0f, 0.0f, 1.0f};
    SUBCASE("light 100 degrees from the normal") {
        // l = at 100 degrees: l.n = cos 100 < 0, r = at -100 degrees.
        const Light light = scanrast::directional_light(f(at_angle(100.0)), glm::vec3(1.0f));
        // phong: a viewer at -80 degrees sees v.r = cos 20 > 0.
        const glm::dvec3 v = at_angle(-80.0);
        REQUIRE(glm::dot(v, d(scanrast::mirror_direction(f(at_angle(100.0)), n))) > 0.5);
        const LightTerms ph = scanrast::phong_terms(light, m, f(-4.0 * v), n);
        CHECK(ph.specular == glm::vec3(0.0f));
        CHECK(ph.diffuse == glm::vec3(0.0f));
        // opengl: a viewer along n has n.h > 0 for h = normalize(l + v).
        REQUIRE(glm::dot(d(n), glm::normalize(at_angle(100.0) + d(n))) > 0.5);
        const LightTerms gl = scanrast::opengl_terms(light, m, {0.0f, 0.0f, -4.0f}, n);
        CHECK(gl.specular == glm::vec3(0.0f));
        CHECK(gl.diffuse == glm::vec3(0.0f));
    }
    SUBCASE("grazing light, l.n = 0") {
        const Light light = scanrast::directional_light({1.0f, 0.0f, 0.0f}, glm::vec3(1.0f));
        // phong: r = -l = (-1, 0, 0); a viewer at v = (-1, 0, 1)/sqrt2 has v.r > 0.
        const LightTerms ph = scanrast::phong_terms(light, m, {1.0f, 0.0f, -1.0f}, n);
        CHECK(ph.specular == glm::vec3(0.0f));
        // opengl: v = n gives h = (1, 0, 1)/sqrt2, n.h > 0.
        const LightTerms gl = scanrast::opengl_terms(light, m, {0.0f, 0.0f, -4.0f}, n);
        CHECK(gl.specular == glm::vec3(0.0f));
    }
}

// ===========================================================================
// The OpenGL model: Blinn's half vector
// ===========================================================================

TEST_CASE("OpenGL model: Blinn half vector h = normalize(l + v), specular = ks Is max(n.h, 0)^shininess") {
    SUBCASE("half_vector") {
        const double s = 1.0 / std::sqrt(2.0);
        CHECK_NEAR3(scanrast::half_vector({1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}), glm::dvec3(s, s, 0.0), tol);
        CHECK_NEAR3(scanrast::half_vector(f(at_angle(40.0)), f(at_angle(-10.0))), at_angle(15.0), tol);  // bisector
        CHECK_NEAR3(scanrast::half_vector({0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}), glm::dvec3(0.0, 0.0, 1.0), tol);
        // Unit vectors of different lengths are not required: h = normalize(l + v) regardless.
        CHECK_NEAR3(scanrast::half_vector({0.0f, 0.0f, 3.0f}, {4.0f, 0.0f, 0.0f}), glm::dvec3(0.8, 0.0, 0.6), tol);
        // l = -v: l + v = 0 has no direction; the result must still be finite.
        const glm::vec3 h0 = scanrast::half_vector({0.0f, 1.0f, 0.0f}, {0.0f, -1.0f, 0.0f});
        CHECK(std::isfinite(h0.x));
        CHECK(std::isfinite(h0.y));
        CHECK(std::isfinite(h0.z));
    }

    SUBCASE("specular term") {
        const glm::dvec3 ks{0.9, 0.6, 0.3};
        const glm::dvec3 Is{1.0, 0.8, 0.5};
        Light light = scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(1.0f));
        light.specular = f(Is);
        struct Case {
            glm::dvec3 n, l, v;
            float shininess;
        };
        const std::array<Case, 5> cases{{
            {{0, 0, 1}, at_angle(40.0), at_angle(-10.0), 10.0f},  // n.h = cos 15
            {{0, 0, 1}, at_angle(40.0), at_angle(-10.0), 76.8f},
            {{0, 0, 1}, at_angle(20.0), at_angle(-20.0), 128.0f},  // h = n: the peak, ks Is
            {glm::normalize(glm::dvec3(1, 2, 2)), glm::normalize(glm::dvec3(0.2, 1, 0.5)),
             glm::normalize(glm::dvec3(0.5, 0.3, 1)), 20.0f},
            {glm::normalize(glm::dvec3(-1, 0.5, 2)), glm::normalize(glm::dvec3(-0.3, -0.2, 1)),
             glm::normalize(glm::dvec3(0.4, 0.9, 0.6)), 3.0f},
        }};
        for (const Case& c : cases) {
            Material m;
            m.specular = f(ks);
            m.shininess = c.shininess;
            light.position = glm::vec4(f(c.l), 0.0f);
            const glm::vec3 p = f(-7.0 * c.v);  // so that normalize(-p) = v
            const double n_dot_h = glm::dot(c.n, glm::normalize(c.l + c.v));
            REQUIRE(glm::dot(c.n, c.l) > 0.0);
            const glm::vec3 got = scanrast::opengl_terms(light, m, p, f(c.n)).specular;
            CHECK_NEAR3(got, ks * Is * std::pow(std::max(n_dot_h, 0.0), double(c.shininess)),
                        1e-6 * (1.0 + double(c.shininess)));
        }
    }

    SUBCASE("in the plane of n, the half vector's angle to n is half the angle between v and r") {
        // l at 40 degrees, r at -40 degrees, v at -10 degrees: v is 30 degrees
        // from r, h = at 15 degrees is 15 degrees from n. Blinn's cos(15)^s
        // versus Phong's cos(30)^s.
        Material m;
        m.specular = glm::vec3(1.0f);
        m.shininess = 10.0f;
        const Light light = scanrast::directional_light(f(at_angle(40.0)), glm::vec3(1.0f));
        const glm::vec3 p = f(-3.0 * at_angle(-10.0));
        const glm::vec3 n{0.0f, 0.0f, 1.0f};
        CHECK_NEAR(scanrast::opengl_terms(light, m, p, n).specular.x, std::pow(std::cos(radians(15.0)), 10.0), 2e-5);
        CHECK_NEAR(scanrast::phong_terms(light, m, p, n).specular.x, std::pow(std::cos(radians(30.0)), 10.0), 2e-5);
    }

    SUBCASE("local viewer: v = normalize(-p)") {
        // p = (3, 0, -4): v = (-3, 0, 4)/5.
        CHECK_NEAR3(scanrast::view_direction({3.0f, 0.0f, -4.0f}), glm::dvec3(-0.6, 0.0, 0.8), tol);
        CHECK_NEAR3(scanrast::view_direction({0.0f, 0.0f, -10.0f}), glm::dvec3(0.0, 0.0, 1.0), tol);
        CHECK_NEAR3(scanrast::view_direction({1.0f, -2.0f, 2.0f}), glm::dvec3(-1.0, 2.0, -2.0) / 3.0, tol);
        // The eye point itself has no direction to the eye: still a finite unit vector.
        const glm::vec3 v0 = scanrast::view_direction(glm::vec3(0.0f));
        CHECK_NEAR(glm::length(d(v0)), 1.0, tol);

        // Light straight along n = +z, surface point p = (3, 0, -4), shininess 10.
        // opengl: h = normalize((0,0,1) + (-0.6,0,0.8)) = (-0.6, 0, 1.8)/sqrt(3.6), n.h = 1.8/sqrt(3.6) = 0.948683.
        // phong: r = n, v.r = 0.8.
        // An infinite viewer (v = +z) would give 1 in both: the values differ.
        Material m;
        m.specular = glm::vec3(1.0f);
        m.shininess = 10.0f;
        const Light light = scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(1.0f));
        const glm::vec3 p{3.0f, 0.0f, -4.0f};
        const glm::vec3 n{0.0f, 0.0f, 1.0f};
        CHECK_NEAR(scanrast::opengl_terms(light, m, p, n).specular.x, std::pow(1.8 / std::sqrt(3.6), 10.0), tol);
        CHECK_NEAR(scanrast::phong_terms(light, m, p, n).specular.x, std::pow(0.8, 10.0), tol);
    }
}

// ===========================================================================
// Attenuation
// ===========================================================================

TEST_CASE("Distance attenuation 1 / (a + b d + c d^2)") {
    SUBCASE("attenuation()") {
        const std::array<Attenuation, 6> sets{{{1.0f, 0.0f, 0.0f},
                                               {0.5f, 0.0f, 0.0f},
                                               {1.0f, 0.5f, 0.0f},
                                               {1.0f, 0.1f, 0.01f},
                                               {0.0f, 0.0f, 1.0f},
                                               {0.2f, 0.3f, 0.4f}}};
        for (const Attenuation& k : sets)
            for (double dist : {0.5, 1.0, 2.5, 10.0, 100.0}) {
                INFO("a ", k.constant, " b ", k.linear, " c ", k.quadratic, " d ", dist);
                const double want =
                    1.0 / (double(k.constant) + double(k.linear) * dist + double(k.quadratic) * dist * dist);
                CHECK_NEAR(scanrast::attenuation(k, float(dist)), want, 1e-6 * want);
            }
        // By hand: {1, 0, 0} never attenuates, {1, 0.5, 0.25} at d = 2 gives 1/3.
        CHECK(scanrast::attenuation({1.0f, 0.0f, 0.0f}, 1000.0f) == 1.0f);
        CHECK_NEAR(scanrast::attenuation({1.0f, 0.5f, 0.25f}, 2.0f), 1.0 / 3.0, 1e-7);
        CHECK_NEAR(scanrast::attenuation({0.0f, 2.0f, 0.0f}, 4.0f), 0.125, 1e-7);
    }

    SUBCASE("on diffuse and specular; ambient: phong not attenuated, opengl attenuated") {
        // Surface point p = (0, 0, -6) with n = +z; the light at distance d
        // straight above it, at (0, 0, -6 + d). Then l = v = n, so r = h = n and
        // l.n = v.r = n.h = 1. Attenuation {1, 0.5, 0.25}:
        // d = 1: 1/1.75, d = 2: 1/3, d = 4: 1/7.
        Material m;
        m.ambient = {0.3f, 0.2f, 0.1f};
        m.diffuse = {0.5f, 0.6f, 0.7f};
        m.specular = {0.4f, 0.3f, 0.2f};
        m.shininess = 20.0f;
        const glm::vec3 n{0.0f, 0.0f, 1.0f};
        const glm::vec3 p{0.0f, 0.0f, -6.0f};
        for (const std::pair<double, double>& row :
             {std::pair{1.0, 1.0 / 1.75}, std::pair{2.0, 1.0 / 3.0}, std::pair{4.0, 1.0 / 7.0}}) {
            const double dist = row.first, att = row.second;
            INFO("d = ", dist);
            Light light =
                scanrast::point_light({0.0f, 0.0f, float(-6.0 + dist)}, {1.0f, 0.8f, 0.6f}, {1.0f, 0.5f, 0.25f});
            light.ambient = glm::vec3(0.5f);
            light.specular = glm::vec3(0.9f);
            const glm::dvec3 ka = d(m.ambient) * 0.5, kd = d(m.diffuse) * glm::dvec3(1.0, 0.8, 0.6),
                             ks = d(m.specular) * 0.9;
            const LightTerms ph = scanrast::phong_terms(light, m, p, n);
            CHECK_NEAR3(ph.ambient, ka, tol);
            CHECK_NEAR3(ph.diffuse, att * kd, tol);
            CHECK_NEAR3(ph.specular, att * ks, tol);
            const LightTerms gl = scanrast::opengl_terms(light, m, p, n);
            CHECK_NEAR3(gl.ambient, att * ka, tol);
            CHECK_NEAR3(gl.diffuse, att * kd, tol);
            CHECK_NEAR3(gl.specular, att * ks, tol);
        }
    }

    SUBCASE("an oblique point light: distance and angle together") {
        Material m;
        m.ambient = {0.2f, 0.2f, 0.2f};
        m.diffuse = {0.6f, 0.5f, 0.4f};
        m.specular = {0.5f, 0.5f, 0.5f};
        m.shininess = 8.0f;
        Light light = scanrast::point_light({2.0f, 3.0f, 1.0f}, {1.0f, 1.0f, 0.9f}, {0.5f, 0.2f, 0.05f});
        light.ambient = {0.3f, 0.2f, 0.1f};
        const glm::dvec3 p{0.5, -0.5, -3.0};
        const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, 0.6, 1.0));
        for (LightingModel model : models) {
            INFO("model ", model_name(model));
            const LightTerms got = scanrast::light_terms(model, light, m, f(p), f(n));
            const Terms want = expected_terms(model, light, m, p, n);
            CHECK_NEAR3(got.ambient, want.ambient, tol);
            CHECK_NEAR3(got.diffuse, want.diffuse, tol);
            CHECK_NEAR3(got.specular, want.specular, tol);
        }
    }
}

// ===========================================================================
// Spot lights
// ===========================================================================

TEST_CASE("Spot lights: (cos)^exponent inside the cutoff cone, 0 outside; cutoff 180 means no cone") {
    // A spot at the eye pointing down -z with a 30 degree cutoff; surface
    // points on the plane z = -5 with n = +z, at angle phi off the axis:
    // p = (5 tan phi, 0, -5). Then the angle between -l and the axis is phi,
    // l.n = cos phi.
    Material m;
    m.ambient = {0.4f, 0.3f, 0.2f};
    m.diffuse = {0.8f, 0.7f, 0.6f};
    m.specular = {0.5f, 0.5f, 0.5f};
    m.shininess = 4.0f;
    const glm::vec3 n{0.0f, 0.0f, 1.0f};
    const auto point_at = [](double phi) { return glm::dvec3(5.0 * std::tan(radians(phi)), 0.0, -5.0); };

    SUBCASE("spot_factor and the lit terms inside and outside the cone") {
        for (float exponent : {0.0f, 1.0f, 8.0f, 50.0f}) {
            for (glm::vec3 axis : {glm::vec3(0.0f, 0.0f, -1.0f), glm::vec3(0.0f, 0.0f, -3.0f)}) {  // any length
                Light spot = scanrast::spot_light({0.0f, 0.0f, 0.0f}, axis, 30.0f, exponent, glm::vec3(1.0f));
                spot.ambient = glm::vec3(0.5f);
                REQUIRE(spot.is_spot());
                for (double phi : {0.0, 10.0, 20.0, 28.0, 32.0, 45.0, 80.0}) {
                    INFO("exponent ", exponent, ", ", phi, " degrees off the axis, axis length ", glm::length(axis));
                    const bool inside = phi <= 30.0;
                    const double want_spot = inside ? std::pow(std::cos(radians(phi)), double(exponent)) : 0.0;
                    const glm::vec3 p = f(point_at(phi));
                    const glm::vec3 l = scanrast::light_direction(spot, p).l;
                    CHECK_NEAR(scanrast::spot_factor(spot, l), want_spot, 1e-6 * (1.0 + double(exponent)));
                    // diffuse = spot kd Id cos(phi); by the law of the cone, 0 outside.
                    for (LightingModel model : models) {
                        INFO("model ", model_name(model));
                        const LightTerms t = scanrast::light_terms(model, spot, m, p, n);
                        CHECK_NEAR3(t.diffuse, want_spot * d(m.diffuse) * std::cos(radians(phi)),
                                    1e-6 * (1.0 + double(exponent)));
                        const Terms want = expected_terms(model, spot, m, point_at(phi), d(n));
                        CHECK_NEAR3(t.specular, want.specular, 1e-6 * (1.0 + double(exponent)));
                        if (!inside) {
                            CHECK(t.diffuse == glm::vec3(0.0f));
                            CHECK(t.specular == glm::vec3(0.0f));
                        }
                        // phong's ambient ignores the cone, opengl's ambient is inside it.
                        const double ambient_factor = model == LightingModel::phong ? 1.0 : want_spot;
                        CHECK_NEAR3(t.ambient, ambient_factor * d(m.ambient) * 0.5, 1e-6 * (1.0 + double(exponent)));
                    }
                }
            }
        }
    }

    SUBCASE("the cone falls off with the exponent inside it") {
        // At 20 degrees: cos 20 = 0.939693; exponent 0 -> 1, 1 -> 0.939693, 8 -> 0.607, 50 -> 0.044.
        const glm::vec3 l = -glm::normalize(f(point_at(20.0)));
        const std::array<float, 5> exponents{0.0f, 1.0f, 8.0f, 50.0f, 128.0f};
        float previous = 0.0f;
        for (float exponent : exponents) {
            INFO("exponent ", exponent);
            const Light spot = scanrast::spot_light({0, 0, 0}, {0, 0, -1}, 30.0f, exponent, glm::vec3(1.0f));
            const float s = scanrast::spot_factor(spot, l);
            if (exponent > exponents.front()) CHECK(s < previous);
            previous = s;
        }
        const Light spot = scanrast::spot_light({0, 0, 0}, {0, 0, -1}, 30.0f, 8.0f, glm::vec3(1.0f));
        CHECK_NEAR(scanrast::spot_factor(spot, l), std::pow(std::cos(radians(20.0)), 8.0), 1e-5);
    }

    SUBCASE("cutoff 180: no cone, no falloff, whatever the direction and exponent") {
        Light plain = scanrast::spot_light({0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 180.0f, 10.0f, glm::vec3(1.0f));
        CHECK_FALSE(plain.is_spot());
        CHECK_FALSE(scanrast::point_light({1, 2, 3}, glm::vec3(1.0f)).is_spot());
        for (double phi : {0.0, 45.0, 80.0}) {
            INFO(phi, " degrees off the axis");
            const glm::vec3 p = f(point_at(phi));
            CHECK(scanrast::spot_factor(plain, scanrast::light_direction(plain, p).l) == 1.0f);
            for (LightingModel model : models) {
                INFO("model ", model_name(model));
                CHECK_NEAR3(scanrast::light_terms(model, plain, m, p, n).diffuse, d(m.diffuse) * std::cos(radians(phi)),
                            tol);
            }
        }
        // Directly behind the axis too.
        plain.spot_direction = {0.0f, 0.0f, 1.0f};
        CHECK(scanrast::spot_factor(plain, {0.0f, 0.0f, 1.0f}) == 1.0f);
    }

    SUBCASE("a spot direction off the axes") {
        // Spot at (1, 2, 3) aimed along (-1, -1, -2) with a 40 degree cone.
        Light spot = scanrast::spot_light({1.0f, 2.0f, 3.0f}, {-1.0f, -1.0f, -2.0f}, 40.0f, 6.0f, {1.0f, 0.9f, 0.8f},
                                          {1.0f, 0.1f, 0.02f});
        spot.ambient = glm::vec3(0.25f);
        const glm::dvec3 n2 = glm::normalize(glm::dvec3(0.2, 0.5, 1.0));
        for (glm::dvec3 p : {glm::dvec3(0.0, 1.0, 1.0), glm::dvec3(-0.5, 0.0, -1.0), glm::dvec3(0.3, 0.8, 0.4),
                             glm::dvec3(3.0, 0.0, 0.0)}) {
            for (LightingModel model : models) {
                INFO("model ", model_name(model), ", p = (", p.x, ", ", p.y, ", ", p.z, ")");
                const LightTerms got = scanrast::light_terms(model, spot, m, f(p), f(n2));
                const Terms want = expected_terms(model, spot, m, p, n2);
                CHECK_NEAR3(got.ambient, want.ambient, tol);
                CHECK_NEAR3(got.diffuse, want.diffuse, tol);
                CHECK_NEAR3(got.specular, want.specular, tol);
            }
        }
    }
}

// ===========================================================================
// Directional lights
// ===========================================================================

TEST_CASE("Directional lights: the direction points towards the light, no attenuation") {
    const Light sun = scanrast::directional_light({0.0f, 3.0f, 4.0f}, {0.9f, 0.8f, 0.7f});
    CHECK(sun.position.w == 0.0f);
    CHECK(sun.is_directional());
    CHECK_FALSE(scanrast::point_light({0.0f, 3.0f, 4.0f}, glm::vec3(1.0f)).is_directional());

    SUBCASE("light_direction is normalize(xyz) at every point, distance 0") {
        for (glm::vec3 p : {glm::vec3(0.0f), glm::vec3(10.0f, -20.0f, -300.0f), glm::vec3(0.0f, 3.0f, 4.0f)}) {
            const scanrast::LightDirection ld = scanrast::light_direction(sun, p);
            CHECK_NEAR3(ld.l, glm::dvec3(0.0, 0.6, 0.8), tol);  // (0, 3, 4)/5
            CHECK(ld.distance == 0.0f);
        }
    }

    SUBCASE("towards the light: lit from the side the direction points to") {
        const Material m = matte({0.5f, 0.5f, 0.5f});
        const glm::vec3 n{0.0f, 0.0f, 1.0f};
        for (LightingModel model : models) {
            INFO("model ", model_name(model));
            const glm::vec3 front =
                scanrast::light_terms(model, scanrast::directional_light({0, 0, 1}, glm::vec3(1)), m, {0, 0, -5}, n)
                    .diffuse;
            const glm::vec3 back =
                scanrast::light_terms(model, scanrast::directional_light({0, 0, -1}, glm::vec3(1)), m, {0, 0, -5}, n)
                    .diffuse;
            CHECK_NEAR3(front, glm::dvec3(0.5), tol);
            CHECK(back == glm::vec3(0.0f));
            // The length of the direction does not matter.
            const glm::vec3 long_dir =
                scanrast::light_terms(model, scanrast::directional_light({0, 0, 7}, glm::vec3(1)), m, {0, 0, -5}, n)
                    .diffuse;
            CHECK_NEAR3(long_dir, glm::dvec3(0.5), tol);
        }
    }

    SUBCASE("attenuation coefficients are ignored, however far the point") {
        Light far_sun = sun;
        far_sun.attenuation = {0.1f, 2.0f, 3.0f};
        far_sun.ambient = {0.2f, 0.4f, 0.6f};
        Material m;
        m.ambient = {0.5f, 0.5f, 0.5f};
        m.diffuse = {0.6f, 0.7f, 0.8f};
        m.specular = {0.3f, 0.3f, 0.3f};
        m.shininess = 12.0f;
        const glm::dvec3 n = glm::normalize(glm::dvec3(0.0, 1.0, 1.0));
        // l.n = (0, 0.6, 0.8) . (0, 1, 1)/sqrt2 = 1.4/sqrt2 = 0.989949.
        const double l_dot_n = 1.4 / std::sqrt(2.0);
        for (glm::dvec3 p : {glm::dvec3(0.0, 0.0, -1.0), glm::dvec3(100.0, -50.0, -1000.0)}) {
            for (LightingModel model : models) {
                INFO("model ", model_name(model), ", p.z = ", p.z);
                const LightTerms t = scanrast::light_terms(model, far_sun, m, f(p), f(n));
                CHECK_NEAR3(t.ambient, d(m.ambient) * d(far_sun.ambient), tol);  // no attenuation in either model
                CHECK_NEAR3(t.diffuse, d(m.diffuse) * d(far_sun.diffuse) * l_dot_n, tol);
                CHECK_NEAR3(t.specular, expected_terms(model, far_sun, m, p, n).specular, tol);
            }
        }
    }
}

// ===========================================================================
// RGB
// ===========================================================================

TEST_CASE("RGB channels are separate: each term is a per-channel product") {
    const glm::vec3 n{0.0f, 0.0f, 1.0f};
    const glm::vec3 p{0.0f, 0.0f, -3.0f};
    SUBCASE("a red light on a green-only material is black") {
        Light red = scanrast::directional_light({0.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.0f});
        red.ambient = {1.0f, 0.0f, 0.0f};
        Material green;
        green.ambient = {0.0f, 1.0f, 0.0f};
        green.diffuse = {0.0f, 1.0f, 0.0f};
        green.specular = {0.0f, 1.0f, 0.0f};
        green.shininess = 10.0f;
        for (LightingModel model : models) {
            INFO("model ", model_name(model));
            const LightTerms t = scanrast::light_terms(model, red, green, p, n);
            CHECK(t.diffuse == glm::vec3(0.0f));
            CHECK(t.specular == glm::vec3(0.0f));
            CHECK(t.ambient == glm::vec3(0.0f));
            const LightingEnvironment env{one(red), glm::vec3(0.0f), model};
            CHECK(scanrast::illuminate(env, green, p, n) == glm::vec3(0.0f));
        }
    }
    SUBCASE("per-channel products") {
        // Light and surface head on (l = v = n): every cosine is 1, so
        // ambient = ka Ia, diffuse = kd Id, specular = ks Is channel by channel.
        Light light = scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(1.0f));
        light.ambient = {0.1f, 0.5f, 0.9f};
        light.diffuse = {0.9f, 0.5f, 0.2f};
        light.specular = {0.3f, 0.6f, 0.9f};
        Material m;
        m.ambient = {0.8f, 0.4f, 0.2f};
        m.diffuse = {0.3f, 0.6f, 0.9f};
        m.specular = {0.5f, 0.25f, 1.0f};
        m.shininess = 16.0f;
        for (LightingModel model : models) {
            INFO("model ", model_name(model));
            const LightTerms t = scanrast::light_terms(model, light, m, p, n);
            CHECK_NEAR3(t.ambient, glm::dvec3(0.08, 0.2, 0.18), tol);   // (0.8 x 0.1, 0.4 x 0.5, 0.2 x 0.9)
            CHECK_NEAR3(t.diffuse, glm::dvec3(0.27, 0.3, 0.18), tol);   // (0.3 x 0.9, 0.6 x 0.5, 0.9 x 0.2)
            CHECK_NEAR3(t.specular, glm::dvec3(0.15, 0.15, 0.9), tol);  // (0.5 x 0.3, 0.25 x 0.6, 1 x 0.9)
            CHECK_NEAR3(t.sum(), glm::dvec3(0.5, 0.65, 1.26), tol);
        }
    }
}

// ===========================================================================
// Several lights
// ===========================================================================

TEST_CASE("Lights sum: two lights give the sum of each alone; any number of lights") {
    Material m;
    m.ambient = {0.1f, 0.1f, 0.1f};
    m.diffuse = {0.3f, 0.25f, 0.2f};
    m.specular = {0.2f, 0.2f, 0.2f};
    m.emission = {0.05f, 0.0f, 0.02f};
    m.shininess = 10.0f;
    const glm::dvec3 p{0.2, 0.1, -4.0};
    const glm::dvec3 n = glm::normalize(glm::dvec3(0.1, 0.3, 1.0));
    const glm::vec3 global{0.1f, 0.1f, 0.1f};

    SUBCASE("two lights") {
        std::vector<Light> both{
            scanrast::point_light({1.0f, 2.0f, 0.0f}, {0.5f, 0.4f, 0.3f}, {1.0f, 0.05f, 0.0f}),
            scanrast::spot_light({-1.0f, 1.0f, 0.0f}, {0.25f, -0.25f, -1.0f}, 45.0f, 2.0f, {0.3f, 0.4f, 0.5f})};
        both[0].ambient = glm::vec3(0.1f);
        both[1].ambient = glm::vec3(0.2f);
        for (LightingModel model : models) {
            INFO("model ", model_name(model));
            const LightingEnvironment env_both{both, global, model};
            const LightingEnvironment env_0{one(both[0]), global, model};
            const LightingEnvironment env_1{one(both[1]), global, model};
            const glm::dvec3 c0 = d(scanrast::illuminate(env_0, m, f(p), f(n)));
            const glm::dvec3 c1 = d(scanrast::illuminate(env_1, m, f(p), f(n)));
            const glm::dvec3 c01 = d(scanrast::illuminate(env_both, m, f(p), f(n)));
            const glm::dvec3 base = d(m.emission) + d(global) * d(m.ambient);  // counted once, not per light
            const glm::dvec3 want = expected_colour(env_both, m, p, n);
            REQUIRE(want.x < 1.0);  // below clamping
            REQUIRE(want.y < 1.0);
            REQUIRE(want.z < 1.0);
            CHECK_NEAR3(c01, c0 + c1 - base, 2e-5);
            CHECK_NEAR3(c01, want, tol);
            // Each light does contribute.
            CHECK(c0.x > base.x + 0.01);
            CHECK(c1.z > base.z + 0.01);
        }
    }

    SUBCASE("8 lights, and 12: no fixed limit") {
        for (int count : {8, 12}) {
            std::vector<Light> lights;
            for (int k = 0; k < count; ++k) {
                const double a = 2.0 * pi * k / count;
                if (k % 2 == 0) {
                    Light l = scanrast::directional_light({float(std::cos(a)), float(std::sin(a)), 1.5f},
                                                          {0.06f, 0.05f, 0.04f});
                    l.ambient = glm::vec3(0.01f);
                    lights.push_back(l);
                } else {
                    Light l = scanrast::point_light({float(3 * std::cos(a)), float(3 * std::sin(a)), 1.0f},
                                                    {0.04f, 0.05f, 0.06f}, {1.0f, 0.1f, 0.01f});
                    l.ambient = glm::vec3(0.02f);
                    lights.push_back(l);
                }
            }
            for (LightingModel model : models) {
                INFO("model ", model_name(model), ", ", count, " lights");
                const LightingEnvironment env{lights, global, model};
                const glm::dvec3 want = expected_colour(env, m, p, n);
                REQUIRE(want.x < 1.0);
                CHECK_NEAR3(scanrast::illuminate(env, m, f(p), f(n)), want, tol);
                // The sum of the one-light results, less the light-independent part counted once per light.
                glm::dvec3 sum = d(scanrast::emission_and_global_ambient(m, global));
                for (const Light& l : lights) sum += d(scanrast::light_terms(model, l, m, f(p), f(n)).sum());
                CHECK_NEAR3(scanrast::illuminate_unclamped(env, m, f(p), f(n)), sum, tol);
            }
        }
    }

    SUBCASE("no lights at all") {
        for (LightingModel model : models) {
            const LightingEnvironment env{{}, global, model};
            CHECK_NEAR3(scanrast::illuminate(env, m, f(p), f(n)), d(m.emission) + d(global) * d(m.ambient), tol);
        }
    }
}

// ===========================================================================
// Clamping
// ===========================================================================

TEST_CASE("Clamping to [0, 1]: illuminate clamps, illuminate_unclamped does not") {
    const glm::vec3 n{0.0f, 0.0f, 1.0f};
    const glm::vec3 p{0.0f, 0.0f, -2.0f};
    Material m;
    m.ambient = {0.5f, 0.5f, 0.5f};
    m.diffuse = {0.5f, 0.25f, 0.1f};
    m.specular = glm::vec3(0.0f);
    m.emission = glm::vec3(0.0f);
    for (LightingModel model : models) {
        INFO("model ", model_name(model));
        // Head on, directional, no ambient: colour = kd Id + global x ka.
        // Id = 4: (2, 1, 0.4) + (0.1, 0.1, 0.1) = (2.1, 1.1, 0.5).
        const Light bright = scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(4.0f));
        const LightingEnvironment env{one(bright), glm::vec3(0.2f), model};
        CHECK_NEAR3(scanrast::illuminate_unclamped(env, m, p, n), glm::dvec3(2.1, 1.1, 0.5), tol);
        CHECK_NEAR3(scanrast::illuminate(env, m, p, n), glm::dvec3(1.0, 1.0, 0.5), tol);
        // A negative light (not rejected by validate: colours only need to be
        // finite): Id = -4 gives (-1.9, -0.9, -0.3), clamped to 0.
        const Light dark = scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(-4.0f));
        const LightingEnvironment env_dark{one(dark), glm::vec3(0.2f), model};
        CHECK_NEAR3(scanrast::illuminate_unclamped(env_dark, m, p, n), glm::dvec3(-1.9, -0.9, -0.3), tol);
        CHECK(scanrast::illuminate(env_dark, m, p, n) == glm::vec3(0.0f));
        // Exactly 1 stays 1; inside values pass unchanged.
        Material glow;
        glow.ambient = glm::vec3(0.0f);
        glow.emission = {1.0f, 0.0f, 0.75f};
        const LightingEnvironment none{{}, glm::vec3(0.2f), model};
        CHECK(scanrast::illuminate(none, glow, p, n) == glm::vec3(1.0f, 0.0f, 0.75f));
    }
}

// ===========================================================================
// Emission and global ambient
// ===========================================================================

TEST_CASE("Emission and the global ambient term, both models") {
    Material m;
    m.ambient = {0.5f, 0.4f, 0.2f};
    m.diffuse = {0.6f, 0.6f, 0.6f};
    m.specular = {0.3f, 0.3f, 0.3f};
    m.emission = {0.1f, 0.2f, 0.3f};
    m.shininess = 20.0f;
    const glm::vec3 global{0.2f, 0.4f, 0.6f};
    // ke + ga x ka = (0.1 + 0.1, 0.2 + 0.16, 0.3 + 0.12) = (0.2, 0.36, 0.42).
    const glm::dvec3 base{0.2, 0.36, 0.42};
    CHECK_NEAR3(scanrast::emission_and_global_ambient(m, global), base, tol);
    const glm::vec3 p{0.0f, 0.0f, -2.0f};
    const glm::vec3 n{0.0f, 0.0f, 1.0f};
    SUBCASE("no lights: emission + global ambient x ka") {
        for (LightingModel model : models) {
            INFO("model ", model_name(model));
            const LightingEnvironment env{{}, global, model};
            CHECK_NEAR3(scanrast::illuminate(env, m, p, n), base, tol);
        }
    }
    SUBCASE("emission is independent of the lights and the normal") {
        Material glow = matte(glm::vec3(0.0f));
        glow.emission = {0.3f, 0.6f, 0.9f};
        const Light light = scanrast::point_light({0, 0, 0}, glm::vec3(1.0f));
        for (LightingModel model : models) {
            INFO("model ", model_name(model));
            const LightingEnvironment env{one(light), glm::vec3(0.0f), model};
            CHECK_NEAR3(scanrast::illuminate(env, glow, p, n), glm::dvec3(0.3, 0.6, 0.9), tol);
            CHECK_NEAR3(scanrast::illuminate(env, glow, p, -n), glm::dvec3(0.3, 0.6, 0.9), tol);
        }
    }
    SUBCASE("the global ambient scales with ka, not with any light") {
        Material dark = m;
        dark.emission = glm::vec3(0.0f);
        for (LightingModel model : models) {
            INFO("model ", model_name(model));
            const LightingEnvironment dim{{}, {0.1f, 0.1f, 0.1f}, model};
            const LightingEnvironment bright{{}, {0.3f, 0.3f, 0.3f}, model};
            // ka x 0.1 = (0.05, 0.04, 0.02), ka x 0.3 = (0.15, 0.12, 0.06).
            CHECK_NEAR3(scanrast::illuminate(dim, dark, p, n), glm::dvec3(0.05, 0.04, 0.02), tol);
            CHECK_NEAR3(scanrast::illuminate(bright, dark, p, n), glm::dvec3(0.15, 0.12, 0.06), tol);
        }
    }
    SUBCASE("with a light behind the surface: base + that light's ambient") {
        Light behind = scanrast::directional_light({0.0f, 0.0f, -1.0f}, glm::vec3(1.0f));
        behind.ambient = {0.2f, 0.2f, 0.2f};
        for (LightingModel model : models) {
            INFO("model ", model_name(model));
            const LightingEnvironment env{one(behind), global, model};
            // + ka Ia = (0.1, 0.08, 0.04) (directional: no attenuation in either model).
            CHECK_NEAR3(scanrast::illuminate(env, m, p, n), base + glm::dvec3(0.1, 0.08, 0.04), tol);
        }
    }
}

TEST_CASE("Zero normal: only emission and ambient terms, no NaN") {
    Material m;
    m.ambient = {0.2f, 0.3f, 0.4f};
    m.diffuse = {0.9f, 0.9f, 0.9f};
    m.specular = {1.0f, 1.0f, 1.0f};
    m.emission = {0.05f, 0.1f, 0.0f};
    m.shininess = 0.0f;  // a specular term computed anyway would be ks Is 0^0 = ks Is, not 0
    const glm::vec3 global{0.2f, 0.2f, 0.2f};
    const glm::vec3 zero(0.0f);
    // A point light 2 away with attenuation {1, 0.5, 0}: att = 1/2.
    Light point = scanrast::point_light({0.0f, 0.0f, 0.0f}, glm::vec3(1.0f), {1.0f, 0.5f, 0.0f});
    point.ambient = {0.5f, 0.5f, 0.5f};
    Light sun = scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(1.0f));
    sun.ambient = {0.1f, 0.2f, 0.3f};
    const std::vector<Light> lights{point, sun};
    const glm::vec3 p{0.0f, 0.0f, -2.0f};
    // ke + ga ka = (0.05 + 0.04, 0.1 + 0.06, 0 + 0.08) = (0.09, 0.16, 0.08)
    // sun: ka Ia = (0.02, 0.06, 0.12)
    // point: ka Ia = (0.1, 0.15, 0.2), times 1/2 in the opengl model.
    const glm::dvec3 base{0.09, 0.16, 0.08}, sun_ambient{0.02, 0.06, 0.12}, point_ambient{0.1, 0.15, 0.2};
    for (LightingModel model : models) {
        INFO("model ", model_name(model));
        const LightingEnvironment env{lights, global, model};
        const glm::vec3 c = scanrast::illuminate_unclamped(env, m, p, zero);
        CHECK(std::isfinite(c.x));
        CHECK(std::isfinite(c.y));
        CHECK(std::isfinite(c.z));
        const double point_factor = model == LightingModel::phong ? 1.0 : 0.5;
        CHECK_NEAR3(c, base + sun_ambient + point_factor * point_ambient, tol);
        for (const Light& l : lights) {
            const LightTerms t = scanrast::light_terms(model, l, m, p, zero);
            CHECK(t.diffuse == glm::vec3(0.0f));
            CHECK(t.specular == glm::vec3(0.0f));
        }
    }
}

// ===========================================================================
// The material table
// ===========================================================================

TEST_CASE("Material table: the seed's rows exactly (brass, polished silver, black plastic)") {
    // McReynolds and Blythe; shininess = the table's fraction x 128.
    using namespace scanrast::materials;
    CHECK(brass.ambient == glm::vec3(0.329412f, 0.223529f, 0.027451f));
    CHECK(brass.diffuse == glm::vec3(0.780392f, 0.568627f, 0.113725f));
    CHECK(brass.specular == glm::vec3(0.992157f, 0.941176f, 0.807843f));
    CHECK(brass.emission == glm::vec3(0.0f));
    CHECK(brass.shininess == 27.8974f);
    CHECK_NEAR(brass.shininess, 0.21794872 * 128.0, 1e-4);

    CHECK(polished_silver.ambient == glm::vec3(0.23125f));
    CHECK(polished_silver.diffuse == glm::vec3(0.2775f));
    CHECK(polished_silver.specular == glm::vec3(0.773911f));
    CHECK(polished_silver.emission == glm::vec3(0.0f));
    CHECK(polished_silver.shininess == 89.6f);
    CHECK_NEAR(polished_silver.shininess, 0.7 * 128.0, 1e-4);

    CHECK(black_plastic.ambient == glm::vec3(0.0f));
    CHECK(black_plastic.diffuse == glm::vec3(0.01f));
    CHECK(black_plastic.specular == glm::vec3(0.5f));
    CHECK(black_plastic.emission == glm::vec3(0.0f));
    CHECK(black_plastic.shininess == 32.0f);
    CHECK_NEAR(black_plastic.shininess, 0.25 * 128.0, 1e-4);
}

TEST_CASE("Material table: 19 unique names, by_name finds every row and throws for an unknown name") {
    using scanrast::materials::table;
    CHECK(table.size() == 19);
    std::set<std::string_view> names;
    for (const auto& row : table) names.insert(row.name);
    CHECK(names.size() == 19);
    CHECK(names.count("brass") == 1);
    CHECK(names.count("polished silver") == 1);
    CHECK(names.count("black plastic") == 1);

    CHECK(same_material(scanrast::materials::by_name("brass"), scanrast::materials::brass));
    CHECK(same_material(scanrast::materials::by_name("polished silver"), scanrast::materials::polished_silver));
    CHECK(same_material(scanrast::materials::by_name("black plastic"), scanrast::materials::black_plastic));
    for (const auto& row : table) {
        INFO(std::string(row.name));
        CHECK(same_material(scanrast::materials::by_name(row.name), row.material));
        CHECK_NOTHROW(scanrast::validate(row.material));
        // shininess is a fraction of 128
        CHECK(row.material.shininess >= 0.0f);
        CHECK(row.material.shininess <= 128.0f);
    }

    CHECK_THROWS_AS(scanrast::materials::by_name("unobtainium"), scanrast::error);
    CHECK_THROWS_AS(scanrast::materials::by_name(""), scanrast::error);
    const std::string msg = error_message([] { (void)scanrast::materials::by_name("unobtainium"); });
    CHECK(contains(msg, "unobtainium"));
}

// ===========================================================================
// Validation
// ===========================================================================

TEST_CASE("validate(Material): NaN, infinity and negative shininess throw scanrast::error naming the field") {
    static_assert(std::is_base_of_v<std::invalid_argument, scanrast::error>);
    const Material good = scanrast::materials::brass;
    CHECK_NOTHROW(scanrast::validate(good));
    CHECK_NOTHROW(scanrast::validate(Material{}));
    Material zero_shininess = good;
    zero_shininess.shininess = 0.0f;
    CHECK_NOTHROW(scanrast::validate(zero_shininess));

    struct Bad {
        const char* field;
        void (*spoil)(Material&);
    };
    const std::array<Bad, 10> bad{{
        {"ambient", [](Material& m) { m.ambient.y = qnan; }},
        {"diffuse", [](Material& m) { m.diffuse.z = qnan; }},
        {"specular", [](Material& m) { m.specular.x = qnan; }},
        {"emission", [](Material& m) { m.emission.x = qnan; }},
        {"shininess", [](Material& m) { m.shininess = qnan; }},
        {"ambient", [](Material& m) { m.ambient.x = infinity; }},
        {"diffuse", [](Material& m) { m.diffuse.x = -infinity; }},
        {"emission", [](Material& m) { m.emission.z = infinity; }},
        {"shininess", [](Material& m) { m.shininess = infinity; }},
        {"shininess", [](Material& m) { m.shininess = -1.0f; }},
    }};
    for (const Bad& b : bad) {
        Material m = good;
        b.spoil(m);
        INFO("field ", b.field);
        CHECK_THROWS_AS(scanrast::validate(m), scanrast::error);
        CHECK_THROWS_AS(scanrast::validate(m), std::invalid_argument);
        const std::string msg = error_message([&] { scanrast::validate(m, "draw 7 material"); });
        INFO("message: ", msg);
        CHECK(contains(msg, std::string(".") + b.field));
        CHECK(contains(msg, "draw 7 material"));
    }
}

TEST_CASE("validate(Light): non-finite fields, bad w, bad attenuation, bad spot parameters throw") {
    CHECK_NOTHROW(scanrast::validate(Light{}));
    CHECK_NOTHROW(scanrast::validate(scanrast::point_light({1, 2, 3}, glm::vec3(1.0f), {1.0f, 0.1f, 0.01f})));
    CHECK_NOTHROW(scanrast::validate(scanrast::directional_light({0, 1, 0}, glm::vec3(0.5f))));
    CHECK_NOTHROW(scanrast::validate(scanrast::spot_light({0, 0, 0}, {0, 0, -1}, 45.0f, 10.0f, glm::vec3(1.0f))));
    // Limits that are allowed: cutoff 0, 90, 180; exponent 0 and 128; a coefficient of 0 if another is not.
    {
        const std::array<Light, 6> edge{{
            scanrast::spot_light({0, 0, 0}, {0, 0, -1}, 0.0f, 0.0f, glm::vec3(1.0f)),
            scanrast::spot_light({0, 0, 0}, {0, 0, -1}, 90.0f, 128.0f, glm::vec3(1.0f)),
            scanrast::spot_light({0, 0, 0}, {0, 0, -1}, 180.0f, 1.0f, glm::vec3(1.0f)),
            scanrast::point_light({0, 0, 0}, glm::vec3(1.0f), {0.0f, 0.0f, 1.0f}),
            scanrast::point_light({0, 0, 0}, glm::vec3(1.0f), {0.0f, 1.0f, 0.0f}),
            scanrast::point_light({0, 0, 0}, glm::vec3(-1.0f)),  // negative colours are finite
        }};
        for (const Light& l : edge) CHECK_NOTHROW(scanrast::validate(l));
    }

    struct Bad {
        const char* field;
        void (*spoil)(Light&);
    };
    const std::array<Bad, 22> bad{{
        {"position", [](Light& l) { l.position.x = qnan; }},
        {"position", [](Light& l) { l.position.z = infinity; }},
        {"position", [](Light& l) { l.position.w = qnan; }},
        {"position", [](Light& l) { l.position.w = 0.5f; }},
        {"position", [](Light& l) { l.position.w = 2.0f; }},
        {"position", [](Light& l) { l.position.w = -1.0f; }},
        {"ambient", [](Light& l) { l.ambient.y = qnan; }},
        {"diffuse", [](Light& l) { l.diffuse.x = infinity; }},
        {"specular", [](Light& l) { l.specular.z = qnan; }},
        {"attenuation", [](Light& l) { l.attenuation.constant = -1.0f; }},
        {"attenuation", [](Light& l) { l.attenuation.linear = -0.1f; }},
        {"attenuation", [](Light& l) { l.attenuation.quadratic = -0.01f; }},
        {"attenuation",
         [](Light& l) {
             l.attenuation = {0.0f, 0.0f, 0.0f};
         }},
        {"attenuation", [](Light& l) { l.attenuation.linear = qnan; }},
        {"spot_direction", [](Light& l) { l.spot_direction.x = qnan; }},
        {"spot_direction", [](Light& l) { l.spot_direction = glm::vec3(0.0f); }},
        {"spot_exponent", [](Light& l) { l.spot_exponent = -1.0f; }},
        {"spot_exponent", [](Light& l) { l.spot_exponent = 129.0f; }},
        {"spot_exponent", [](Light& l) { l.spot_exponent = qnan; }},
        {"spot_cutoff", [](Light& l) { l.spot_cutoff = 91.0f; }},
        {"spot_cutoff", [](Light& l) { l.spot_cutoff = -1.0f; }},
        {"spot_cutoff", [](Light& l) { l.spot_cutoff = 179.0f; }},
    }};
    const Light good = scanrast::spot_light({1, 2, 3}, {0, -1, 0}, 30.0f, 4.0f, glm::vec3(1.0f), {1.0f, 0.1f, 0.0f});
    REQUIRE_NOTHROW(scanrast::validate(good));
    for (const Bad& b : bad) {
        Light l = good;
        b.spoil(l);
        INFO("field ", b.field);
        CHECK_THROWS_AS(scanrast::validate(l), scanrast::error);
        CHECK_THROWS_AS(scanrast::validate(l), std::invalid_argument);
        const std::string msg = error_message([&] { scanrast::validate(l, "light 3"); });
        INFO("message: ", msg);
        CHECK(contains(msg, std::string(".") + b.field));
        CHECK(contains(msg, "light 3"));
    }
    // A NaN cutoff is neither 180 nor in [0, 90].
    Light nan_cutoff = good;
    nan_cutoff.spot_cutoff = qnan;
    CHECK_THROWS_AS(scanrast::validate(nan_cutoff), scanrast::error);
}

// ===========================================================================
// Eye space
// ===========================================================================

TEST_CASE("to_eye_space: positions by the view, directional w stays 0, spot direction by the upper 3x3") {
    // view = R_y(90 degrees) T(-1, -2, -3). R_y(90) maps (x, y, z) to (z, y, -x).
    const glm::mat4 view = glm::rotate(glm::mat4(1.0f), float(pi / 2.0), glm::vec3(0.0f, 1.0f, 0.0f)) *
                           glm::translate(glm::mat4(1.0f), glm::vec3(-1.0f, -2.0f, -3.0f));

    SUBCASE("a point light") {
        // (4, 5, 6) - (1, 2, 3) = (3, 3, 3) -> (3, 3, -3).
        Light l = scanrast::point_light({4.0f, 5.0f, 6.0f}, {0.9f, 0.8f, 0.7f}, {1.0f, 0.2f, 0.03f});
        l.ambient = {0.1f, 0.2f, 0.3f};
        const Light e = scanrast::to_eye_space(l, view);
        CHECK_NEAR3(glm::vec3(e.position), glm::dvec3(3.0, 3.0, -3.0), tol);
        CHECK(e.position.w == 1.0f);
        // Everything else as it was.
        CHECK(e.ambient == l.ambient);
        CHECK(e.diffuse == l.diffuse);
        CHECK(e.specular == l.specular);
        CHECK(e.attenuation.constant == l.attenuation.constant);
        CHECK(e.attenuation.linear == l.attenuation.linear);
        CHECK(e.attenuation.quadratic == l.attenuation.quadratic);
        CHECK(e.spot_cutoff == l.spot_cutoff);
        CHECK(e.spot_exponent == l.spot_exponent);
    }

    SUBCASE("a directional light: rotated, not translated, w = 0") {
        // (0, 0, 1, 0): the translation has no effect on w = 0; (0, 0, 1) -> (1, 0, 0).
        const Light e = scanrast::to_eye_space(scanrast::directional_light({0.0f, 0.0f, 1.0f}, glm::vec3(1.0f)), view);
        CHECK(e.position.w == 0.0f);
        CHECK(e.is_directional());
        CHECK_NEAR3(glm::vec3(e.position), glm::dvec3(1.0, 0.0, 0.0), tol);
        // A pure translation leaves a direction alone.
        const glm::mat4 shift = glm::translate(glm::mat4(1.0f), glm::vec3(10.0f, 20.0f, 30.0f));
        const Light s = scanrast::to_eye_space(scanrast::directional_light({0.6f, 0.0f, 0.8f}, glm::vec3(1.0f)), shift);
        CHECK(s.position.w == 0.0f);
        CHECK_NEAR3(glm::vec3(s.position), glm::dvec3(0.6, 0.0, 0.8), tol);
    }

    SUBCASE("a spot light: position by the view, direction by the upper 3x3") {
        // Position (1, 2, 4) - (1, 2, 3) = (0, 0, 1) -> (1, 0, 0); direction (1, 0, 0) -> (0, 0, -1).
        const Light e = scanrast::to_eye_space(
            scanrast::spot_light({1.0f, 2.0f, 4.0f}, {1.0f, 0.0f, 0.0f}, 25.0f, 3.0f, glm::vec3(1.0f)), view);
        CHECK_NEAR3(glm::vec3(e.position), glm::dvec3(1.0, 0.0, 0.0), tol);
        CHECK(e.position.w == 1.0f);
        CHECK_NEAR3(e.spot_direction, glm::dvec3(0.0, 0.0, -1.0), tol);
        CHECK(e.spot_cutoff == 25.0f);
        CHECK(e.spot_exponent == 3.0f);
        // Translation alone does not move a direction.
        const glm::mat4 shift = glm::translate(glm::mat4(1.0f), glm::vec3(10.0f, 20.0f, 30.0f));
        const Light s = scanrast::to_eye_space(
            scanrast::spot_light({1.0f, 2.0f, 4.0f}, {0.0f, -1.0f, 0.0f}, 25.0f, 3.0f, glm::vec3(1.0f)), shift);
        CHECK_NEAR3(glm::vec3(s.position), glm::dvec3(11.0, 22.0, 34.0), tol);
        CHECK_NEAR3(s.spot_direction, glm::dvec3(0.0, -1.0, 0.0), tol);
    }

    SUBCASE("a rigid view: the diffuse term is the same in world and eye space") {
        // Diffuse depends only on the light, the point and the normal, so
        // moving all three by a rigid view must not change it.
        const glm::mat4 rigid = glm::lookAt(glm::vec3(2.0f, 3.0f, 6.0f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
        const Material m = matte({0.7f, 0.6f, 0.5f});
        const glm::vec3 p_world{0.5f, 0.2f, -0.3f};
        const glm::vec3 n_world = glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f));
        const glm::vec3 p_eye = glm::vec3(rigid * glm::vec4(p_world, 1.0f));
        const glm::vec3 n_eye = glm::mat3(rigid) * n_world;
        const std::array<Light, 3> lights{
            scanrast::point_light({1.0f, 3.0f, 1.0f}, glm::vec3(1.0f), {1.0f, 0.2f, 0.05f}),
            scanrast::directional_light({-0.2f, 1.0f, 0.4f}, glm::vec3(1.0f)),
            scanrast::spot_light({0.0f, 4.0f, 0.0f}, {0.1f, -1.0f, -0.1f}, 35.0f, 5.0f, glm::vec3(1.0f))};
        for (const Light& l : lights)
            for (LightingModel model : models) {
                INFO("model ", model_name(model), ", light w = ", l.position.w, ", cutoff ", l.spot_cutoff);
                const glm::vec3 world = scanrast::light_terms(model, l, m, p_world, n_world).diffuse;
                const glm::vec3 eye =
                    scanrast::light_terms(model, scanrast::to_eye_space(l, rigid), m, p_eye, n_eye).diffuse;
                REQUIRE(world.x > 0.01f);  // lit, so the comparison means something
                CHECK_NEAR3(eye, d(world), tol);
            }
    }
}
