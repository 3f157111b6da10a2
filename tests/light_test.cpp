// The area light of light.hpp: its samples, its error cases, and the grid of
// point lights against the integral it approximates.
//
// A rectangle of area A and total intensity I, every element dA of it an
// isotropic point light of intensity I dA / A, gives a Lambertian receiver at
// p with unit normal N (diffuse term only, kd = 1, no attenuation beyond the
// inverse square law) the irradiance
//   E = I / A  \int_rect max(0, N.l) / d^2 dA,   d = |q - p|, l = (q - p) / d.
// area_light's n x n samples at the cell centres, each of intensity I / n^2,
// are the midpoint rule for this integral, so the sum of their diffuse terms
// (attenuation 1 / d^2) must approach E, the error falling as 1 / n^2 where
// the integrand is smooth. E is worked out in closed form below and checked
// against a fine numerical integration of the same integrand.

#include <doctest/doctest.h>

#include "support/check.hpp"

#include <scanrast/error.hpp>
#include <scanrast/light.hpp>
#include <scanrast/lighting.hpp>
#include <scanrast/material.hpp>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace {

using scanrast::Attenuation;
using scanrast::Light;

constexpr float qnan = std::numeric_limits<float>::quiet_NaN();
constexpr float infinity = std::numeric_limits<float>::infinity();
constexpr Attenuation inverse_square{0.0f, 0.0f, 1.0f};

using test_support::error_message;

bool contains(const std::string& s, std::string_view part) { return s.find(part) != std::string::npos; }

// The sum of the lights' diffuse terms (red channel) at p with normal n, for kd = 1.
double diffuse_sum(const std::vector<Light>& lights, glm::vec3 p, glm::vec3 n) {
    scanrast::Material white;
    white.ambient = glm::vec3(0.0f);
    white.diffuse = glm::vec3(1.0f);
    white.specular = glm::vec3(0.0f);
    double sum = 0.0;
    for (const Light& l : lights) sum += double(scanrast::phong_terms(l, white, p, n).diffuse.x);
    return sum;
}

// A rectangle [x1, x2] x [y1, y2] in the plane z = h > 0, in coordinates
// centred on the receiver, and the receiver's unit normal (nx, 0, nz).
struct Setting {
    double x1, x2, y1, y2, h;
    double nx, nz;
};

// max(0, N.(q - p)) / |q - p|^3 at q = (x, y, h): the integrand max(0, N.l) / d^2.
double integrand(const Setting& s, double x, double y) {
    const double r = std::sqrt(x * x + y * y + s.h * s.h);
    return std::max(0.0, s.nx * x + s.nz * s.h) / (r * r * r);
}

// \int integrand dA in closed form. With r = sqrt(x^2 + y^2 + h^2), the
// mixed derivative d^2/dx dy of
//   atan(x y / (h r))  is  h / r^3   (the solid angle subtended, per area)
//   -ln(y + r)         is  x / r^3,
// so each term integrates to its antiderivative at the four corners.
// N.(q - p) = nx x + nz h > 0 for x > -nz h / nx (nx > 0): the part of the
// rectangle behind the receiver is cut off along a line parallel to y.
double exact_integral(const Setting& s) {
    REQUIRE(s.nx >= 0.0);
    REQUIRE(s.h > 0.0);
    double x1 = s.x1;
    if (s.nx > 0.0)
        x1 = std::max(x1, -s.nz * s.h / s.nx);
    else if (s.nz <= 0.0)
        return 0.0;
    if (x1 >= s.x2) return 0.0;
    const auto at = [&](double x, double y) {
        const double r = std::sqrt(x * x + y * y + s.h * s.h);
        return s.nz * std::atan(x * y / (s.h * r)) - s.nx * std::log(y + r);
    };
    return at(s.x2, s.y2) - at(x1, s.y2) - at(s.x2, s.y1) + at(x1, s.y1);
}

// The midpoint rule with m x m cells, in double.
double midpoint_integral(const Setting& s, int m) {
    const double dx = (s.x2 - s.x1) / m, dy = (s.y2 - s.y1) / m;
    double sum = 0.0;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) sum += integrand(s, s.x1 + (i + 0.5) * dx, s.y1 + (j + 0.5) * dy);
    return sum * dx * dy;
}

