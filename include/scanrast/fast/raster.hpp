#pragma once
// What the fast path's rasterizers (fast/pass/raster.hpp) take and give,
// the same for every SIMD width: a set-up triangle, a band's target, counts.

#include "../detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <bit>
#include <cstddef>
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
    // Per-pixel shading, per vertex: 1, the eye-space position and normal,
    // 0 (the values of the planes of DeferredTriangle over q, in its order).
    float eye[3][8];
};

// The built-in rasterizers draw RGBA8 pixels with rows of `width` pixels
// (colour, depth); user programs any format and stride (the rest).
struct BandTarget {
    std::uint32_t* colour;  // RGBA8 pixels, rows top first
    float* depth;
    int width, height;
    PixelRect clip;               // scissor within this band's rows
    std::byte* pixels = nullptr;  // the colour rows: memory row r at pixels + r pitch
    std::ptrdiff_t pitch = 0;
    PixelFormat format = PixelFormat::rgba8;
    bool colour_aligned = true;         // every pixel 4-byte aligned (8-bit formats: moved in lanes)
    std::byte* depth_pixels = nullptr;  // null: no depth buffer
    std::ptrdiff_t depth_pitch = 0;
    bool depth_aligned = true;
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
// (times q) of the eye-space position and normal, then a 0 (8 floats: one
// AVX2 vector). See deferred_triangle (fast/pass/raster.hpp).
struct DeferredTriangle {
    static constexpr int planes = 7;
    alignas(32) float at[8], step_x[8], step_y[8];
    int x, y;
};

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
