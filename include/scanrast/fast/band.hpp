#pragma once
// The parts of the fast path's band stage (fast/pass/band.hpp) that need no
// lanes: prefetching, and folded clipped polygons drawn as the reference
// draws them.

#include <cstddef>
#include <cstdint>

#include "../detail/config.hpp"
#if SCANRAST_CXX20
#include "../raster.hpp"
#include "../shading.hpp"
#include "bin.hpp"
#include "raster.hpp"

namespace scanrast::fast {

inline constexpr std::size_t prefetch_distance = 8;  // triangles of a band between a prefetch and its use

inline void prefetch(const void* p) noexcept {
#if defined(__GNUC__)
    __builtin_prefetch(p);
#else
    (void)p;
#endif
}

// This thread's DeferredPixels: one band at a time (draw_band lights and
// empties it before it returns), kept for the next band and frame.
inline DeferredPixels& thread_deferred_pixels() {
    thread_local DeferredPixels d;
    return d;
}

// A folded clipped polygon into the rows of one band, as the reference draws it.
inline void rasterize_folded(const FoldedPolygon& f, const FastDraw& d, const BandTarget& bt, ShadeCounts& counts) {
    FragmentCounts n;
    Rgba8* colour = reinterpret_cast<Rgba8*>(bt.colour);
    const auto visit_with = [&](auto&& shade) {
        for_each_folded_pixel(f, bt.clip, [&](const TriangleSetup& t, int px, int py) {
            const std::size_t at = std::size_t(memory_row(bt.height, py)) * std::size_t(bt.width) + std::size_t(px);
            shade_pixel(t, d.raster, shade, px, py, bt.depth[at], colour[at], n);
        });
    };
    if (d.uniforms.per_pixel)
        visit_with(PhongShader{LightingEnvironment{d.uniforms.lights, d.uniforms.global_ambient, d.uniforms.model},
                               &d.uniforms.material});
    else
        visit_with(InterpolatedColour{});
    counts.fragments += n.fragments;
    counts.passed += n.passed;
}

}  // namespace scanrast::fast
#endif  // SCANRAST_CXX20
