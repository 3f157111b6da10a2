#pragma once
// Colour and depth buffers: the owning BasicFramebuffer (Framebuffer,
// FramebufferBgra8, FramebufferF) and non-owning views over memory the
// caller owns (ColourView, DepthView, FramebufferView), which the reference
// draws into in place.
//
// Window convention (OpenGL's): the window origin is the lower left corner,
// y points up, pixel (x, y) has its centre at (x + 0.5, y + 0.5). Memory
// holds rows top first: row r holds window y = height - 1 - r, so a buffer
// goes to an image file as it is.
//
// Pixel formats, as bytes in memory:
//   rgba8    R, G, B, A, one byte each (unorm: c x 255 rounded, clamped)
//   bgra8    B, G, R, A, one byte each (what window systems and SDL take)
//   rgba32f  R, G, B, A as four floats, not clamped: HDR values are stored
//            as they are (only NaN is stored as 0)

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>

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

enum class PixelFormat { rgba8, bgra8, rgba32f };

// Bytes per pixel of a format; 0 for a value that is none of them.
constexpr int pixel_bytes(PixelFormat f) noexcept {
    switch (f) {
        case PixelFormat::rgba8: return 4;
        case PixelFormat::bgra8: return 4;
        case PixelFormat::rgba32f: return 16;
    }
    return 0;
}

inline std::string format_name(PixelFormat f) {
    switch (f) {
        case PixelFormat::rgba8: return "rgba8";
        case PixelFormat::bgra8: return "bgra8";
        case PixelFormat::rgba32f: return "rgba32f";
    }
    return "unknown (" + std::to_string(int(f)) + ")";
}

struct Rgba8 {
    std::uint8_t r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};
struct Bgra8 {  // the bytes in memory order
    std::uint8_t b = 0, g = 0, r = 0, a = 0;
    friend bool operator==(const Bgra8&, const Bgra8&) = default;
};

// Float to 8-bit unorm: round half to even of c x 255 (the product in
// float) after clamping to [0, 1], as llvmpipe converts; NaN gives 0.
inline std::uint8_t to_unorm8(float c) noexcept {
    return static_cast<std::uint8_t>(std::nearbyint(detail::saturate(c) * 255.0f));
}
inline Rgba8 to_rgba8(glm::vec4 c) noexcept { return {to_unorm8(c.r), to_unorm8(c.g), to_unorm8(c.b), to_unorm8(c.a)}; }

namespace detail {
// What a float target stores: the value itself, NaN as 0 (no NaN in any buffer).
inline float not_nan(float c) noexcept { return c == c ? c : 0.0f; }
inline glm::vec4 not_nan(glm::vec4 c) noexcept { return {not_nan(c.r), not_nan(c.g), not_nan(c.b), not_nan(c.a)}; }
}  // namespace detail

// How a colour of the shading stages is stored in a pixel of each format:
// 8-bit formats clamp and round (to_unorm8), the float format keeps the value.
inline void store_colour(Rgba8& px, glm::vec4 c) noexcept { px = to_rgba8(c); }
inline void store_colour(Bgra8& px, glm::vec4 c) noexcept {
    px = {to_unorm8(c.b), to_unorm8(c.g), to_unorm8(c.r), to_unorm8(c.a)};
}
inline void store_colour(glm::vec4& px, glm::vec4 c) noexcept { px = detail::not_nan(c); }
inline glm::vec4 load_colour(const Rgba8& px) noexcept { return glm::vec4(px.r, px.g, px.b, px.a) / 255.0f; }
inline glm::vec4 load_colour(const Bgra8& px) noexcept { return glm::vec4(px.r, px.g, px.b, px.a) / 255.0f; }
inline glm::vec4 load_colour(const glm::vec4& px) noexcept { return px; }

// The format of a pixel type.
template <class Colour> constexpr PixelFormat pixel_format_of() noexcept {
    if constexpr (std::is_same_v<Colour, Rgba8>)
        return PixelFormat::rgba8;
    else if constexpr (std::is_same_v<Colour, Bgra8>)
        return PixelFormat::bgra8;
    else {
        static_assert(std::is_same_v<Colour, glm::vec4>, "a pixel is Rgba8, Bgra8 or glm::vec4");
        return PixelFormat::rgba32f;
    }
}

