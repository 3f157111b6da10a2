#pragma once
// Image files through OpenImageIO: write a colour buffer to any format OIIO
// writes (PNG, EXR, TIFF, ...; chosen by the file name's extension) and
// read an image back. With model.hpp (which includes it), the only scanrast
// headers that need OIIO.

#include "../detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "../error.hpp"
#include "../framebuffer.hpp"
#include "../texture.hpp"

namespace scanrast {

// The error of a failed image read or write (not a bad input to the
// pipeline, so not scanrast::error).
class image_error : public std::runtime_error {
public:
    explicit image_error(const std::string& what) : std::runtime_error("scanrast: " + what) {}
};

namespace detail {
inline OIIO::TypeDesc oiio_type(const Rgba8*) { return OIIO::TypeDesc::UINT8; }
inline OIIO::TypeDesc oiio_type(const Bgra8*) { return OIIO::TypeDesc::UINT8; }  // not reached: swizzled first
inline OIIO::TypeDesc oiio_type(const glm::vec4*) { return OIIO::TypeDesc::FLOAT; }
}  // namespace detail

// Writes the colour buffer, top row first, 4 channels (R, G, B, A), to
// `path`. 8-bit buffers are stored as they are (BGRA8 put in RGBA order);
// float buffers keep float precision where the format has it and are
// converted by OIIO where it has not.
template <class Colour> void write_image(const std::string& path, const BasicFramebuffer<Colour>& fb) {
    if constexpr (std::is_same_v<Colour, Bgra8>) {
        Framebuffer rgba(fb.width(), fb.height());
        std::transform(fb.colour_pixels().begin(), fb.colour_pixels().end(), rgba.colour_pixels().begin(), [](Bgra8 p) {
            return Rgba8{p.r, p.g, p.b, p.a};
        });
        return write_image(path, rgba);
    }
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw image_error("cannot write an image to " + path + ": " + OIIO::geterror());
    const OIIO::TypeDesc type = detail::oiio_type(static_cast<const Colour*>(nullptr));
    OIIO::ImageSpec spec(fb.width(), fb.height(), 4, type);
    spec.attribute("oiio:UnassociatedAlpha", 1);  // store the values as they are
    if (!out->open(path, spec)) throw image_error("cannot open " + path + ": " + out->geterror());
    const bool ok = out->write_image(type, fb.colour_pixels().data());
    const std::string err = ok ? std::string() : out->geterror();
    if (!out->close() || !ok) throw image_error("writing " + path + " failed: " + err);
}

// Writes the depth buffer, top row first, as one float channel to `path`
// (EXR and TIFF keep the floats; 8- and 16-bit formats get OIIO's
// conversion of [0, 1], so depth 1, the cleared value, is white).
template <class Colour> void write_depth_image(const std::string& path, const BasicFramebuffer<Colour>& fb) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw image_error("cannot write an image to " + path + ": " + OIIO::geterror());
    OIIO::ImageSpec spec(fb.width(), fb.height(), 1, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"Z"};
    if (!out->open(path, spec)) throw image_error("cannot open " + path + ": " + out->geterror());
    const bool ok = out->write_image(OIIO::TypeDesc::FLOAT, fb.depth_values().data());
    const std::string err = ok ? std::string() : out->geterror();
    if (!out->close() || !ok) throw image_error("writing " + path + " failed: " + err);
}

namespace detail {
// Any image OIIO reads as RGBA8 texels, rows top first (as files store
// them): 1 channel is grey, 2 grey and alpha, 3 RGB (alpha 255), 4 or more
// the first four as RGBA; colours as stored, not premultiplied by alpha.
// Sizes beyond max_framebuffer_size are refused before any allocation.
struct Rgba8Image {
    int width = 0, height = 0;
    std::vector<Rgba8> texels;
};
// With `proxy`, the bytes come from it and `path` only names them (its
// extension picks the format) for OIIO and the messages.
inline Rgba8Image read_rgba8_image(const std::string& path, OIIO::Filesystem::IOProxy* proxy = nullptr) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    // OIIO 2.4 takes a proxy through the configuration (its `ioproxy` argument
    // alone still opens the file by name).
    void* proxy_pointer = proxy;
    if (proxy) config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy_pointer);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) throw image_error("cannot read " + path + ": " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    const int w = spec.width, h = spec.height, nc = spec.nchannels;
    if (w < 1 || h < 1 || w > max_framebuffer_size || h > max_framebuffer_size || nc < 1)
        throw image_error(path + " is " + std::to_string(w) + "x" + std::to_string(h) + " with " + std::to_string(nc) +
                          " channels: outside 1x1 .. " + std::to_string(max_framebuffer_size) + "x" +
                          std::to_string(max_framebuffer_size));
    std::vector<std::uint8_t> data(std::size_t(w) * std::size_t(h) * std::size_t(nc));
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, data.data()))
        throw image_error("reading " + path + " failed: " + in->geterror());
    Rgba8Image image{w, h, std::vector<Rgba8>(std::size_t(w) * std::size_t(h))};
    for (std::size_t i = 0; i < image.texels.size(); ++i) {
        const std::uint8_t* p = &data[i * std::size_t(nc)];
        const std::uint8_t r = p[0], g = nc >= 3 ? p[1] : p[0], b = nc >= 3 ? p[2] : p[0];
        const std::uint8_t a = nc >= 4 ? p[3] : nc == 2 ? p[1] : 255;
        image.texels[i] = {r, g, b, a};
    }
    return image;
}
}  // namespace detail

// Reads any image OIIO reads into an RGBA8 framebuffer (rows top first, as
// files store them), its channels as detail::read_rgba8_image says.
inline Framebuffer read_image_rgba8(const std::string& path) {
    const detail::Rgba8Image image = detail::read_rgba8_image(path);
    Framebuffer fb(image.width, image.height);
    auto px = fb.colour_pixels();
    for (std::size_t i = 0; i < px.size(); ++i) px[i] = image.texels[i];
    return fb;
}

// Reads any image OIIO reads as an RGBA8 texture, oriented as OpenGL
// uploads it and model files expect: the file's bottom row is row t = 0, so
// v = 0 is the image's bottom edge and v = 1 its top (texel centres of file
// row r, of H, at v = (H - r - 0.5) / H), as the llvmpipe reference
// program's raw mode documents. Throws image_error for a file it cannot read.
namespace detail {
// An image's texels (rows top first) as a texture with the file's bottom row at t = 0.
inline Texture texture_from_file_rows(const Rgba8Image& image, TextureOptions options) {
    std::vector<Rgba8> rows(image.texels.size());
    const auto w = std::size_t(image.width);
    for (std::size_t t = 0; t < std::size_t(image.height); ++t)
        std::copy_n(image.texels.begin() + std::ptrdiff_t((std::size_t(image.height) - 1 - t) * w), w,
                    rows.begin() + std::ptrdiff_t(t * w));
    return Texture(image.width, image.height, rows, options);
}
}  // namespace detail

inline Texture read_texture(const std::string& path, TextureOptions options = {}) {
    return detail::texture_from_file_rows(detail::read_rgba8_image(path), options);
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
