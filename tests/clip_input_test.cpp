// Clip-space input (draw_indexed, draw_triangles) on the path Options::path
// picks: Path::fast runs the fast path with Options::threads threads, its
// coverage the reference's pixel for pixel, colour within 1/255, depth
// within 1e-6, the same statistics and errors; a custom shader it refuses
// (colours outside [0, 1], blending and other targets it draws through its
// ClipColour program).

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <scanrast/scanrast.hpp>

#include "support/stats.hpp"

namespace {

using scanrast::ClipVertex;
using scanrast::Framebuffer;
using scanrast::Options;
using scanrast::Stats;

// Coverage (a depth written below the clear value 1) identical, colour
// within 1/255, depth within 1e-6.
void check_images(const Framebuffer& fast, const Framebuffer& ref) {
    int coverage = 0, colour = 0, depth = 0;
    for (int y = 0; y < ref.height(); ++y)
        for (int x = 0; x < ref.width(); ++x) {
            coverage += (fast.depth(x, y) < 1.0f) != (ref.depth(x, y) < 1.0f);
            depth += std::abs(fast.depth(x, y) - ref.depth(x, y)) > 1e-6f;
            const scanrast::Rgba8 p = fast.colour(x, y), q = ref.colour(x, y);
            colour += std::abs(p.r - q.r) > 1 || std::abs(p.g - q.g) > 1 || std::abs(p.b - q.b) > 1 || p.a != q.a;
        }
    CHECK(coverage == 0);
    CHECK(colour == 0);
    CHECK(depth == 0);
}

// The triangle list drawn by draw_triangles and (as indices 0..n-1, then
// reversed triangle order) draw_indexed on both paths, the fast path on 1,
// 2 and 3 threads; returns the reference's statistics.
Stats check_list(const std::vector<ClipVertex>& v, Options o, int width = 67, int height = 75) {
    o.path = scanrast::Path::reference;
    Framebuffer ref(width, height);
    ref.clear({0, 0, 0, 1}, 1.0f);
    const Stats rs = scanrast::draw_triangles(ref, std::span<const ClipVertex>(v), o);
    std::vector<std::uint32_t> idx(v.size());
    for (std::size_t t = 0; t < v.size() / 3; ++t)
        for (std::size_t k = 0; k < 3; ++k) idx[3 * t + k] = std::uint32_t(v.size() - 3 * (t + 1) + k);
    Framebuffer ref_indexed(width, height);
    ref_indexed.clear({0, 0, 0, 1}, 1.0f);
    const Stats ris =
        scanrast::draw_indexed(ref_indexed, std::span<const ClipVertex>(v), std::span<const std::uint32_t>(idx), o);
    for (const int threads : {1, 2, 3}) {
        CAPTURE(threads);
        Options f = o;
        f.path = scanrast::Path::fast;
        f.threads = threads;
        Framebuffer fast(width, height);
        fast.clear({0, 0, 0, 1}, 1.0f);
        test_support::check_same_stats(scanrast::draw_triangles(fast, std::span<const ClipVertex>(v), f), rs);
        check_images(fast, ref);
        Framebuffer fast_indexed(width, height);
        fast_indexed.clear({0, 0, 0, 1}, 1.0f);
        test_support::check_same_stats(scanrast::draw_indexed(fast_indexed, std::span<const ClipVertex>(v),
                                                              std::span<const std::uint32_t>(idx), f),
                                       ris);
        check_images(fast_indexed, ref_indexed);
    }
    return rs;
}

ClipVertex vertex(float x, float y, float z, float w, glm::vec3 c) {
    ClipVertex v;
    v.position = {x, y, z, w};
    v.colour = glm::vec4(c, 1.0f);
    return v;
}

}  // namespace

TEST_CASE("clip-space input on Path::fast runs the fast path with Options::threads threads") {
    const std::vector<ClipVertex> v = {vertex(-0.9f, -0.9f, 0.1f, 1.0f, {1, 0, 0}),
                                       vertex(0.9f, -0.8f, 0.2f, 1.0f, {0, 1, 0}),
                                       vertex(0.1f, 0.9f, 0.3f, 1.0f, {0, 0, 1})};
    Framebuffer fb(64, 64);
    Options o;
    o.threads = 2;
    CHECK(scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), o).fragments_passed > 1000);
    o.threads = -1;  // the reference ignored the thread count; the fast path refuses this one
    CHECK_THROWS_AS(scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), o), scanrast::error);
}

