// Attribute interpolation across triangles and the conversion of colours to
// 8 bits: constant colours stay exact, colours are perspective-correct (or
// screen-linear on request), window depth is linear in screen space, flat
// shading takes the last vertex's colour, and an 8-bit buffer stores the
// 8-bit conversion (to_unorm8 itself is tested in framebuffer_test.cpp).
//
// Expected values come from the definitions, evaluated in double precision
// from the window positions of the vertices, never from the code under test.
// Random cases use std::mt19937 seeded with a literal plus the case number;
// a failure reports the seed, which reproduces that case on its own.

#include <doctest/doctest.h>

#include "support/images.hpp"
#include "support/oracles.hpp"
#include "support/random.hpp"

#include <scanrast/framebuffer.hpp>
#include <scanrast/pipeline.hpp>
#include <scanrast/raster.hpp>
#include <scanrast/setup.hpp>
#include <scanrast/vertex.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace {

using test_support::cross;
using test_support::Fix;
using test_support::i64;
using test_support::ndc_of;
using test_support::one;
using test_support::oracle_covers;
using test_support::rand_int;
using test_support::rand_real;
using test_support::rgba8_oracle;

using scanrast::ClipVertex;
using scanrast::CullMode;
using scanrast::Options;
using scanrast::Stats;

double window_coordinate(i64 f) { return double(f) / 256.0 + 0.5; }

// Screen-space barycentric coordinates of the centre of pixel (px, py), in
// double, from the window positions (x_i, y_i).
std::array<double, 3> screen_barycentrics(const std::array<glm::dvec2, 3>& v, int px, int py) {
    const glm::dvec2 p(px + 0.5, py + 0.5);
    const auto edge = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 q) {
        return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
    };
    const double area = edge(v[0], v[1], v[2]);
    return {edge(v[1], v[2], p) / area, edge(v[2], v[0], p) / area, edge(v[0], v[1], p) / area};
}

std::array<glm::dvec2, 3> window_positions(const std::array<Fix, 3>& t) {
    std::array<glm::dvec2, 3> w;
    for (std::size_t i = 0; i < 3; ++i) w[i] = {window_coordinate(t[i].x), window_coordinate(t[i].y)};
    return w;
}

// A clip-space vertex whose window position is the fixed-point point f, at z_ndc and clip w.
ClipVertex vertex_at(Fix f, int width, int height, float z_ndc, float w, glm::vec4 colour) {
    ClipVertex v;
    v.position = glm::vec4(float(double(ndc_of(f.x, 0, width)) * w), float(double(ndc_of(f.y, 0, height)) * w),
                           float(double(z_ndc) * w), w);
    v.colour = colour;
    return v;
}

glm::vec4 random_colour(std::mt19937& rng) {
    return {float(rand_real(rng, 0.02, 0.98)), float(rand_real(rng, 0.02, 0.98)), float(rand_real(rng, 0.02, 0.98)),
            float(rand_real(rng, 0.02, 0.98))};
}

// A random triangle with vertices on the 1/256 grid within window [lo, hi]^2,
// at least a few pixels across, so that it covers pixels.
std::array<Fix, 3> random_triangle(std::mt19937& rng, double lo, double hi) {
    for (;;) {
        std::array<Fix, 3> t;
        for (Fix& p : t)
            p = {rand_int(rng, i64((lo - 0.5) * 256.0), i64((hi - 0.5) * 256.0)),
                 rand_int(rng, i64((lo - 0.5) * 256.0), i64((hi - 0.5) * 256.0))};
        if (std::abs(cross(t[0], t[1], t[2])) > 40 * one * one) return t;
    }
}

std::string describe(glm::vec4 v) {
    return "(" + std::to_string(v.r) + ", " + std::to_string(v.g) + ", " + std::to_string(v.b) + ", " +
           std::to_string(v.a) + ")";
}

double max_abs_difference(glm::vec4 a, glm::dvec4 b) {
    double m = 0.0;
    for (int i = 0; i < 4; ++i) m = std::max(m, std::abs(double(a[i]) - b[i]));
    return m;
}

