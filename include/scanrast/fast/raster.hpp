#pragma once
// What the fast path's rasterizers (fast/pass/raster.hpp) take and give,
// the same for every SIMD width: a set-up triangle, a band's target, counts.

#include "../detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <bit>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "../framebuffer.hpp"
#include "../raster.hpp"
#include "../setup.hpp"
#include "vertex.hpp"

namespace scanrast::fast {

// A triangle as the band rasterizer takes it: counter-clockwise, snapped,
// with its vertex attributes.
struct FastTriangle {
    std::int64_t x[3], y[3];
    float z[3], inv_w[3], r[3], g[3], b[3];
    float eye[6][3];  // per-pixel shading: eye-space position and normal, per vertex
};

struct BandTarget {
    std::uint32_t* colour;  // RGBA8 pixels, rows top first
    float* depth;
    int width, height;
    PixelRect clip;  // scissor within this band's rows
};

// Largest vertex extent (in 1/256 pixel) for the int32 bounding-box path.
inline constexpr std::int64_t small_triangle_extent = 64 * subpixel_one;

struct ShadeCounts {
    std::uint64_t fragments = 0, passed = 0;
};

// Per-pixel shading after visibility (draw_band, fast/pass/band.hpp): the
// rasterizers test and write depth as usual, but instead of lighting a
// fragment they record, per pixel of the band, which triangle its last
// passing fragment came from; then each such pixel is lit once, from that
// triangle's planes. The fast path neither blends nor masks colour
// (require_fast_path), so a pixel's colour is that of its last passing
// fragment: lit once, it is the image lighting every passing fragment
// gives, ties at equal depth included (the depth test runs in submission
// order as before).

// A triangle's perspective-correct attributes as planes over pixels from
// (x, y): value at that pixel's centre, step per pixel in x and in y; q
// (1/w, or 1 for screen-linear interpolation) first, then the numerators
// (times q) of the eye-space position and normal.
struct DeferredTriangle {
    static constexpr int planes = 7;
    float at[planes], step_x[planes], step_y[planes];
    int x, y;
};

// The planes of t from its edge functions (edge i opposite vertex i) and
// twice its area, from the pixel of its vertex 0 (so that the planes are
// evaluated near where they are exact): the barycentrics of vertices 1 and
// 2 are e[1] / area and e[2] / area. In float, as LanePlanes has them.
inline DeferredTriangle deferred_triangle(const FastTriangle& t, const EdgeFunction (&e)[3], std::int64_t area,
                                          bool perspective) noexcept {
    DeferredTriangle d;
    d.x = int(t.x[0] >> subpixel_bits), d.y = int(t.y[0] >> subpixel_bits);
    const float inv_area = float(1.0 / double(area));
    const float l1 = float(e[1](d.x, d.y)) * inv_area, l2 = float(e[2](d.x, d.y)) * inv_area;
    const float l1x = float(e[1].a) * inv_area, l2x = float(e[2].a) * inv_area;
    const float l1y = float(e[1].b) * inv_area, l2y = float(e[2].b) * inv_area;
    float v[3][DeferredTriangle::planes];
    for (int i = 0; i < 3; ++i) {
        const float q = perspective ? t.inv_w[i] : 1.0f;
        v[i][0] = q;
        for (int k = 1; k < DeferredTriangle::planes; ++k) v[i][k] = t.eye[k - 1][i] * q;
    }
    for (int k = 0; k < DeferredTriangle::planes; ++k) {
        const float d1 = v[1][k] - v[0][k], d2 = v[2][k] - v[0][k];
        d.at[k] = v[0][k] + l1 * d1 + l2 * d2;
        d.step_x[k] = l1x * d1 + l2x * d2, d.step_y[k] = l1y * d1 + l2y * d2;
    }
    return d;
}

// Which triangle (an index into `triangles`, or -1) each pixel of a band's
// rows shows so far, for draw_band's triangles of one chunk.
struct DeferredPixels {
    static constexpr int max_lanes = 16;  // the widest pass's vector
    int rows = 0;                         // of the band, from its clip's first row
    std::size_t stride = 0;               // ids per row
    std::vector<std::int32_t> id;         // [row][x]
    std::vector<int> lo, hi;              // per row, the pixels [lo, hi) that may hold an id
    std::vector<DeferredTriangle> triangles;

    // Room for `band_rows` rows of `width` pixels; rows are left empty.
    void prepare(int band_rows, int width) {
        // A vector may start up to max_lanes - 1 pixels before a row (a
        // span's first vector, aligned in memory) or at its last pixel.
        const std::size_t s = (std::size_t(width) + 3 * max_lanes - 1) / max_lanes * max_lanes;
        if (band_rows <= rows && s <= stride) return;
        rows = std::max(rows, band_rows), stride = std::max(stride, s);
        id.assign(std::size_t(rows) * stride, -1);
        lo.assign(std::size_t(rows), int(stride)), hi.assign(std::size_t(rows), 0);
    }
    std::int32_t* row_ids(int row) noexcept { return id.data() + std::size_t(row) * stride + max_lanes; }
    // Pixels [x0, x1) of `row` may get an id.
    void touch(int row, int x0, int x1) noexcept {
        lo[std::size_t(row)] = std::min(lo[std::size_t(row)], x0);
        hi[std::size_t(row)] = std::max(hi[std::size_t(row)], x1);
    }
};

}  // namespace scanrast::fast
#endif  // SCANRAST_CXX20