inline void validate_size(int width, int height, const char* what = "framebuffer") {
    if (width < 1 || height < 1 || width > max_framebuffer_size || height > max_framebuffer_size)
        throw error(std::string(what) + " size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is outside 1x1 .. " + std::to_string(max_framebuffer_size) + "x" +
                    std::to_string(max_framebuffer_size));
}

namespace detail {
// Pixels are read and written with memcpy: a view's rows may start at any
// byte (an odd stride), where a typed access would be misaligned.
template <class T> T load_unaligned(const std::byte* p) noexcept {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}
template <class T> void store_unaligned(std::byte* p, const T& v) noexcept { std::memcpy(p, &v, sizeof(T)); }
inline std::byte* pixel_address(void* data, std::ptrdiff_t stride_bytes, int height, int bytes, int x, int y) noexcept {
    return static_cast<std::byte*>(data) + std::ptrdiff_t(memory_row(height, y)) * stride_bytes +
           std::ptrdiff_t(x) * bytes;
}
}  // namespace detail

// A colour buffer in memory the caller owns, drawn into in place (no copy):
// memory row r (window row height - 1 - r, rows top first) starts at byte
// r x stride_bytes of `data`; its pixels are pixel_bytes(format) bytes each,
// side by side. Any stride of at least width x pixel_bytes(format) and any
// alignment of `data` is taken. It is a view, as std::span is: copying it
// copies the pointer, and const does not protect the pixels.
struct ColourView {
    void* data = nullptr;
    int width = 0, height = 0;
    std::ptrdiff_t stride_bytes = 0;
    PixelFormat format = PixelFormat::rgba8;

    // The first byte of pixel (x, y), window coordinates. No bounds check.
    std::byte* pixel(int x, int y) const noexcept {
        return detail::pixel_address(data, stride_bytes, height, pixel_bytes(format), x, y);
    }
    // Pixel (x, y) as float RGBA (8-bit formats as byte / 255).
    glm::vec4 read(int x, int y) const noexcept {
        const std::byte* p = pixel(x, y);
        switch (format) {
            case PixelFormat::rgba8: return load_colour(detail::load_unaligned<Rgba8>(p));
            case PixelFormat::bgra8: return load_colour(detail::load_unaligned<Bgra8>(p));
            case PixelFormat::rgba32f: return detail::load_unaligned<glm::vec4>(p);
        }
        return glm::vec4(0.0f);
    }
    // Stores c at pixel (x, y) as store_colour does for the format.
    void write(int x, int y, glm::vec4 c) const noexcept {
        std::byte* p = pixel(x, y);
        switch (format) {
            case PixelFormat::rgba8: return store_pixel<Rgba8>(p, c);
            case PixelFormat::bgra8: return store_pixel<Bgra8>(p, c);
            case PixelFormat::rgba32f: return store_pixel<glm::vec4>(p, c);
        }
    }
    // Every pixel set to c (the bytes between rows are left alone).
    void clear(glm::vec4 c) const noexcept {
        switch (format) {
            case PixelFormat::rgba8: return fill<Rgba8>(c);
            case PixelFormat::bgra8: return fill<Bgra8>(c);
            case PixelFormat::rgba32f: return fill<glm::vec4>(c);
        }
    }

private:
    template <class P> static void store_pixel(std::byte* p, glm::vec4 c) noexcept {
        P px{};
        store_colour(px, c);
        detail::store_unaligned(p, px);
    }
    template <class P> void fill(glm::vec4 c) const noexcept {
        P px{};
        store_colour(px, c);
        for (int r = 0; r < height; ++r) {
            std::byte* row = static_cast<std::byte*>(data) + std::ptrdiff_t(r) * stride_bytes;
            for (int x = 0; x < width; ++x)
                detail::store_unaligned(row + std::ptrdiff_t(x) * std::ptrdiff_t(sizeof(P)), px);
        }
    }
};

// A float depth buffer in memory the caller owns, laid out as ColourView's
// (rows top first, stride_bytes >= width x 4, any alignment).
struct DepthView {
    void* data = nullptr;
    int width = 0, height = 0;
    std::ptrdiff_t stride_bytes = 0;

