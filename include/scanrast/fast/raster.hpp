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

}  // namespace scanrast::fast
#endif  // SCANRAST_CXX20
