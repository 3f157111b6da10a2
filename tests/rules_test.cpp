// The rules both paths share (setup.hpp, framebuffer.hpp) are written once,
// as templates over the scalar integer and the fast path's lanes. Their lane
// instances run on the lanes' own operations (a lane >= is a compare
// against b - 1 on SSE2 and AVX2, for instance), so each is pinned here to
// its scalar instance, and to the definition, over many inputs: the fill
// rule's bias, the pixel box, the row flip, the signed area in int32 and
// double lanes, and the cull test on lane bit masks. The fast path's one
// remaining lane copy of coverage (lane_edges and tile_coverage, the tiny
// triangles' test in binning and the group rasterizer) is pinned to the
// reference's edge functions and fill rule.
//
// Random cases use std::mt19937 seeded with a literal; a failure reports
// the seed and the inputs.

#include <doctest/doctest.h>

#include <scanrast/framebuffer.hpp>
#include <scanrast/setup.hpp>
#include <scanrast/fast/dispatch.hpp>

#include <cstdint>
#include <random>

namespace {

using scanrast::fast::native::simd::D;
using scanrast::fast::native::simd::I;
using scanrast::fast::native::simd::M;
constexpr int N = scanrast::fast::native::simd::width;
constexpr int DW = scanrast::fast::native::simd::double_width;
constexpr std::uint32_t seed = 20261217u;
constexpr int rounds = 20000;

// Snapped coordinates: within the guard band (clipping keeps every vertex
// there, below 2^24 in magnitude), half of them small so that zero and
// near-zero differences, on which the fill rule turns, come up often.
std::int32_t coordinate(std::mt19937& rng) {
    const auto extent = std::int32_t((scanrast::guard_band_extent + 1.0) * double(scanrast::subpixel_one));
    if (rng() % 2 == 0) return std::uniform_int_distribution<std::int32_t>(-3, 3)(rng);
    return std::uniform_int_distribution<std::int32_t>(-extent, extent)(rng);
}

struct Lanes {
    alignas(64) std::int32_t v[N];
    I load() const { return I::load(v); }
};
Lanes stored(I x) {
    Lanes l;
    x.store(l.v);
    return l;
}

}  // namespace

TEST_CASE("fill_rule_bias: lanes agree with the scalar rule and the definition") {
    INFO("seed " << seed);
    std::mt19937 rng(seed);
    // Every direction within +-4, then random ones.
    for (int dy = -4; dy <= 4; ++dy)
        for (int dx = -4; dx <= 4; ++dx) {
            const bool owns = dy < 0 || (dy == 0 && dx > 0);  // left or bottom edge, y up
            CHECK(scanrast::fill_rule_bias<std::int64_t>(dx, dy) == (owns ? 0 : -1));
        }
    for (int round = 0; round < rounds; ++round) {
        Lanes dx, dy;
        for (int k = 0; k < N; ++k) dx.v[k] = coordinate(rng), dy.v[k] = coordinate(rng);
        const Lanes bias = stored(scanrast::fill_rule_bias(dx.load(), dy.load()));
        for (int k = 0; k < N; ++k) {
            CAPTURE(dx.v[k]);
            CAPTURE(dy.v[k]);
            REQUIRE(bias.v[k] == scanrast::fill_rule_bias<std::int64_t>(dx.v[k], dy.v[k]));
        }
    }
}

TEST_CASE("pixel_bounds: lanes, int32 and int64 agree with ceil and floor of min and max over 256") {
    INFO("seed " << seed);
    std::mt19937 rng(seed + 1);
    for (int round = 0; round < rounds; ++round) {
        Lanes x[3], y[3];
        for (int k = 0; k < N; ++k)
            for (int i = 0; i < 3; ++i) x[i].v[k] = coordinate(rng), y[i].v[k] = coordinate(rng);
        const auto lanes =
            scanrast::pixel_bounds(x[0].load(), y[0].load(), x[1].load(), y[1].load(), x[2].load(), y[2].load());
        const Lanes x0 = stored(lanes.x0), y0 = stored(lanes.y0), x1 = stored(lanes.x1), y1 = stored(lanes.y1);
        for (int k = 0; k < N; ++k) {
            const std::int64_t xs[3] = {x[0].v[k], x[1].v[k], x[2].v[k]}, ys[3] = {y[0].v[k], y[1].v[k], y[2].v[k]};
            CAPTURE(xs[0]);
            CAPTURE(xs[1]);
            CAPTURE(xs[2]);
            CAPTURE(ys[0]);
            CAPTURE(ys[1]);
            CAPTURE(ys[2]);
            const auto wide = scanrast::pixel_bounds(xs[0], ys[0], xs[1], ys[1], xs[2], ys[2]);
            const auto narrow =
                scanrast::pixel_bounds(x[0].v[k], y[0].v[k], x[1].v[k], y[1].v[k], x[2].v[k], y[2].v[k]);
            using scanrast::detail::ceil_div;
            using scanrast::detail::floor_div;
            constexpr std::int64_t one = scanrast::subpixel_one;
            REQUIRE(wide.x0 == ceil_div(std::min({xs[0], xs[1], xs[2]}), one));
            REQUIRE(wide.y0 == ceil_div(std::min({ys[0], ys[1], ys[2]}), one));
            REQUIRE(wide.x1 == floor_div(std::max({xs[0], xs[1], xs[2]}), one) + 1);
            REQUIRE(wide.y1 == floor_div(std::max({ys[0], ys[1], ys[2]}), one) + 1);
            REQUIRE((narrow.x0 == wide.x0 && narrow.y0 == wide.y0 && narrow.x1 == wide.x1 && narrow.y1 == wide.y1));
            REQUIRE((x0.v[k] == wide.x0 && y0.v[k] == wide.y0 && x1.v[k] == wide.x1 && y1.v[k] == wide.y1));
        }
    }
}

