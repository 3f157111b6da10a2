// Triangle setup (setup.hpp) on its own: the snap to 16.8 fixed point, the
// edge functions and their fill rule, setup_triangle's winding, culling and
// bounds, and the fan a snapped polygon is drawn as. Coverage through the
// whole rasterizer is in raster_test.cpp.

#include <doctest/doctest.h>

#include "support/oracles.hpp"
#include "support/random.hpp"

#include <scanrast/clip.hpp>
#include <scanrast/error.hpp>
#include <scanrast/setup.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <span>
#include <string>

#include <glm/glm.hpp>

namespace {

using test_support::centre;
using test_support::cross;
using test_support::edge_admits;
using test_support::Fix;
using test_support::i64;
using test_support::ndc_of;
using test_support::one;
using test_support::rand_int;
using test_support::rand_real;
using test_support::snap_oracle;

using scanrast::ClipVertex;
using scanrast::CullMode;
using scanrast::FrontFace;
using scanrast::PixelRect;
using scanrast::SetupStatus;
using scanrast::TriangleSetup;
using scanrast::Viewport;

// setup_triangle of clip-space positions (w = 1) in a viewport at the origin.
SetupStatus setup(const std::array<glm::vec4, 3>& clip, const Viewport& vp, const PixelRect& scissor, CullMode cull,
                  FrontFace front, TriangleSetup& t, std::array<ClipVertex, 3>& vertices) {
    for (std::size_t i = 0; i < 3; ++i) {
        vertices[i].position = clip[i];
        vertices[i].colour = glm::vec4(float(i), 0.0f, 0.0f, 1.0f);  // which vertex it was
    }
    return scanrast::setup_triangle({scanrast::perspective_divide(clip[0]), &vertices[0]},
                                    {scanrast::perspective_divide(clip[1]), &vertices[1]},
                                    {scanrast::perspective_divide(clip[2]), &vertices[2]}, vp, scissor, cull, front, t);
}

// The clip position (w = 1) whose snapped window position is the fixed-point point f.
glm::vec4 at(Fix f, const Viewport& vp) { return {ndc_of(f.x, vp.x, vp.width), ndc_of(f.y, vp.y, vp.height), 0, 1}; }

}  // namespace

TEST_CASE("snap to 16.8 fixed point: round half to even of (x_window - 0.5) 256") {
    // Window x = ndc + 1 for a viewport 2 pixels wide: ndc = x - 1 is exact.
    const auto snap2 = [](double window_x) { return scanrast::snap_to_fixed(float(window_x - 1.0), 0, 2); };
    CHECK(snap2(0.5) == 0);
    CHECK(snap2(0.5 + 1.0 / 512.0) == 0);   // 0.5 -> 0
    CHECK(snap2(0.5 + 3.0 / 512.0) == 2);   // 1.5 -> 2
    CHECK(snap2(0.5 + 5.0 / 512.0) == 2);   // 2.5 -> 2
    CHECK(snap2(0.5 - 1.0 / 512.0) == 0);   // -0.5 -> 0
    CHECK(snap2(0.5 - 3.0 / 512.0) == -2);  // -1.5 -> -2
    CHECK(snap2(0.5 + 1.0 / 1024.0) == 0);
    CHECK(snap2(0.5 + 3.0 / 1024.0) == 1);  // 0.75 -> 1
    CHECK(snap2(1.5) == 256);               // pixel 1's centre
    // The viewport origin moves the result by whole pixels.
    CHECK(scanrast::snap_to_fixed(0.25f, 7, 2) == scanrast::snap_to_fixed(0.25f, 0, 2) + 7 * 256);

    SUBCASE("random floats agree with the exact oracle") {
        const std::uint32_t seed = 11;
        std::mt19937 rng(seed);
        const int sizes[] = {1, 2, 13, 17, 64, 1000, 16384};
        int bad = 0;
        std::string first;
        for (int k = 0; k < 200000; ++k) {
            const int size = sizes[k % 7];
            const int origin = int(rand_int(rng, -100, 100));
            // Every magnitude from tiny to beyond the guard band, and ties.
            const double mantissa = rand_real(rng, -1.0, 1.0);
            float ndc = float(mantissa * std::pow(2.0, double(rand_int(rng, -40, 3))));
            if (k % 5 == 0) ndc = ndc_of(rand_int(rng, -600000, 600000) * 2 + 1, origin, size * 2);
            const i64 got = scanrast::snap_to_fixed(ndc, origin, size), want = snap_oracle(ndc, origin, size);
            if (got != want && bad++ == 0)
                first = "ndc " + std::to_string(ndc) + " size " + std::to_string(size) + ": " + std::to_string(got) +
                        " != " + std::to_string(want);
        }
        INFO("seed ", seed, ": ", first);
        CHECK(bad == 0);
    }
    SUBCASE("fixed-point points on the 1/256 grid survive ndc_of (the helper used below)") {
        const std::uint32_t seed = 12;
        std::mt19937 rng(seed);
        const int sizes[] = {1, 3, 7, 13, 17, 20, 33, 64, 96};
        int bad = 0;
        for (int k = 0; k < 100000; ++k) {
            const int size = sizes[k % 9];
            const int origin = int(rand_int(rng, -5, 30));
            // Window coordinates within +-4 viewports of the viewport.
            const i64 f = rand_int(rng, (origin - 4 * size) * one, (origin + 5 * size) * one);
            if (snap_oracle(ndc_of(f, origin, size), origin, size) != f) ++bad;
            if (scanrast::snap_to_fixed(ndc_of(f, origin, size), origin, size) != f) ++bad;
        }
        INFO("seed ", seed);
        CHECK(bad == 0);
    }
}