    float read(int x, int y) const noexcept {
        return detail::load_unaligned<float>(detail::pixel_address(data, stride_bytes, height, 4, x, y));
    }
    void write(int x, int y, float d) const noexcept {
        detail::store_unaligned(detail::pixel_address(data, stride_bytes, height, 4, x, y), d);
    }
    void clear(float d) const noexcept {
        for (int r = 0; r < height; ++r) {
            std::byte* row = static_cast<std::byte*>(data) + std::ptrdiff_t(r) * stride_bytes;
            for (int x = 0; x < width; ++x) detail::store_unaligned(row + std::ptrdiff_t(x) * 4, d);
        }
    }
};

// A target to draw into: a colour view and, optionally, a depth view of the
// same size. Without one (depth.data null) there is no depth buffer: every
// fragment passes and no depth is written, as in OpenGL without a depth
// attachment.
struct FramebufferView {
    ColourView colour;
    DepthView depth{};

    int width() const noexcept { return colour.width; }
    int height() const noexcept { return colour.height; }
    bool has_depth() const noexcept { return depth.data != nullptr; }
    void clear(glm::vec4 c, float d = 1.0f) const noexcept {
        colour.clear(c);
        if (has_depth()) depth.clear(d);
    }
};

namespace detail {
inline void validate_layout(const void* data, int width, int height, std::ptrdiff_t stride_bytes, int bytes,
                            const std::string& what) {
    if (data == nullptr) throw error(what + " pointer is null");
    validate_size(width, height, what.c_str());
    const std::ptrdiff_t row = std::ptrdiff_t(width) * bytes;
    if (stride_bytes < row)
        throw error(what + " row stride " + std::to_string(stride_bytes) + " bytes is less than its width " +
                    std::to_string(width) + " x " + std::to_string(bytes) + " bytes per pixel");
    if (stride_bytes > (PTRDIFF_MAX - row) / height)  // every byte's offset must fit a ptrdiff_t
        throw error(what + " row stride " + std::to_string(stride_bytes) + " bytes is too large for " +
                    std::to_string(height) + " rows");
}
}  // namespace detail

// Throws scanrast::error, naming what is wrong, for a view that cannot be
// drawn into: an unknown format, a null pointer, a size outside
// 1 .. max_framebuffer_size, or a row stride below width x pixel bytes.
inline void validate(const ColourView& v) {
    const int bytes = pixel_bytes(v.format);
    if (bytes == 0) throw error("colour view format " + format_name(v.format) + " is not rgba8, bgra8 or rgba32f");
    detail::validate_layout(v.data, v.width, v.height, v.stride_bytes, bytes, "colour view");
}
inline void validate(const DepthView& v) {
    detail::validate_layout(v.data, v.width, v.height, v.stride_bytes, 4, "depth view");
}
// A null depth pointer is taken (no depth buffer); a depth view must be the colour view's size.
inline void validate(const FramebufferView& v) {
    validate(v.colour);
    if (!v.has_depth()) return;
    validate(v.depth);
    if (v.depth.width != v.colour.width || v.depth.height != v.colour.height)
        throw error("depth view size " + std::to_string(v.depth.width) + "x" + std::to_string(v.depth.height) +
                    " differs from the colour view's " + std::to_string(v.colour.width) + "x" +
                    std::to_string(v.colour.height));
}

// A colour buffer of `Colour` pixels (Rgba8, Bgra8 or glm::vec4) and a float
// depth buffer, rows top first with no gap between rows; view() is the same
// memory as a FramebufferView.
template <class Colour> class BasicFramebuffer {
public:
    using colour_type = Colour;
    static constexpr PixelFormat format = pixel_format_of<Colour>();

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

    // The same memory as views (valid while the framebuffer lives and is not moved from).
    ColourView colour_view() noexcept {
        return {colour_.data(), width_, height_, std::ptrdiff_t(width_) * std::ptrdiff_t(sizeof(Colour)), format};
    }
    DepthView depth_view() noexcept { return {depth_.data(), width_, height_, std::ptrdiff_t(width_) * 4}; }
    FramebufferView view() noexcept { return {colour_view(), depth_view()}; }

private:
    int width_, height_;
    detail::aligned_vector<Colour> colour_;
    detail::aligned_vector<float> depth_;
};

using Framebuffer = BasicFramebuffer<Rgba8>;       // RGBA8 colour
using FramebufferBgra8 = BasicFramebuffer<Bgra8>;  // BGRA8 colour
using FramebufferF = BasicFramebuffer<glm::vec4>;  // RGBA32F colour, not clamped

}  // namespace scanrast
#endif  // SCANRAST_CXX20
