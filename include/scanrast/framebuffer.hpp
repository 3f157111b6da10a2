#pragma once
// Colour and depth buffers.
//
// Window convention (OpenGL's): the window origin is the lower left corner,
// y points up, pixel (x, y) has its centre at (x + 0.5, y + 0.5). Memory
// holds rows top first: row r holds window y = height - 1 - r, so a buffer
// goes to an image file as it is.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>

#include <glm/glm.hpp>

#include "detail/aligned.hpp"
#include "detail/numeric.hpp"
#include "error.hpp"

namespace scanrast {

// The row flip: memory holds rows top first, so window row y of a buffer
// `height` rows high is memory row height - 1 - y. For scalar integers and
// int32 lanes.
template <class T> SCANRAST_RULE T memory_row(const T& height, const T& y) noexcept {
    return height - detail::IntOps<T>::splat(1) - y;
}

// The largest framebuffer width or height (as llvmpipe's largest surface).
inline constexpr int max_framebuffer_size = 16384;

struct Rgba8 {
    std::uint8_t r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

// Float to 8-bit unorm: round half to even of c x 255 (the product in
// float) after clamping to [0, 1], as llvmpipe converts; NaN gives 0.
inline std::uint8_t to_unorm8(float c) noexcept {
    return static_cast<std::uint8_t>(std::nearbyint(detail::saturate(c) * 255.0f));
}
inline Rgba8 to_rgba8(glm::vec4 c) noexcept { return {to_unorm8(c.r), to_unorm8(c.g), to_unorm8(c.b), to_unorm8(c.a)}; }

// How a colour of the shading stages is stored in a pixel of each format.
inline void store_colour(Rgba8& px, glm::vec4 c) noexcept { px = to_rgba8(c); }
inline void store_colour(glm::vec4& px, glm::vec4 c) noexcept { px = detail::saturate(c); }
inline glm::vec4 load_colour(const Rgba8& px) noexcept { return glm::vec4(px.r, px.g, px.b, px.a) / 255.0f; }
inline glm::vec4 load_colour(const glm::vec4& px) noexcept { return px; }

inline void validate_size(int width, int height, const char* what = "framebuffer") {
    if (width < 1 || height < 1 || width > max_framebuffer_size || height > max_framebuffer_size)
        throw error(std::string(what) + " size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is outside 1x1 .. " + std::to_string(max_framebuffer_size) + "x" +
                    std::to_string(max_framebuffer_size));
}

// A colour buffer of `Colour` pixels (Rgba8 or glm::vec4) and a float depth buffer.
template <class Colour> class BasicFramebuffer {
public:
    using colour_type = Colour;

    // Throws scanrast::error for a size outside 1 .. max_framebuffer_size.
    BasicFramebuffer(int width, int height) : width_(width), height_(height) {
        validate_size(width, height);
        colour_.resize(std::size_t(width) * std::size_t(height));
        depth_.resize(std::size_t(width) * std::size_t(height), 1.0f);
    }

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }

    void clear_colour(glm::vec4 c) noexcept {
        Colour px{};
        store_colour(px, c);
        std::fill(colour_.begin(), colour_.end(), px);
    }
    void clear_depth(float d) noexcept { std::fill(depth_.begin(), depth_.end(), d); }
    void clear(glm::vec4 c, float d = 1.0f) noexcept {
        clear_colour(c);
        clear_depth(d);
    }

    // Memory row of window row y.
    int row_of(int y) const noexcept { return memory_row(height_, y); }
    std::size_t index(int x, int y) const noexcept {
        return std::size_t(row_of(y)) * std::size_t(width_) + std::size_t(x);
    }

    // Pixel (x, y) in window coordinates (y up). No bounds check.
    Colour& colour(int x, int y) noexcept { return colour_[index(x, y)]; }
    const Colour& colour(int x, int y) const noexcept { return colour_[index(x, y)]; }
    float& depth(int x, int y) noexcept { return depth_[index(x, y)]; }
    float depth(int x, int y) const noexcept { return depth_[index(x, y)]; }

    // Pixel (x, y) as float RGBA.
    glm::vec4 read(int x, int y) const noexcept { return load_colour(colour(x, y)); }

    // The buffers, rows top first.
    std::span<Colour> colour_pixels() noexcept { return colour_; }
    std::span<const Colour> colour_pixels() const noexcept { return colour_; }
    std::span<float> depth_values() noexcept { return depth_; }
    std::span<const float> depth_values() const noexcept { return depth_; }

private:
    int width_, height_;
    detail::aligned_vector<Colour> colour_;
    detail::aligned_vector<float> depth_;
};

using Framebuffer = BasicFramebuffer<Rgba8>;       // RGBA8 colour
using FramebufferF = BasicFramebuffer<glm::vec4>;  // RGBA32F colour

}  // namespace scanrast
#endif  // SCANRAST_CXX20