TEST_CASE("fan_pieces: a polygon that snapping made non-convex is drawn from a vertex it is star-shaped from") {
    const auto fan = [](std::span<const std::int64_t> x, std::span<const std::int64_t> y) {
        return scanrast::fan_pieces(x.data(), y.data(), int(x.size()));
    };
    // A quad v0..v3, counter-clockwise, whose vertex 3 snapping moved past
    // the diagonal v0 v2: from v0, piece (0, 2, 3) would turn clockwise and
    // overlap piece (0, 1, 2); from v1 or the reflex vertex 3 both pieces
    // turn counter-clockwise and tile the quad.
    const std::int64_t x[4] = {0, 2560, 2560, 1300}, y[4] = {0, 0, 2560, 1270};
    scanrast::Fan f = fan(x, y);
    CHECK(!f.folded);
    CHECK((f.apex == 1 || f.apex == 3));
    CHECK(f.keep == 0b11u);
    CHECK(f.winding == 1);
    // Mirrored (clockwise overall): the same.
    const std::int64_t my[4] = {0, 0, -2560, -1270};
    f = fan(x, my);
    CHECK(!f.folded);
    CHECK((f.apex == 1 || f.apex == 3));
    CHECK(f.keep == 0b11u);
    CHECK(f.winding == -1);
    // The fuzz_nice_fan case: a sliver whose two tip vertices snapping
    // crossed over, so that it has two reflex vertices and no fan of one
    // winding: folded (drawn by winding number, see the robustness tests).
    const std::int64_t sx[4] = {911, 209, 209, 912}, sy[4] = {1662, 5476, 4809, 1660};
    f = fan(sx, sy);
    CHECK(f.folded);
    CHECK(f.winding == 1);
    // Convex: vertex 0, every piece; a zero-area piece never.
    const std::int64_t cx[5] = {0, 2560, 2560, 1280, 0}, cy[5] = {0, 0, 2560, 2560, 2560};
    f = fan(cx, cy);
    CHECK(f.apex == 0);
    CHECK(f.keep == 0b111u);
    const std::int64_t zx[4] = {0, 2560, 5120, 0}, zy[4] = {0, 0, 0, 2560};
    f = fan(zx, zy);
    CHECK(f.keep == 0b10u);
    // Zero total area: nothing.
    const std::int64_t lx[3] = {0, 256, 512}, ly[3] = {0, 256, 512};
    CHECK(fan(lx, ly).keep == 0u);
}

TEST_CASE("edge_function: E at a pixel is the cross product with its centre; inside() is the fill rule") {
    const std::uint32_t seed = 21;
    std::mt19937 rng(seed);
    int bad = 0, on_edge = 0;
    for (int k = 0; k < 20000; ++k) {
        // Edges of every direction, often through pixel centres (so that ties happen).
        const bool centres = k % 2 == 0;
        const auto point = [&] {
            return centres ? centre(rand_int(rng, -50, 50), rand_int(rng, -50, 50))
                           : Fix{rand_int(rng, -12800, 12800), rand_int(rng, -12800, 12800)};
        };
        const Fix a = point(), b = point();
        if (a == b) continue;
        const scanrast::EdgeFunction e = scanrast::edge_function(a.x, a.y, b.x, b.y);
        for (int j = 0; j < 8; ++j) {
            i64 px = rand_int(rng, -60, 60), py = rand_int(rng, -60, 60);
            if (centres && j == 0) {  // a centre on the edge's line, where the bias decides
                const i64 g = std::gcd(b.x - a.x, b.y - a.y) / one;
                const i64 t = rand_int(rng, -2, 3);
                px = a.x / one + t * (b.x - a.x) / one / g;
                py = a.y / one + t * (b.y - a.y) / one / g;
            }
            const i64 want = cross(a, b, centre(px, py));
            on_edge += want == 0;
            bad += e(px, py) != want;
            bad += e.inside(px, py) != edge_admits(a, b, centre(px, py));
        }
    }
    INFO("seed ", seed);
    CHECK(bad == 0);
    CHECK(on_edge > 5000);
}