TEST_CASE("memory_row: lanes and scalars agree with the framebuffer, every row of several heights") {
    for (const int height : {1, 2, 31, 32, 33, 100, scanrast::max_framebuffer_size}) {
        CAPTURE(height);
        const scanrast::Framebuffer fb(1, height);
        for (int y0 = 0; y0 < height; y0 += N) {
            Lanes y;
            for (int k = 0; k < N; ++k) y.v[k] = y0 + k;
            const Lanes rows = stored(scanrast::memory_row(I::set1(height), y.load()));
            for (int k = 0; k < N && y0 + k < height; ++k) {
                REQUIRE(rows.v[k] == height - 1 - (y0 + k));
                REQUIRE(scanrast::memory_row(height, y0 + k) == rows.v[k]);
                REQUIRE(fb.row_of(y0 + k) == rows.v[k]);
            }
        }
    }
}

TEST_CASE("signed_area2 and cull_keeps: int32 and double lanes agree with int64 and the bool rule") {
    INFO("seed " << seed);
    std::mt19937 rng(seed + 2);
    using scanrast::CullMode;
    using scanrast::FrontFace;
    for (int round = 0; round < rounds; ++round) {
        // Small triangles (differences below 2^15: bin_chunk's int32 lanes) or any within the guard band (its
        // double lanes, exact as products stay below 2^50).
        const bool small = round % 2 == 0;
        Lanes x[3], y[3];
        for (int k = 0; k < N; ++k)
            for (int i = 0; i < 3; ++i) {
                x[i].v[k] = small ? std::uniform_int_distribution<std::int32_t>(-16383, 16383)(rng) : coordinate(rng);
                y[i].v[k] = small ? std::uniform_int_distribution<std::int32_t>(-16383, 16383)(rng) : coordinate(rng);
                if (rng() % 8 == 0 && i > 0) x[i].v[k] = x[0].v[k];  // some with zero area
            }
        std::uint32_t pos = 0, neg = 0;
        if (small) {
            const Lanes area = stored(
                scanrast::signed_area2(x[0].load(), y[0].load(), x[1].load(), y[1].load(), x[2].load(), y[2].load()));
            for (int k = 0; k < N; ++k) {
                pos |= std::uint32_t(area.v[k] > 0) << k;
                neg |= std::uint32_t(area.v[k] < 0) << k;
            }
        } else {
            for (int h = 0; h < N; h += DW) {
                const D area =
                    scanrast::signed_area2(D::load_int(x[0].v + h), D::load_int(y[0].v + h), D::load_int(x[1].v + h),
                                           D::load_int(y[1].v + h), D::load_int(x[2].v + h), D::load_int(y[2].v + h));
                pos |= (area > D::set1(0.0)) << h;
                neg |= (area < D::set1(0.0)) << h;
            }
        }
        for (int k = 0; k < N; ++k) {
            const std::int64_t area =
                scanrast::signed_area2<std::int64_t>(x[0].v[k], y[0].v[k], x[1].v[k], y[1].v[k], x[2].v[k], y[2].v[k]);
            CAPTURE(x[0].v[k]);
            CAPTURE(y[0].v[k]);
            CAPTURE(x[1].v[k]);
            CAPTURE(y[1].v[k]);
            CAPTURE(x[2].v[k]);
            CAPTURE(y[2].v[k]);
            REQUIRE(((pos >> k & 1u) != 0) == (area > 0));
            REQUIRE(((neg >> k & 1u) != 0) == (area < 0));
        }
        for (const CullMode cull : {CullMode::none, CullMode::back, CullMode::front})
            for (const FrontFace front : {FrontFace::ccw, FrontFace::cw}) {
                const std::uint32_t kept = scanrast::cull_keeps(cull, front, pos, neg);
                for (int k = 0; k < N; ++k) {
                    const bool ccw = (pos >> k & 1u) != 0, cw = (neg >> k & 1u) != 0;
                    const bool facing = (front == FrontFace::ccw) == ccw;  // the definition
                    const bool keep = (ccw || cw) && (cull == CullMode::none || (cull == CullMode::back) == facing);
                    REQUIRE(scanrast::cull_keeps(cull, front, ccw, cw) == keep);
                    REQUIRE(((kept >> k & 1u) != 0) == keep);
                }
            }
    }
}

