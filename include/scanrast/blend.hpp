#pragma once
// Blending and the colour write mask: the last step of the span loop, where
// a fragment's colour meets the pixel already stored.
//
// The blend equation is OpenGL's GL_FUNC_ADD, result = src x sf + dst x df,
// with the same factors for RGB and for alpha (glBlendFunc), so the stored
// alpha is blended as the colour is:
//
//   mode           sf          df              result (each of r, g, b, a)
//   none           -           -               src
//   alpha          src.a       1 - src.a       src x src.a + dst x (1 - src.a)
//   premultiplied  1           1 - src.a       src + dst x (1 - src.a)
//   additive       1           1               src + dst
//   multiply       dst         0               src x dst
//
// On 8-bit targets (rgba8, bgra8) src is the fragment's float colour clamped
// to [0, 1] (NaN as 0), as OpenGL clamps for unorm buffers, dst is the
// stored byte / 255, the equation is evaluated in float and the result
// rounded once to 8 bits (to_unorm8: clamped, round half to even of x 255).
// No product is rounded to 8 bits on its own. On rgba32f nothing is clamped:
// src and dst as they are, the result stored as it is (NaN as 0).
//
// The colour mask leaves every masked-off channel's stored value exactly as
// it was.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <cstddef>
#include <string>
#include <type_traits>

#include <glm/glm.hpp>

#include "detail/numeric.hpp"
#include "framebuffer.hpp"

namespace scanrast {

enum class BlendMode { none, alpha, premultiplied, additive, multiply };

inline std::string blend_name(BlendMode m) {
    switch (m) {
        case BlendMode::none: return "none";
        case BlendMode::alpha: return "alpha";
        case BlendMode::premultiplied: return "premultiplied";
        case BlendMode::additive: return "additive";
        case BlendMode::multiply: return "multiply";
    }
    return "unknown (" + std::to_string(int(m)) + ")";
}

// Which channels a fragment writes (glColorMask); the default writes all four.
struct ColourMask {
    bool r = true, g = true, b = true, a = true;
    bool all() const noexcept { return r && g && b && a; }
    friend bool operator==(const ColourMask&, const ColourMask&) = default;
};

// The blend equation of the table above, in float, nothing clamped.
inline glm::vec4 blend(BlendMode m, glm::vec4 src, glm::vec4 dst) noexcept {
    switch (m) {
        case BlendMode::none: return src;
        case BlendMode::alpha: return src * src.a + dst * (1.0f - src.a);
        case BlendMode::premultiplied: return src + dst * (1.0f - src.a);
        case BlendMode::additive: return src + dst;
        case BlendMode::multiply: return src * dst;
    }
    return src;
}

namespace detail {
template <class P> P blended(const P& stored, glm::vec4 src, BlendMode mode, ColourMask mask) noexcept {
    if constexpr (std::is_same_v<P, glm::vec4>) {
        const glm::vec4 c = not_nan(blend(mode, src, stored));
        return {mask.r ? c.r : stored.r, mask.g ? c.g : stored.g, mask.b ? c.b : stored.b, mask.a ? c.a : stored.a};
    } else {
        const glm::vec4 c = blend(mode, saturate(src), load_colour(stored));
        P out = stored;
        if (mask.r) out.r = to_unorm8(c.r);
        if (mask.g) out.g = to_unorm8(c.g);
        if (mask.b) out.b = to_unorm8(c.b);
        if (mask.a) out.a = to_unorm8(c.a);
        return out;
    }
}
}  // namespace detail

// Writes a fragment's colour `src` into a pixel (Rgba8, Bgra8 or glm::vec4):
// blended with what is stored and masked, as the header comment says. With
// BlendMode::none and every channel written this is store_colour.
template <class P>
requires(std::is_same_v<P, Rgba8> || std::is_same_v<P, Bgra8> ||
         std::is_same_v<P, glm::vec4>) void write_fragment(P& pixel, glm::vec4 src, BlendMode mode,
                                                           ColourMask mask) noexcept {
    if (mode == BlendMode::none && mask.all())
        store_colour(pixel, src);
    else
        pixel = detail::blended(pixel, src, mode, mask);
}

// The same into pixel (x, y) of a view.
inline void write_fragment(const ColourView& target, int x, int y, glm::vec4 src, BlendMode mode,
                           ColourMask mask) noexcept {
    if (mode == BlendMode::none && mask.all()) return target.write(x, y, src);
    const auto update = [&]<class P>(P px) {
        std::byte* at = target.pixel(x, y);
        px = detail::load_unaligned<P>(at);
        write_fragment(px, src, mode, mask);
        detail::store_unaligned(at, px);
    };
    switch (target.format) {
        case PixelFormat::rgba8: return update(Rgba8{});
        case PixelFormat::bgra8: return update(Bgra8{});
        case PixelFormat::rgba32f: return update(glm::vec4{});
    }
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