Options plain() {
    Options o;
    o.cull = CullMode::none;
    o.depth_test = false;
    o.path = scanrast::Path::reference;  // the reference's exact values (clip_input_test holds the fast path to it)
    return o;
}

}  // namespace

// ===========================================================================
// 1. Constant colour
// ===========================================================================

TEST_CASE("a constant colour is exact in 8 bits and in float") {
    const int W = 64, H = 64;
    // 0.3f 255 = 76.5000030... rounds to 76.5 in float, a tie, to even: 76.
    // 0.5 255 = 127.5 exactly: 128. 0.7f 255 = 178.4999969... is 178.5 in float: 178.
    const glm::vec4 fixed_colour(0.3f, 0.5f, 0.7f, 1.0f);
    const scanrast::Rgba8 fixed_expected{76, 128, 178, 255};
    CHECK(rgba8_oracle(fixed_colour) == fixed_expected);
    int covered = 0;
    for (std::uint32_t k = 0; k < 200; ++k) {
        const std::uint32_t seed = 1000u + k;
        std::mt19937 rng(seed);
        INFO("seed ", seed, " case ", k);
        const glm::vec4 c = k % 2 == 0 ? fixed_colour : random_colour(rng);
        const scanrast::Rgba8 expected8 = k % 2 == 0 ? fixed_expected : rgba8_oracle(c);
        const std::array<Fix, 3> t = random_triangle(rng, -6.0, W + 6.0);
        std::vector<ClipVertex> v;
        for (const Fix& f : t) {
            const float w = k % 4 < 2 ? 1.0f : float(rand_real(rng, 0.1, 10.0));
            v.push_back(vertex_at(f, W, H, float(rand_real(rng, -0.9, 0.9)), w, c));
        }
        scanrast::Framebuffer fb8(W, H);
        scanrast::FramebufferF fbf(W, H);
        fb8.clear(glm::vec4(0.0f));
        fbf.clear(glm::vec4(0.0f));
        scanrast::draw_triangles(fb8, std::span<const ClipVertex>(v), plain());
        scanrast::draw_triangles(fbf, std::span<const ClipVertex>(v), plain());
        int bad8 = 0, badf = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const bool in = oracle_covers(t, x, y);
                covered += in ? 1 : 0;
                if (fb8.colour(x, y) != (in ? expected8 : scanrast::Rgba8{})) ++bad8;
                const glm::vec4 want = in ? c : glm::vec4(0.0f);
                if (max_abs_difference(fbf.colour(x, y), glm::dvec4(want)) > 1e-7) ++badf;
            }
        CHECK(bad8 == 0);
        CHECK(badf == 0);
    }
    CHECK(covered > 50000);
}

TEST_CASE("a constant colour stays exact where the near plane clips the triangle") {
    const int W = 64, H = 64;
    {
        int written = 0;
        for (std::uint32_t k = 0; k < 100; ++k) {
            const std::uint32_t seed = 1500u + k;
            std::mt19937 rng(seed);
            INFO("seed ", seed, " case ", k);
            const glm::vec4 c = random_colour(rng);
            std::vector<ClipVertex> v;
            for (int i = 0; i < 3; ++i) {
                ClipVertex p;
                const float w = float(rand_real(rng, 0.5, 2.0));
                const double x = rand_real(rng, -1.0, 1.0), y = rand_real(rng, -1.0, 1.0),
                             z = rand_real(rng, -0.9, 0.9);
                p.position = glm::vec4(float(x) * w, float(y) * w, float(z) * w, w);
                p.colour = c;
                v.push_back(p);
            }
            v[std::size_t(k % 3)].position.z = -2.0f * v[std::size_t(k % 3)].position.w;  // behind the near plane
            scanrast::Framebuffer fb8(W, H);
            scanrast::FramebufferF fbf(W, H);
            fb8.clear(glm::vec4(0.0f));
            fbf.clear(glm::vec4(0.0f));
            const Stats s = scanrast::draw_triangles(fb8, std::span<const ClipVertex>(v), plain());
            scanrast::draw_triangles(fbf, std::span<const ClipVertex>(v), plain());
            CHECK(s.clipped == 1);
            std::uint64_t n = 0;
            int bad = 0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    if (fbf.colour(x, y).a == 0.0f) continue;  // not drawn
                    ++n;
                    if (max_abs_difference(fbf.colour(x, y), glm::dvec4(c)) > 1e-7) ++bad;
                    if (fb8.colour(x, y) != rgba8_oracle(c)) ++bad;
                }
            CHECK(bad == 0);
            CHECK(n == s.fragments_shaded);
            written += int(n);
        }
        CHECK(written > 10000);
    }
}