TEST_CASE("clip-space input: random triangles, every option, the fast path matches the reference") {
    const unsigned seed = 4242;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.3f, 1.3f), c(0.0f, 1.0f), w(0.5f, 2.0f);
    for (int round = 0; round < 24; ++round) {
        CAPTURE(round);
        std::vector<ClipVertex> v;
        for (int i = 0; i < 3 * 40; ++i) {
            const float ww = w(rng);
            v.push_back(vertex(u(rng) * ww, u(rng) * ww, u(rng) * ww, ww, {c(rng), c(rng), c(rng)}));
        }
        Options o;
        o.cull = std::array{scanrast::CullMode::none, scanrast::CullMode::back, scanrast::CullMode::front}[round % 3];
        o.front_face = round % 2 ? scanrast::FrontFace::cw : scanrast::FrontFace::ccw;
        o.shading =
            std::array{scanrast::Shading::gouraud, scanrast::Shading::flat, scanrast::Shading::phong}[round % 4 % 3];
        o.interpolation = round % 4 < 2 ? scanrast::Interpolation::perspective : scanrast::Interpolation::screen_linear;
        o.depth_func = round % 5 == 0 ? scanrast::DepthFunc::lequal : scanrast::DepthFunc::less;
        if (round % 6 == 5) o.viewport = scanrast::Viewport{-10, 7, 60, 50};
        const Stats rs = check_list(v, o);
        CHECK(rs.rasterized > 0);
    }
}

TEST_CASE("clip-space input: NaN, Inf, w <= 0, near and guard-band clipping as the reference") {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const glm::vec3 r{1, 0, 0}, g{0, 1, 0}, b{0, 0, 1};
    std::vector<ClipVertex> v = {
        vertex(nan, 0, 0, 1, r),           vertex(0.5f, 0, 0, 1, g),
        vertex(0, 0.5f, 0, 1, b),  // NaN
        vertex(-0.5f, 0, 0, 1, r),         vertex(0.5f, 0, 0, inf, g),
        vertex(0, 0.5f, 0, 1, b),  // Inf w
        vertex(-0.5f, 0, 0, 0, r),         vertex(0.5f, 0, 0, 0, g),
        vertex(0, 0.5f, 0, 0, b),  // w = 0
        vertex(-0.5f, 0, 0, -1, r),        vertex(0.5f, 0, 0, -1, g),
        vertex(0, 0.5f, 0, -1, b),  // w < 0
        vertex(-0.5f, -0.5f, 0, -0.0f, r), vertex(0.5f, -0.5f, 0, 1e-39f, g),
        vertex(0, 0.5f, 0, -1e-39f, b),    vertex(-0.8f, -0.8f, 0.5f, 1, r),
        vertex(0.8f, -0.5f, 0.5f, 1, g),   vertex(0, 0.7f, -3.0f, 1, b),  // near
        vertex(-0.8f, 0.8f, 0.5f, 1, r),   vertex(0.8f, 0.5f, 3.0f, 1, g),
        vertex(0, -0.7f, 0.5f, 1, b),  // far
        vertex(-0.5f, -0.5f, 0, 1, r),     vertex(0.5f, -0.2f, 0, -1, g),
        vertex(0, 0.5f, 0.2f, 1, b),  // mixed w
        vertex(-1e30f, -1e30f, 0, 1, r),   vertex(1e30f, -1e30f, 0, 1, g),
        vertex(0, 1e30f, 0, 1, b),  // guard band
        vertex(-3e38f, -0.5f, 0, 1, r),    vertex(3e38f, -0.5f, 0, 1, g),
        vertex(0, 3e38f, 0.5f, 1, b),      vertex(-0.5f, -0.5f, 0, 1, r),
        vertex(-0.5f, -0.5f, 0, 1, g),     vertex(0.5f, 0.5f, 0, 1, b),  // degenerate
    };
    for (const scanrast::CullMode cull : {scanrast::CullMode::none, scanrast::CullMode::back}) {
        for (const scanrast::Shading shading : {scanrast::Shading::gouraud, scanrast::Shading::flat}) {
            Options o;
            o.cull = cull;
            o.shading = shading;
            o.depth_test = false;  // later triangles over earlier ones, in submission order
            const Stats rs = check_list(v, o);
            CHECK(rs.dropped_non_finite == 2);
            CHECK(rs.clipped > 0);
            CHECK(rs.rasterized > 0);
        }
    }
}