// The receiver, a rectangle above it with edges along x and y, and three
// normals: facing the rectangle's plane, tilted with all of the rectangle in
// front, tilted so far that part of it is behind the receiver (x < -0.3, not
// on a cell edge of any of the grids below).
const glm::vec3 receiver{0.5f, -0.25f, -4.0f};
const glm::vec3 rect_centre = receiver + glm::vec3(0.25f, -0.125f, 1.0f);
const glm::vec3 rect_u{2.0f, 0.0f, 0.0f};
const glm::vec3 rect_v{0.0f, 1.5f, 0.0f};
struct Normal {
    const char* name;
    glm::vec3 n;
    bool smooth;  // the whole rectangle in front of the receiver
};
const std::array<Normal, 3> normals{{{"facing", {0.0f, 0.0f, 1.0f}, true},
                                     {"tilted", glm::normalize(glm::vec3(0.5f, 0.0f, 1.0f)), true},
                                     {"partly behind", glm::normalize(glm::vec3(1.0f, 0.0f, 0.3f)), false}}};

Setting setting(glm::vec3 n) {
    const glm::dvec3 c = glm::dvec3(rect_centre) - glm::dvec3(receiver);
    const double hu = 0.5 * double(rect_u.x), hv = 0.5 * double(rect_v.y);
    return {c.x - hu, c.x + hu, c.y - hv, c.y + hv, c.z, double(n.x), double(n.z)};
}

}  // namespace

// ===========================================================================
// The samples
// ===========================================================================

TEST_CASE("area_light: n x n point lights at the cell centres, sharing the colour evenly") {
    // A rectangle in no particular orientation: u.v = -1 + 1 + 0 = 0.
    const glm::vec3 centre{1.0f, 2.0f, -3.0f};
    const glm::vec3 u{2.0f, 1.0f, 0.0f}, v{-0.5f, 1.0f, 1.5f};
    const glm::vec3 colour{1.6f, 0.8f, 0.4f}, ambient{0.05f, 0.1f, 0.2f};
    const Attenuation k{1.0f, 0.5f, 0.25f};
    // Coordinates in the (u, v) basis through the dual basis: q - centre = a u + b v.
    const glm::dvec3 du(u), dv(v);
    const double uu = glm::dot(du, du), uv = glm::dot(du, dv), vv = glm::dot(dv, dv), det = uu * vv - uv * uv;
    for (int n : {1, 2, 3, 5, 8, 16}) {
        INFO("n ", n);
        const std::vector<Light> lights = scanrast::area_light(centre, u, v, n, colour, ambient, k);
        REQUIRE(lights.size() == std::size_t(n) * std::size_t(n));

        glm::dvec3 mean(0.0), diffuse(0.0), specular(0.0), ambient_sum(0.0);
        std::map<long, int> a_count, b_count;  // cell index -> samples in that row / column
        std::set<std::pair<long, long>> cells;
        for (const Light& l : lights) {
            CHECK(l.position.w == 1.0f);
            CHECK(!l.is_spot());
            CHECK(l.attenuation.constant == k.constant);
            CHECK(l.attenuation.linear == k.linear);
            CHECK(l.attenuation.quadratic == k.quadratic);
            CHECK(l.diffuse == l.specular);
            CHECK(l.diffuse == lights.front().diffuse);  // an even split
            CHECK_NOTHROW(scanrast::validate(l));
            const glm::dvec3 q = glm::dvec3(glm::vec3(l.position)) - glm::dvec3(centre);
            const double qu = glm::dot(q, du), qv = glm::dot(q, dv);
            const double a = (vv * qu - uv * qv) / det, b = (uu * qv - uv * qu) / det;
            // Inside the rectangle, and in its plane.
            CHECK(std::abs(a) < 0.5);
            CHECK(std::abs(b) < 0.5);
            CHECK(glm::length(q - a * du - b * dv) < 1e-5);
            // At a cell centre: a = (i + 1/2) / n - 1/2 for a whole i in [0, n).
            const double i = (a + 0.5) * n - 0.5, j = (b + 0.5) * n - 0.5;
            CHECK(std::abs(i - std::round(i)) < 1e-4);
            CHECK(std::abs(j - std::round(j)) < 1e-4);
            ++a_count[std::lround(i)];
            ++b_count[std::lround(j)];
            cells.insert({std::lround(i), std::lround(j)});
            mean += glm::dvec3(glm::vec3(l.position));
            diffuse += glm::dvec3(l.diffuse);
            specular += glm::dvec3(l.specular);
            ambient_sum += glm::dvec3(l.ambient);
        }
        // One sample in every cell: n rows of n and n columns of n.
        CHECK(cells.size() == lights.size());
        CHECK(a_count.size() == std::size_t(n));
        CHECK(b_count.size() == std::size_t(n));
        for (const auto& [index, count] : a_count) CHECK((index >= 0 && index < n && count == n));
        for (const auto& [index, count] : b_count) CHECK((index >= 0 && index < n && count == n));

        mean /= double(lights.size());
        for (int c = 0; c < 3; ++c) {
            INFO("component ", c);
            CHECK(std::abs(mean[c] - double(centre[c])) < 1e-5);
            CHECK(std::abs(diffuse[c] - double(colour[c])) < 1e-6 * double(colour[c]));
            CHECK(std::abs(specular[c] - double(colour[c])) < 1e-6 * double(colour[c]));
            CHECK(std::abs(ambient_sum[c] - double(ambient[c])) < 1e-6 * double(ambient[c]));
        }
    }
}