// ===========================================================================
// 2, 3. Perspective-correct and screen-linear colour
// ===========================================================================

namespace {

enum class Weights { w124, w421, random };

struct InterpolationCase {
    std::array<Fix, 3> t;
    std::array<float, 3> w, z;
    std::array<glm::vec4, 3> colour;
};

InterpolationCase make_case(std::mt19937& rng, Weights weights, int W) {
    InterpolationCase c;
    c.t = random_triangle(rng, -4.0, W + 4.0);
    for (std::size_t i = 0; i < 3; ++i) {
        c.w[i] = weights == Weights::w124   ? std::array<float, 3>{1.0f, 2.0f, 4.0f}[i]
                 : weights == Weights::w421 ? std::array<float, 3>{4.0f, 2.0f, 1.0f}[i]
                                            : float(std::exp2(rand_real(rng, -2.5, 3.5)));
        c.z[i] = float(rand_real(rng, -0.95, 0.95));
        c.colour[i] = random_colour(rng);
    }
    return c;
}

// Draws the case into a float buffer and returns the largest difference from
// expected(barycentrics) over the covered pixels, and the uncovered pixels written.
struct Comparison {
    double max_error = 0.0;
    int covered = 0, stray = 0;
    std::string worst;
};

template <class Expected>
Comparison compare_colours(const InterpolationCase& c, int W, int H, const Options& options, Expected&& expected) {
    std::vector<ClipVertex> v;
    for (std::size_t i = 0; i < 3; ++i) v.push_back(vertex_at(c.t[i], W, H, c.z[i], c.w[i], c.colour[i]));
    scanrast::FramebufferF fb(W, H);
    fb.clear(glm::vec4(0.0f));
    scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), options);
    const std::array<glm::dvec2, 3> pos = window_positions(c.t);
    Comparison r;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (!oracle_covers(c.t, x, y)) {
                if (fb.colour(x, y) != glm::vec4(0.0f)) ++r.stray;
                continue;
            }
            ++r.covered;
            const glm::dvec4 want = expected(screen_barycentrics(pos, x, y));
            const double e = max_abs_difference(fb.colour(x, y), want);
            if (e > r.max_error) {
                r.max_error = e;
                r.worst = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + "): " + describe(fb.colour(x, y)) +
                          ", expected " + describe(glm::vec4(want));
            }
        }
    return r;
}

glm::dvec4 perspective_colour(const InterpolationCase& c, const std::array<double, 3>& l) {
    glm::dvec4 num(0.0);
    double den = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
        num += l[i] * glm::dvec4(c.colour[i]) / double(c.w[i]);
        den += l[i] / double(c.w[i]);
    }
    return num / den;
}

glm::dvec4 linear_colour(const InterpolationCase& c, const std::array<double, 3>& l) {
    return l[0] * glm::dvec4(c.colour[0]) + l[1] * glm::dvec4(c.colour[1]) + l[2] * glm::dvec4(c.colour[2]);
}

}  // namespace

