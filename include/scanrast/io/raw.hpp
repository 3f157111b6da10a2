#pragma once
// The raw clip-space triangle format shared with the llvmpipe reference
// program, and raw float depth dumps. No dependencies beyond the standard
// library.
//
// Text: blank lines and lines starting with '#' are ignored; the first other
// line is "W H"; every further line is one triangle, three vertices in clip
// space of "x y z w r g b" (RawFormat::xyzwrgb, 21 numbers; alpha 1),
// "x y z w r g b a" (RawFormat::xyzwrgba, 24 numbers) or "x y z w r g b a u v"
// (RawFormat::xyzwrgbauv, 30 numbers: texture coordinates too). Numbers are read as
// strtod reads them, so "nan" and "inf" are numbers.
// Depth dump: W x H float32, little-endian, no header, rows BOTTOM first
// (window row 0 first, as glReadPixels returns them).

#include "../detail/config.hpp"
#if SCANRAST_CXX20

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/glm.hpp>

#include "../blend.hpp"
#include "../error.hpp"
#include "../framebuffer.hpp"
#include "../pipeline.hpp"
#include "../texture.hpp"
#include "../vertex.hpp"

namespace scanrast::detail {
// The uniforms of the textured raw mode's program (programs/raw_textured.hpp).
struct RawTexturedUniforms {
    const Texture* texture = nullptr;
    Sampler sampler;
};
}  // namespace scanrast::detail
#define SCANRAST_PROGRAM RawTextured
#define SCANRAST_PROGRAM_FILE "../../programs/raw_textured.hpp"  // from fast/pass/program_user.hpp
#include "../program_passes.hpp"

namespace scanrast {

// The vertex layouts of the reference program's --format.
enum class RawFormat { xyzwrgb, xyzwrgba, xyzwrgbauv };

struct RawTriangles {
    int width = 0, height = 0;
    std::vector<ClipVertex> vertices;  // three per triangle
    std::vector<glm::vec2> texcoords;  // xyzwrgbauv: one per vertex, else empty
    bool has_alpha = false;            // read from the file (xyzwrgba, xyzwrgbauv), not 1 by default
};

// Parses the raw format; throws scanrast::error naming `source` and the line
// number for a malformed size line, a short or long triangle line, or a word
// that is not a number.
inline RawTriangles parse_raw_triangles(std::istream& in, const std::string& source = "input",
                                        RawFormat format = RawFormat::xyzwrgb) {
    const bool uv = format == RawFormat::xyzwrgbauv, alpha = uv || format == RawFormat::xyzwrgba;
    const std::size_t per_vertex = uv ? 10 : alpha ? 8 : 7;
    RawTriangles raw;
    raw.has_alpha = alpha;
    bool have_size = false;
    std::string line;
    int line_no = 0;
    const auto fail = [&](const std::string& why) { throw error(source + ":" + std::to_string(line_no) + ": " + why); };
    while (std::getline(in, line)) {
        ++line_no;
        const std::size_t first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        std::istringstream words(line);
        std::vector<double> numbers;
        std::string word;
        while (words >> word) {
            char* end = nullptr;
            const double v = std::strtod(word.c_str(), &end);
            if (end == word.c_str() || *end != '\0') fail("'" + word + "' is not a number");
            numbers.push_back(v);
        }
        if (!have_size) {
            if (numbers.size() != 2) fail("expected the size 'W H'");
            const double w = numbers[0], h = numbers[1];
            if (!(w >= 1 && w <= max_framebuffer_size && h >= 1 && h <= max_framebuffer_size) || w != int(w) ||
                h != int(h))
                fail("size must be two integers in 1.." + std::to_string(max_framebuffer_size));
            raw.width = int(w);
            raw.height = int(h);
            have_size = true;
            continue;
        }
        if (numbers.size() != 3 * per_vertex)
            fail("expected " + std::to_string(3 * per_vertex) + " numbers (3 x '" +
                 (uv      ? "x y z w r g b a u v"
                  : alpha ? "x y z w r g b a"
                          : "x y z w r g b") +
                 "'), found " + std::to_string(numbers.size()));
        for (std::size_t k = 0; k < 3; ++k) {
            const double* n = &numbers[k * per_vertex];
            ClipVertex v;
            v.position = glm::vec4(float(n[0]), float(n[1]), float(n[2]), float(n[3]));
            v.colour = glm::vec4(float(n[4]), float(n[5]), float(n[6]), alpha ? float(n[7]) : 1.0f);
            raw.vertices.push_back(v);
            if (uv) raw.texcoords.push_back({float(n[8]), float(n[9])});
        }
    }
    if (!have_size) throw error(source + ": no size line 'W H'");
    return raw;
}

inline RawTriangles read_raw_triangles(const std::string& path, RawFormat format = RawFormat::xyzwrgb) {
    std::ifstream in(path);
    if (!in) throw error("cannot read " + path);
    return parse_raw_triangles(in, path, format);
}

// Writes the depth buffer as raw float32, little-endian, bottom row first.
template <class Colour> void write_depth_f32(const std::string& path, const BasicFramebuffer<Colour>& fb) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw error("cannot write " + path);
    for (int y = 0; y < fb.height(); ++y)
        for (int x = 0; x < fb.width(); ++x) {
            auto bits = std::bit_cast<std::uint32_t>(fb.depth(x, y));
            const char bytes[4] = {char(bits & 0xff), char((bits >> 8) & 0xff), char((bits >> 16) & 0xff),
                                   char(bits >> 24)};
            out.write(bytes, 4);
        }
    if (!out) throw error("writing " + path + " failed");
}