TEST_CASE("clip-space input: a large draw (lit chunk by chunk) matches the reference") {
    // A grid of 130 x 130 quads: more vertices than one geometry task takes.
    const int n = 130;
    std::vector<ClipVertex> grid;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float x = -1.2f + 2.4f * float(i) / float(n), y = -1.2f + 2.4f * float(j) / float(n);
            const float ww = 1.0f + 0.5f * x;
            grid.push_back(vertex(x * ww, y * ww, (1.5f * x - 0.2f * y) * ww, ww,  // through the near and far planes
                                  {float(i) / float(n), float(j) / float(n), 0.5f}));
        }
    REQUIRE(grid.size() > scanrast::fast::small_draw_vertices);
    std::vector<std::uint32_t> idx;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const auto a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n + 1), d = c + 1;
            idx.insert(idx.end(), {a, b, d, a, d, c});
        }
    Options ro;
    ro.path = scanrast::Path::reference;
    Framebuffer ref(300, 200);
    ref.clear({0, 0, 0, 1}, 1.0f);
    const Stats rs =
        scanrast::draw_indexed(ref, std::span<const ClipVertex>(grid), std::span<const std::uint32_t>(idx), ro);
    CHECK(rs.clipped > 0);
    for (const int threads : {1, 2}) {
        Options f;
        f.threads = threads;
        Framebuffer fast(300, 200);
        fast.clear({0, 0, 0, 1}, 1.0f);
        const Stats fs =
            scanrast::draw_indexed(fast, std::span<const ClipVertex>(grid), std::span<const std::uint32_t>(idx), f);
        test_support::check_same_stats(fs, rs);
        check_images(fast, ref);
    }
}

TEST_CASE("clip-space input on Path::fast: the reference's errors, a custom shader refused, any colour drawn") {
    const std::vector<ClipVertex> v = {vertex(-0.5f, -0.5f, 0, 1, {1, 0, 0}), vertex(0.5f, -0.5f, 0, 1, {0, 1, 0}),
                                       vertex(0, 0.5f, 0, 1, {0, 0, 1})};
    Framebuffer fb(16, 16);
    fb.clear({0.25f, 0.5f, 0.75f, 1.0f});
    const Framebuffer before = fb;
    const auto unchanged = [&] {
        return std::equal(fb.colour_pixels().begin(), fb.colour_pixels().end(), before.colour_pixels().begin());
    };
    const std::vector<std::uint32_t> bad = {0, 1, 2, 2, 7, 0};
    for (const scanrast::Path path : {scanrast::Path::reference, scanrast::Path::fast}) {
        Options o;
        o.path = path;
        CHECK_THROWS_WITH_AS(
            scanrast::draw_indexed(fb, std::span<const ClipVertex>(v), std::span<const std::uint32_t>(bad), o),
            doctest::Contains("index 7 at position 4 is out of range (vertex count 3)"), scanrast::error);
        o.viewport = scanrast::Viewport{0, 0, 0, 4};
        CHECK_THROWS_AS(scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), o), scanrast::error);
        CHECK(unchanged());
    }
    // A custom shader runs on the reference only.
    const auto white = [](const scanrast::Fragment&) { return glm::vec4(1.0f); };
    CHECK_THROWS_WITH_AS(scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), Options{}, white),
                         doctest::Contains("custom shader runs on Path::reference only"), scanrast::error);
    scanrast::FramebufferF ff(16, 16);
    CHECK_THROWS_AS(scanrast::draw_triangles(ff, std::span<const ClipVertex>(v), Options{}, white), scanrast::error);
    CHECK(unchanged());
    Options ro;
    ro.path = scanrast::Path::reference;
    CHECK(scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), ro, white).fragments_passed > 0);
    // Colours outside [0, 1] (or alpha not 1): both paths interpolate them as given (the fast path
    // through its ClipColour program) and clamp at the store, NaN as 0.
    fb = before;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const glm::vec4 c :
         {glm::vec4(1.5f, 0, 0, 1), glm::vec4(0, -0.1f, 0, 1), glm::vec4(0, 0, 0, 0.5f), glm::vec4(nan, 0, 0, 1)}) {
        std::vector<ClipVertex> w = v;
        w[1].colour = c;
        Framebuffer fast = before;
        CHECK(scanrast::draw_triangles(fast, std::span<const ClipVertex>(w), Options{}).fragments_passed > 0);
        CHECK(scanrast::draw_triangles(fb, std::span<const ClipVertex>(w), ro).fragments_passed > 0);
        int far = 0;
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                const glm::vec4 d = glm::abs(fast.read(x, y) - fb.read(x, y));
                far += std::max({d.r, d.g, d.b, d.a}) > 1.5f / 255.0f;
            }
        CHECK(far == 0);
        fb = before;
    }
    // A float framebuffer is drawn by the reference (documented), whatever the path.
    scanrast::FramebufferF a(16, 16), b(16, 16);
    a.clear({0, 0, 0, 1});
    b.clear({0, 0, 0, 1});
    scanrast::draw_triangles(a, std::span<const ClipVertex>(v), Options{});
    scanrast::draw_triangles(b, std::span<const ClipVertex>(v), ro);
    CHECK(std::equal(a.colour_pixels().begin(), a.colour_pixels().end(), b.colour_pixels().begin()));
    // Nothing to draw: nothing drawn, no error.
    CHECK(scanrast::draw_triangles(fb, std::span<const ClipVertex>(), Options{}).triangles_in == 0);
}