TEST_CASE("colour is perspective-correct by default, screen-linear on request") {
    const int W = 64, H = 48;
    double largest_gap = 0.0;  // between the two formulas: the cases tell them apart
    int covered = 0;
    for (std::uint32_t k = 0; k < 150; ++k) {
        const std::uint32_t seed = 2000u + k;
        std::mt19937 rng(seed);
        const Weights weights = Weights(k % 3);
        INFO("seed ", seed, " case ", k);
        const InterpolationCase c = make_case(rng, weights, W);

        const Comparison p = compare_colours(c, W, H, plain(), [&](const auto& l) { return perspective_colour(c, l); });
        INFO("perspective: ", p.worst);
        CHECK(p.max_error <= 1e-5);
        CHECK(p.stray == 0);

        Options linear = plain();
        linear.interpolation = scanrast::Interpolation::screen_linear;
        const Comparison s = compare_colours(c, W, H, linear, [&](const auto& l) { return linear_colour(c, l); });
        INFO("screen-linear: ", s.worst);
        CHECK(s.max_error <= 1e-5);
        CHECK(s.stray == 0);
        CHECK(s.covered == p.covered);
        covered += p.covered;

        const std::array<glm::dvec2, 3> pos = window_positions(c.t);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
                if (oracle_covers(c.t, x, y)) {
                    const std::array<double, 3> l = screen_barycentrics(pos, x, y);
                    largest_gap = std::max(
                        largest_gap, max_abs_difference(glm::vec4(perspective_colour(c, l)), linear_colour(c, l)));
                }
    }
    CHECK(covered > 50000);
    CHECK(largest_gap > 0.1);
}

TEST_CASE("clipping by the near plane keeps colour perspective-correct") {
    // The original triangle projects (all w > 0) onto the same screen
    // triangle; its perspective-correct colour holds over the visible part.
    // The vertices made by clipping are snapped to 1/256 pixel, which moves
    // the colour by at most its screen gradient times 1/512 pixel.
    const int W = 64, H = 64;
    int covered = 0;
    for (std::uint32_t k = 0; k < 100; ++k) {
        const std::uint32_t seed = 2500u + k;
        std::mt19937 rng(seed);
        INFO("seed ", seed, " case ", k);
        std::array<glm::dvec4, 3> clip;
        std::array<glm::vec4, 3> colour;
        std::vector<ClipVertex> v;
        for (std::size_t i = 0; i < 3; ++i) {
            const float w = float(rand_real(rng, 0.5, 2.0));
            ClipVertex p;
            const double x = rand_real(rng, -0.9, 0.9), y = rand_real(rng, -0.9, 0.9), z = rand_real(rng, -0.5, 0.5);
            p.position = glm::vec4(float(x) * w, float(y) * w, float(z) * w, w);
            if (i == k % 3) p.position.z = -1.5f * w;  // behind the near plane
            p.colour = colour[i] = random_colour(rng);
            clip[i] = glm::dvec4(p.position);
            v.push_back(p);
        }
        std::array<glm::dvec2, 3> pos;
        for (std::size_t i = 0; i < 3; ++i)
            pos[i] = {(clip[i].x / clip[i].w + 1.0) * W / 2.0, (clip[i].y / clip[i].w + 1.0) * H / 2.0};
        const double area =
            std::abs((pos[1].x - pos[0].x) * (pos[2].y - pos[0].y) - (pos[2].x - pos[0].x) * (pos[1].y - pos[0].y));
        if (area < 200.0) continue;
        scanrast::FramebufferF fb(W, H);
        fb.clear(glm::vec4(0.0f));
        const Stats s = scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), plain());
        CHECK(s.clipped == 1);
        double worst = 0.0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                if (fb.colour(x, y) == glm::vec4(0.0f)) continue;
                ++covered;
                const std::array<double, 3> l = screen_barycentrics(pos, x, y);
                glm::dvec4 num(0.0);
                double den = 0.0;
                for (std::size_t i = 0; i < 3; ++i) {
                    num += l[i] * glm::dvec4(colour[i]) / clip[i].w;
                    den += l[i] / clip[i].w;
                }
                worst = std::max(worst, max_abs_difference(fb.colour(x, y), num / den));
            }
        CHECK(worst <= 2e-3);
    }
    CHECK(covered > 20000);
}

// ===========================================================================
// 4. Window depth
// ===========================================================================