// Reads a W x H raw float32 depth dump (bottom row first) into window order:
// result[y * width + x] is window pixel (x, y).
inline std::vector<float> read_depth_f32(const std::string& path, int width, int height) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw error("cannot read " + path);
    std::vector<float> d(std::size_t(width) * std::size_t(height));
    for (float& v : d) {
        unsigned char b[4];
        if (!in.read(reinterpret_cast<char*>(b), 4))
            throw error(path + " is shorter than " + std::to_string(width) + "x" + std::to_string(height) + " floats");
        v = std::bit_cast<float>(std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
                                 std::uint32_t(b[3]) << 24);
    }
    return d;
}

// The reference program's raw-mode state, with the same defaults.
struct RawOptions {
    BlendMode blend = BlendMode::none;  // its none, alpha and add are none, alpha and additive
    bool depth_test = true;             // DepthFunc::less; off also stops depth writes, as in GL
    bool depth_write = true;            // after the clear, which always clears depth to 1
    glm::vec4 clear{0.0f, 0.0f, 0.0f, 1.0f};
    Path path = Path::reference;  // the definition; Path::fast takes every raw input too (as draw_triangles)
    int threads = 1;              // Path::fast
    // The texture (xyzwrgbauv), GL_MODULATE: the fragment is the clamped
    // colour times the texel. It must have texture coordinates, and they a texture.
    const Texture* texture = nullptr;
    Sampler sampler{.min_filter = Filter::linear};  // the reference program's defaults: linear, linear, repeat
};

// Renders raw triangles as the raw command does: no lighting, no culling,
// depth LESS (unless options say otherwise), cleared to options.clear and
// depth 1, drawn in file order; colours clamped when stored. As the
// reference program writes it, alpha is what was drawn when the triangles
// have alpha or blending is on, and 1 (255) everywhere otherwise.
template <class Colour>
Stats render_raw(const RawTriangles& raw, BasicFramebuffer<Colour>& fb, const RawOptions& options = {}) {
    Options o;
    o.cull = CullMode::none;
    o.path = options.path;
    o.threads = options.threads;
    o.blend = options.blend;
    o.depth_test = options.depth_test;
    o.depth_write = options.depth_write;
    fb.clear(options.clear, 1.0f);
    if ((options.texture != nullptr) != !raw.texcoords.empty())
        throw error(options.texture ? "a texture needs texture coordinates (--format xyzwrgbauv)"
                                    : "texture coordinates (--format xyzwrgbauv) need a texture");
    Stats stats;
    if (options.texture) {  // through programs/raw_textured.hpp: the clip position as attribute 0
        if (raw.texcoords.size() != raw.vertices.size())
            throw error("raw triangles have " + std::to_string(raw.texcoords.size()) + " texture coordinates for " +
                        std::to_string(raw.vertices.size()) + " vertices");
        Mesh m = detail::clip_space_mesh(raw.vertices, {}, true);
        m.texcoords = raw.texcoords;
        validate(options.sampler);
        const detail::RawTexturedUniforms u{options.texture, options.sampler};
        stats = draw(fb, m, u, o);
    } else {
        stats = draw_triangles(fb, std::span<const ClipVertex>(raw.vertices), o);
    }
    if (!raw.has_alpha && options.blend == BlendMode::none)
        for (Colour& px : fb.colour_pixels()) {
            if constexpr (std::is_same_v<Colour, glm::vec4>)
                px.a = 1.0f;
            else
                px.a = 255;
        }
    return stats;
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