TEST_CASE("lane_edges and tile_coverage: the reference's edge functions and fill rule on 4 x 4 boxes") {
    INFO("seed " << seed);
    std::mt19937 rng(seed + 3);
    for (int round = 0; round < rounds; ++round) {
        // Counter-clockwise triangles with a box of at most 4 x 4 pixels, many with vertices on pixel centres
        // and edges through them (where the fill rule decides).
        Lanes x[3], y[3], bx, by, bw, bh;
        std::int64_t sx[N][3], sy[N][3];
        for (int k = 0; k < N; ++k) {
            const std::int32_t ox = std::uniform_int_distribution<std::int32_t>(-5000, 5000)(rng) * 256;
            const std::int32_t oy = std::uniform_int_distribution<std::int32_t>(-5000, 5000)(rng) * 256;
            const bool on_grid = rng() % 2 == 0;
            for (int i = 0; i < 3; ++i) {
                std::uniform_int_distribution<std::int32_t> d(0, on_grid ? 4 : 1023);
                sx[k][i] = ox + (on_grid ? d(rng) * 256 : d(rng));
                sy[k][i] = oy + (on_grid ? d(rng) * 256 : d(rng));
            }
            if (scanrast::signed_area2(sx[k][0], sy[k][0], sx[k][1], sy[k][1], sx[k][2], sy[k][2]) < 0)
                std::swap(sx[k][1], sx[k][2]), std::swap(sy[k][1], sy[k][2]);
            const auto b = scanrast::pixel_bounds(sx[k][0], sy[k][0], sx[k][1], sy[k][1], sx[k][2], sy[k][2]);
            for (int i = 0; i < 3; ++i) x[i].v[k] = std::int32_t(sx[k][i]), y[i].v[k] = std::int32_t(sy[k][i]);
            bx.v[k] = std::int32_t(b.x0), by.v[k] = std::int32_t(b.y0);
            bw.v[k] = std::int32_t(std::min<std::int64_t>(b.x1 - b.x0, 4));
            bh.v[k] = std::int32_t(std::min<std::int64_t>(b.y1 - b.y0, 4));
        }
        const I xs[3] = {x[0].load(), x[1].load(), x[2].load()}, ys[3] = {y[0].load(), y[1].load(), y[2].load()};
        const auto edges = scanrast::fast::native::lane_edges(xs, ys, bx.load().shl<scanrast::subpixel_bits>(),
                                                              by.load().shl<scanrast::subpixel_bits>());
        const Lanes masks = stored(scanrast::fast::native::tile_coverage(edges, bw.load(), bh.load(), M::first(N)));
        for (int k = 0; k < N; ++k) {
            CAPTURE(sx[k][0]);
            CAPTURE(sy[k][0]);
            CAPTURE(sx[k][1]);
            CAPTURE(sy[k][1]);
            CAPTURE(sx[k][2]);
            CAPTURE(sy[k][2]);
            scanrast::EdgeFunction e[3];
            for (int i = 0; i < 3; ++i) {
                const int a = (i + 1) % 3, b = (i + 2) % 3;
                e[i] = scanrast::edge_function(sx[k][a], sy[k][a], sx[k][b], sy[k][b]);
            }
            std::int32_t expected = 0;
            for (int py = 0; py < bh.v[k]; ++py)
                for (int px = 0; px < bw.v[k]; ++px) {
                    const std::int64_t cx = bx.v[k] + px, cy = by.v[k] + py;
                    if (e[0].inside(cx, cy) && e[1].inside(cx, cy) && e[2].inside(cx, cy))
                        expected |= std::int32_t(1) << (4 * py + px);
                }
            REQUIRE(masks.v[k] == expected);
        }
    }
}