TEST_CASE("window depth is linear in screen space of z_ndc / 2 + 1/2") {
    const int W = 64, H = 48;
    double largest_gap = 0.0;  // from perspective-correct depth: the cases tell them apart
    int covered = 0;
    for (std::uint32_t k = 0; k < 150; ++k) {
        const std::uint32_t seed = 3000u + k;
        std::mt19937 rng(seed);
        INFO("seed ", seed, " case ", k);
        const InterpolationCase c = make_case(rng, Weights(k % 3), W);
        std::vector<ClipVertex> v;
        for (std::size_t i = 0; i < 3; ++i) v.push_back(vertex_at(c.t[i], W, H, c.z[i], c.w[i], c.colour[i]));
        scanrast::FramebufferF fb(W, H);
        fb.clear(glm::vec4(0.0f), 1.0f);
        Options o = plain();
        o.depth_test = true;
        o.depth_func = scanrast::DepthFunc::always;
        scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), o);
        const std::array<glm::dvec2, 3> pos = window_positions(c.t);
        double worst = 0.0;
        int stray = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                if (!oracle_covers(c.t, x, y)) {
                    stray += fb.depth(x, y) != 1.0f ? 1 : 0;
                    continue;
                }
                ++covered;
                const std::array<double, 3> l = screen_barycentrics(pos, x, y);
                double d = 0.0, num = 0.0, den = 0.0;
                for (std::size_t i = 0; i < 3; ++i) {
                    const double wd = double(c.z[i]) * 0.5 + 0.5;
                    d += l[i] * wd;
                    num += l[i] * wd / c.w[i];
                    den += l[i] / c.w[i];
                }
                worst = std::max(worst, std::abs(double(fb.depth(x, y)) - d));
                largest_gap = std::max(largest_gap, std::abs(d - num / den));
            }
        CHECK(worst <= 1e-6);
        CHECK(stray == 0);
    }
    CHECK(covered > 50000);
    CHECK(largest_gap > 0.05);
}

// ===========================================================================
// 5. Flat shading
// ===========================================================================