TEST_CASE("area_light: one sample is the point light at the centre") {
    const glm::vec3 centre{0.5f, 1.5f, -2.0f}, colour{0.9f, 0.8f, 0.7f}, ambient{0.1f, 0.2f, 0.3f};
    const Attenuation k{1.0f, 0.1f, 0.01f};
    const std::vector<Light> one = scanrast::area_light(centre, {3, 0, 0}, {0, 0, 2}, 1, colour, ambient, k);
    REQUIRE(one.size() == 1);
    Light want = scanrast::point_light(centre, colour, k);
    want.ambient = ambient;
    CHECK(one[0].position == want.position);
    CHECK(one[0].diffuse == want.diffuse);
    CHECK(one[0].specular == want.specular);
    CHECK(one[0].ambient == want.ambient);
    // Without ambient and attenuation given: none, and none.
    const Light plain = scanrast::area_light(centre, {3, 0, 0}, {0, 0, 2}, 1, colour).front();
    CHECK(plain.ambient == glm::vec3(0.0f));
    CHECK(scanrast::attenuation(plain.attenuation, 7.0f) == 1.0f);
}

// ===========================================================================
// Against the integral
// ===========================================================================

TEST_CASE("area_light: the closed-form reference agrees with a fine numerical integration") {
    for (const Normal& normal : normals) {
        INFO(normal.name);
        const Setting s = setting(normal.n);
        const double exact = exact_integral(s);
        REQUIRE(exact > 0.1);
        // The midpoint rule with 1000 x 1000 cells in double: cells of 2e-3 x 1.5e-3,
        // an error of order h^2 / 24 relative to an integrand that varies on a scale of 1.
        const double fine = midpoint_integral(s, 1000);
        INFO("closed form ", exact, ", numerical ", fine);
        CHECK(std::abs(fine - exact) <= 1e-5 * exact);
    }
    // A rectangle wholly behind the receiver gets nothing.
    // (N.(q - p) = 0 at x = 2, beyond the rectangle's far edge x = 1.25.)
    CHECK(exact_integral(setting(glm::normalize(glm::vec3(0.5f, 0.0f, -1.0f)))) == 0.0);
}