TEST_CASE("edge_function: a shared edge gives the centres on it to exactly one of its two directions") {
    // Positive on the left: the edge (0, 0) -> (10, 0) has the half plane y > 0 on its left.
    const scanrast::EdgeFunction right = scanrast::edge_function(0, 0, 10 * one, 0);
    CHECK(right(3, 1) > 0);
    CHECK(right(3, -1) < 0);
    CHECK(right(3, 0) == 0);
    // A horizontal edge with the interior above is a bottom edge: it owns its centres; reversed, a top edge.
    CHECK(right.bias == 0);
    CHECK(right.inside(3, 0));
    const scanrast::EdgeFunction left = scanrast::edge_function(10 * one, 0, 0, 0);
    CHECK(left.bias == -1);
    CHECK(!left.inside(3, 0));
    // A vertical edge going down has the interior towards +x: a left edge, owned; going up, a right edge.
    const scanrast::EdgeFunction down = scanrast::edge_function(0, 10 * one, 0, 0);
    const scanrast::EdgeFunction up = scanrast::edge_function(0, 0, 0, 10 * one);
    CHECK(down.bias == 0);
    CHECK(up.bias == -1);
    CHECK(down(1, 4) > 0);
    CHECK(up(-1, 4) > 0);
    // Any direction: of the two directions of an edge, exactly one owns the centres on it, so two
    // triangles sharing the edge never both cover, nor both miss, such a centre.
    const std::uint32_t seed = 22;
    std::mt19937 rng(seed);
    int bad = 0;
    for (int k = 0; k < 5000; ++k) {
        const i64 dx = rand_int(rng, -6, 6), dy = rand_int(rng, -6, 6);
        if (dx == 0 && dy == 0) continue;
        const Fix a = centre(rand_int(rng, -20, 20), rand_int(rng, -20, 20));
        const Fix b{a.x + dx * one, a.y + dy * one};
        const scanrast::EdgeFunction ab = scanrast::edge_function(a.x, a.y, b.x, b.y);
        const scanrast::EdgeFunction ba = scanrast::edge_function(b.x, b.y, a.x, a.y);
        for (int t = -2; t <= 3; ++t) {
            const i64 px = a.x / one + t * dx, py = a.y / one + t * dy;
            bad += ab(px, py) != 0 || ba(px, py) != 0;
            bad += ab.inside(px, py) == ba.inside(px, py);
        }
        // Off the edge the two directions agree on the side.
        bad += ab.inside(a.x / one - dy, a.y / one + dx) != true;
        bad += ba.inside(a.x / one - dy, a.y / one + dx) != false;
    }
    INFO("seed ", seed);
    CHECK(bad == 0);
}