TEST_CASE("flat shading gives every pixel the last vertex's colour") {
    const int W = 48, H = 48;
    const auto check_flat = [&](const std::vector<ClipVertex>& v, glm::vec4 expected, Options o) {
        o.shading = scanrast::Shading::flat;
        scanrast::FramebufferF fbf(W, H);
        scanrast::Framebuffer fb8(W, H);
        fbf.clear(glm::vec4(0.0f));
        fb8.clear(glm::vec4(0.0f));
        const Stats s = scanrast::draw_triangles(fbf, std::span<const ClipVertex>(v), o);
        scanrast::draw_triangles(fb8, std::span<const ClipVertex>(v), o);
        std::uint64_t n = 0;
        int bad = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                if (fbf.colour(x, y) == glm::vec4(0.0f)) {
                    bad += fb8.colour(x, y) == scanrast::Rgba8{} ? 0 : 1;
                    continue;
                }
                ++n;
                bad += fbf.colour(x, y) == expected ? 0 : 1;
                bad += fb8.colour(x, y) == rgba8_oracle(expected) ? 0 : 1;
            }
        CHECK(bad == 0);
        CHECK(n == s.fragments_shaded);
        CHECK(n > 0);
        return s;
    };
    const glm::vec4 c0(0.9f, 0.1f, 0.2f, 1.0f), c1(0.1f, 0.8f, 0.3f, 1.0f), c2(0.2f, 0.3f, 0.7f, 1.0f);
    const auto at = [](float x, float y, float z, float w, glm::vec4 c) {
        ClipVertex v;
        v.position = glm::vec4(x * w, y * w, z * w, w);
        v.colour = c;
        return v;
    };

    SUBCASE("counter-clockwise and clockwise, w = 1 and not") {
        const ClipVertex a = at(-0.8f, -0.7f, 0.0f, 1.0f, c0), b = at(0.9f, -0.5f, 0.2f, 2.0f, c1),
                         c = at(0.1f, 0.9f, -0.3f, 0.5f, c2);
        check_flat({a, b, c}, c2, plain());
        check_flat({a, c, b}, b.colour, plain());  // reversed winding: b is last
        check_flat({b, c, a}, c0, plain());
        check_flat({c, a, b}, c1, plain());
    }
    SUBCASE("the near plane clips the triangle") {
        // Each vertex in turn behind the near plane (z < -w), among them the provoking one.
        for (int behind = 0; behind < 3; ++behind) {
            INFO("vertex ", behind, " behind the near plane");
            std::vector<ClipVertex> v{at(-0.8f, -0.7f, 0.0f, 1.0f, c0), at(0.9f, -0.5f, 0.2f, 1.5f, c1),
                                      at(0.1f, 0.9f, -0.3f, 1.0f, c2)};
            v[std::size_t(behind)].position.z = -2.5f * v[std::size_t(behind)].position.w;
            const Stats s = check_flat(v, c2, plain());
            CHECK(s.clipped == 1);
            CHECK(s.rasterized == 1);
        }
        // Two vertices behind the near plane, one of them behind the eye (w < 0).
        std::vector<ClipVertex> v{at(-0.2f, -0.3f, 0.0f, 1.0f, c0), at(0.9f, -0.5f, -2.0f, 1.0f, c1),
                                  at(0.1f, 0.9f, 0.0f, 1.0f, c2)};
        v[2].position = glm::vec4(0.1f, 0.45f, -1.5f, -0.5f);
        const Stats s = check_flat(v, c2, plain());
        CHECK(s.clipped == 1);
    }
    SUBCASE("random triangles, clipped or not, indexed") {
        for (std::uint32_t k = 0; k < 100; ++k) {
            const std::uint32_t seed = 5000u + k;
            std::mt19937 rng(seed);
            INFO("seed ", seed, " case ", k);
            std::vector<ClipVertex> v;
            for (int i = 0; i < 3; ++i) {
                const double x = rand_real(rng, -1.0, 1.0), y = rand_real(rng, -1.0, 1.0),
                             z = rand_real(rng, -2.0, 0.9);
                const double w = rand_real(rng, 0.5, 2.0);
                v.push_back(at(float(x), float(y), float(z), float(w), random_colour(rng)));
            }
            v[0].colour.a = v[1].colour.a = v[2].colour.a = 1.0f;
            // Skip the few that are wholly behind the near plane or too small to cover a pixel.
            scanrast::FramebufferF probe(W, H);
            probe.clear(glm::vec4(0.0f));
            if (scanrast::draw_triangles(probe, std::span<const ClipVertex>(v), plain()).fragments_shaded == 0)
                continue;
            check_flat(v, v[2].colour, plain());
            // Through an index list the provoking vertex is the last index's.
            const std::vector<std::uint32_t> idx{2, 0, 1};
            Options o = plain();
            o.shading = scanrast::Shading::flat;
            scanrast::FramebufferF fb(W, H);
            fb.clear(glm::vec4(0.0f));
            scanrast::draw_indexed(fb, std::span<const ClipVertex>(v), std::span<const std::uint32_t>(idx), o);
            int bad = 0, n = 0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x)
                    if (fb.colour(x, y) != glm::vec4(0.0f)) {
                        ++n;
                        bad += fb.colour(x, y) == v[1].colour ? 0 : 1;
                    }
            CHECK(bad == 0);
            CHECK(n > 0);
        }
    }
}

// ===========================================================================
// 6. 8-bit conversion
// ===========================================================================

TEST_CASE("an 8-bit buffer stores the 8-bit conversion of the interpolated colour") {
    const int W = 48, H = 48;
    int compared = 0;
    for (std::uint32_t k = 0; k < 60; ++k) {
        const std::uint32_t seed = 6000u + k;
        std::mt19937 rng(seed);
        INFO("seed ", seed, " case ", k);
        const InterpolationCase c = make_case(rng, Weights(k % 3), W);
        std::vector<ClipVertex> v;
        for (std::size_t i = 0; i < 3; ++i) v.push_back(vertex_at(c.t[i], W, H, c.z[i], c.w[i], c.colour[i]));
        scanrast::FramebufferF fbf(W, H);
        scanrast::Framebuffer fb8(W, H);
        fbf.clear(glm::vec4(0.0f));
        fb8.clear(glm::vec4(0.0f));
        scanrast::draw_triangles(fbf, std::span<const ClipVertex>(v), plain());
        scanrast::draw_triangles(fb8, std::span<const ClipVertex>(v), plain());
        int bad = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                bad += fb8.colour(x, y) == rgba8_oracle(fbf.colour(x, y)) ? 0 : 1;
                compared += oracle_covers(c.t, x, y) ? 1 : 0;
            }
        CHECK(bad == 0);
    }
    CHECK(compared > 10000);
}