TEST_CASE("area_light: the grid's irradiance converges to the integral as n grows") {
    const float intensity = 1.6f;
    const Setting facing = setting(normals[0].n);
    const double area = (facing.x2 - facing.x1) * (facing.y2 - facing.y1);
    for (const Normal& normal : normals) {
        const double want = double(intensity) / area * exact_integral(setting(normal.n));
        std::array<double, 4> error{};
        const std::array<int, 4> ns{2, 4, 8, 16};
        for (std::size_t i = 0; i < ns.size(); ++i) {
            const std::vector<Light> lights =
                scanrast::area_light(rect_centre, rect_u, rect_v, ns[i], glm::vec3(intensity), {}, inverse_square);
            const double got = diffuse_sum(lights, receiver, normal.n);
            error[i] = std::abs(got - want) / want;
        }
        MESSAGE(std::string(normal.name) << ": relative error at n = 2, 4, 8, 16: " << error[0] << ", " << error[1]
                                         << ", " << error[2] << ", " << error[3]);
        INFO(normal.name, ": relative errors ", error[0], ", ", error[1], ", ", error[2], ", ", error[3]);
        // The midpoint rule: an error of order 1 / n^2 for a smooth integrand,
        // so each doubling of n cuts it by about 4 (at least 3 here); where the
        // integrand has a kink (part of the rectangle behind the receiver) the
        // rate is not guaranteed at every step, only overall.
        if (normal.smooth) {
            for (std::size_t i = 1; i < ns.size(); ++i) {
                INFO("n ", ns[i - 1], " -> ", ns[i]);
                CHECK(error[i] * 3.0 <= error[i - 1]);
            }
        } else {
            CHECK(error[3] * 16.0 <= error[0]);
        }
        // 1% at n = 16, for a rectangle as wide as its distance from the receiver.
        CHECK(error[3] < 1e-2);
    }
}

TEST_CASE("area_light: far away it lights like a point light of the same total intensity") {
    // The receiver on the rectangle's normal through its centre, at distance D,
    // facing it. A sample s off that axis is at d = sqrt(D^2 + s^2) >= D, with
    // cos = D / d and att(d) / att(D) >= D^2 / d^2 for att = 1 / (a + c d^2);
    // so with s <= r = |u + v| / 2 its diffuse term is between (D / d)^3 >=
    // 1 - 3 r^2 / (2 D^2) and 1 times its share of the point light's: the grid is
    // below the point light by at most 3 r^2 / (2 D^2) relative.
    const glm::vec3 colour{1.6f, 1.2f, 0.8f};
    const glm::vec3 n{0.0f, 0.0f, 1.0f};
    const double r2 = 0.25 * double(glm::dot(rect_u + rect_v, rect_u + rect_v));
    double last = 1.0;
    for (float distance : {25.0f, 50.0f, 100.0f, 200.0f}) {
        INFO("distance ", distance);
        const glm::vec3 p = rect_centre - distance * n;
        const double bound = 1.5 * r2 / (double(distance) * double(distance));
        for (const Attenuation& k : {inverse_square, Attenuation{1.0f, 0.0f, 0.25f}})
            for (int samples : {2, 8}) {
                INFO("attenuation ", k.constant, " ", k.linear, " ", k.quadratic, ", n ", samples);
                const std::vector<Light> grid =
                    scanrast::area_light(rect_centre, rect_u, rect_v, samples, colour, {}, k);
                const std::vector<Light> point{scanrast::point_light(rect_centre, colour, k)};
                scanrast::Material white;
                white.ambient = white.specular = glm::vec3(0.0f);
                white.diffuse = glm::vec3(1.0f);
                for (int c = 0; c < 3; ++c) {
                    double got = 0.0;
                    for (const Light& l : grid) got += double(scanrast::phong_terms(l, white, p, n).diffuse[c]);
                    const double want = double(scanrast::phong_terms(point[0], white, p, n).diffuse[c]);
                    INFO("channel ", c, ": grid ", got, ", point ", want, ", bound ", bound);
                    REQUIRE(want > 0.0);
                    const double below = (want - got) / want;
                    CHECK(below >= -1e-5);  // never brighter (float rounding aside)
                    CHECK(below <= bound + 1e-5);
                    if (c == 0 && samples == 8 && k.constant == 0.0f) {
                        CHECK(below < last);  // closer as it gets further away
                        last = below;
                    }
                }
            }
    }
    CHECK(last < 1e-4);
}

// ===========================================================================
// Bad input
// ===========================================================================