TEST_CASE("setup_triangle: counter-clockwise edges, the winding decides culling, zero area is degenerate") {
    const Viewport vp{0, 0, 64, 64};
    const PixelRect all{0, 0, 64, 64};
    const Fix a = centre(2, 3), b = centre(20, 5), c = centre(7, 30);  // counter-clockwise
    REQUIRE(cross(a, b, c) > 0);
    TriangleSetup t;
    std::array<ClipVertex, 3> v;

    REQUIRE(setup({at(a, vp), at(b, vp), at(c, vp)}, vp, all, CullMode::back, FrontFace::ccw, t, v) ==
            SetupStatus::visible);
    CHECK(t.front_facing);
    CHECK(t.area == cross(a, b, c));
    CHECK(t.x == std::array<i64, 3>{a.x, b.x, c.x});
    CHECK(t.y == std::array<i64, 3>{a.y, b.y, c.y});
    // edges[i] is opposite vertex i: zero at the other two, the area at vertex i.
    for (int i = 0; i < 3; ++i) {
        const std::size_t k = std::size_t(i);
        CAPTURE(i);
        CHECK(t.edges[k](t.x[(k + 1) % 3] / one, t.y[(k + 1) % 3] / one) == 0);
        CHECK(t.edges[k](t.x[(k + 2) % 3] / one, t.y[(k + 2) % 3] / one) == 0);
        CHECK(t.edges[k](t.x[k] / one, t.y[k] / one) == t.area);
    }
    // The bounds: pixel centres within the vertices' box, x 2 .. 20 and y 3 .. 30.
    CHECK(t.bounds.x0 == 2);
    CHECK(t.bounds.x1 == 21);
    CHECK(t.bounds.y0 == 3);
    CHECK(t.bounds.y1 == 31);
    // ... within the scissor.
    REQUIRE(setup({at(a, vp), at(b, vp), at(c, vp)}, vp, PixelRect{5, 0, 10, 8}, CullMode::none, FrontFace::ccw, t,
                  v) == SetupStatus::visible);
    CHECK(t.bounds.x0 == 5);
    CHECK(t.bounds.x1 == 10);
    CHECK(t.bounds.y0 == 3);
    CHECK(t.bounds.y1 == 8);

    // Clockwise: back-facing for FrontFace::ccw, front-facing for FrontFace::cw.
    CHECK(setup({at(a, vp), at(c, vp), at(b, vp)}, vp, all, CullMode::back, FrontFace::ccw, t, v) ==
          SetupStatus::culled);
    CHECK(setup({at(a, vp), at(b, vp), at(c, vp)}, vp, all, CullMode::front, FrontFace::ccw, t, v) ==
          SetupStatus::culled);
    CHECK(setup({at(a, vp), at(c, vp), at(b, vp)}, vp, all, CullMode::back, FrontFace::cw, t, v) ==
          SetupStatus::visible);
    CHECK(t.front_facing);
    // Not culled, a clockwise triangle is turned counter-clockwise, each vertex keeping its attributes.
    REQUIRE(setup({at(a, vp), at(c, vp), at(b, vp)}, vp, all, CullMode::none, FrontFace::ccw, t, v) ==
            SetupStatus::visible);
    CHECK(!t.front_facing);
    CHECK(t.area == cross(a, b, c));
    CHECK(t.x == std::array<i64, 3>{a.x, b.x, c.x});
    CHECK(t.vertices[0].colour.r == 0.0f);
    CHECK(t.vertices[1].colour.r == 2.0f);  // b, given third
    CHECK(t.vertices[2].colour.r == 1.0f);

    // Zero area after snapping, and non-finite input: degenerate, whatever the culling.
    const Fix m{(a.x + b.x) / 2, (a.y + b.y) / 2};
    REQUIRE(cross(a, m, b) == 0);
    CHECK(setup({at(a, vp), at(m, vp), at(b, vp)}, vp, all, CullMode::none, FrontFace::ccw, t, v) ==
          SetupStatus::degenerate);
    CHECK(setup({at(a, vp), at(a, vp), at(c, vp)}, vp, all, CullMode::back, FrontFace::ccw, t, v) ==
          SetupStatus::degenerate);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    CHECK(setup({at(a, vp), glm::vec4(nan, 0, 0, 1), at(c, vp)}, vp, all, CullMode::none, FrontFace::ccw, t, v) ==
          SetupStatus::degenerate);
}

TEST_CASE("window_depth, perspective_divide and validate(Viewport)") {
    CHECK(scanrast::window_depth(-1.0f) == 0.0f);
    CHECK(scanrast::window_depth(0.0f) == 0.5f);
    CHECK(scanrast::window_depth(0.5f) == 0.75f);
    CHECK(scanrast::window_depth(1.0f) == 1.0f);
    CHECK(scanrast::window_depth(-3.0f) == 0.0f);  // clamped
    CHECK(scanrast::window_depth(2.0f) == 1.0f);

    const scanrast::NdcVertex n = scanrast::perspective_divide(glm::vec4(1.0f, -2.0f, 3.0f, 4.0f));
    CHECK(n.ndc == glm::vec3(0.25f, -0.5f, 0.75f));
    CHECK(n.inv_w == 0.25f);
    const scanrast::NdcVertex d = scanrast::perspective_divide(glm::dvec4(1.0, 2.0, -1.0, 8.0));
    CHECK(d.ndc == glm::vec3(0.125f, 0.25f, -0.125f));
    CHECK(d.inv_w == 0.125f);

    const int max = scanrast::max_framebuffer_size;
    CHECK_NOTHROW(scanrast::validate(Viewport{0, 0, 1, 1}));
    CHECK_NOTHROW(scanrast::validate(Viewport{-max, max, max, max}));
    CHECK_THROWS_WITH_AS(scanrast::validate(Viewport{0, 0, 0, 5}), doctest::Contains("viewport size 0x5"),
                         scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::validate(Viewport{0, 0, 5, max + 1}),
                         doctest::Contains(("viewport size 5x" + std::to_string(max + 1)).c_str()), scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::validate(Viewport{max + 1, 0, 5, 5}),
                         doctest::Contains(("viewport corner (" + std::to_string(max + 1) + ", 0)").c_str()),
                         scanrast::error);
    CHECK_THROWS_AS(scanrast::validate(Viewport{0, -max - 1, 5, 5}), scanrast::error);
}