TEST_CASE("area_light: bad input throws scanrast::error naming the parameter") {
    const glm::vec3 c{0.0f, 1.5f, 0.0f}, u{3.0f, 0.0f, 0.0f}, v{0.0f, 0.0f, 2.0f}, white(1.0f), dim(0.05f);
    REQUIRE_NOTHROW(scanrast::area_light(c, u, v, 4, white, dim, {}));
    // Allowed: a tiny rectangle (its cross product would underflow in float), a
    // parallelogram, negative colours (as validate(Light) allows them).
    CHECK(scanrast::area_light(c, 1e-30f * u, 1e-30f * v, 2, white).size() == 4);
    CHECK(scanrast::area_light(c, u, v + 0.5f * u, 2, white).size() == 4);
    CHECK(scanrast::area_light(c, u, v, 2, -white).size() == 4);

    struct Bad {
        const char* name;
        std::vector<Light> (*make)();
    };
    static const glm::vec3 sc{0.0f, 1.5f, 0.0f}, su{3.0f, 0.0f, 0.0f}, sv{0.0f, 0.0f, 2.0f}, sw(1.0f);
    const std::array<Bad, 19> bad{{
        {"samples_per_side", [] { return scanrast::area_light(sc, su, sv, 0, sw); }},
        {"samples_per_side", [] { return scanrast::area_light(sc, su, sv, -3, sw); }},
        {"samples_per_side", [] { return scanrast::area_light(sc, su, sv, INT_MIN, sw); }},
        {"samples_per_side", [] { return scanrast::area_light(sc, su, sv, scanrast::max_area_light_samples + 1, sw); }},
        {"samples_per_side", [] { return scanrast::area_light(sc, su, sv, INT_MAX, sw); }},
        {"centre",
         [] {
             return scanrast::area_light({qnan, 0, 0}, su, sv, 2, sw);
         }},
        {"centre",
         [] {
             return scanrast::area_light({0, 0, -infinity}, su, sv, 2, sw);
         }},
        {"edge_u",
         [] {
             return scanrast::area_light(sc, {0, qnan, 0}, sv, 2, sw);
         }},
        {"edge_v",
         [] {
             return scanrast::area_light(sc, su, {0, 0, infinity}, 2, sw);
         }},
        {"colour",
         [] {
             return scanrast::area_light(sc, su, sv, 2, {1, qnan, 1});
         }},
        {"ambient",
         [] {
             return scanrast::area_light(sc, su, sv, 2, sw, {0, 0, infinity});
         }},
        {"edge_u and edge_v", [] { return scanrast::area_light(sc, glm::vec3(0.0f), sv, 2, sw); }},
        {"edge_u and edge_v", [] { return scanrast::area_light(sc, su, glm::vec3(0.0f), 2, sw); }},
        {"edge_u and edge_v", [] { return scanrast::area_light(sc, su, -0.5f * su, 2, sw); }},
        {"k (attenuation)",
         [] {
             return scanrast::area_light(sc, su, sv, 2, sw, {}, {-1.0f, 0.0f, 0.0f});
         }},
        {"k (attenuation)",
         [] {
             return scanrast::area_light(sc, su, sv, 2, sw, {}, {0.0f, 0.0f, 0.0f});
         }},
        {"k (attenuation)",
         [] {
             return scanrast::area_light(sc, su, sv, 2, sw, {}, {1.0f, qnan, 0.0f});
         }},
        // Finite, but the corners are not.
        {"centre + edges/2",
         [] {
             return scanrast::area_light({3e38f, 0, 0}, {1e38f, 0, 0}, {0, 1e38f, 0}, 16, sw);
         }},
        {"centre + edges/2",
         [] {
             return scanrast::area_light({-3e38f, 0, 0}, {3e38f, 0, 0}, sv, 2, sw);
         }},
    }};
    for (const Bad& b : bad) {
        INFO("expected to name ", b.name);
        CHECK_THROWS_AS(b.make(), scanrast::error);
        CHECK_THROWS_AS(b.make(), std::invalid_argument);
        const std::string msg = error_message([&] { (void)b.make(); });
        INFO("message: ", msg);
        CHECK(contains(msg, "area_light"));
        CHECK(contains(msg, b.name));
    }
    CHECK(scanrast::area_light(sc, su, sv, scanrast::max_area_light_samples, sw).size() ==
          std::size_t(scanrast::max_area_light_samples) * std::size_t(scanrast::max_area_light_samples));
}
