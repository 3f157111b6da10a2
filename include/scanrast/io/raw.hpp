#pragma once
// The raw clip-space triangle format shared with the llvmpipe reference
// program, and raw float depth dumps. No dependencies beyond the standard
// library.
//
// Text: blank lines and lines starting with '#' are ignored; the first other
// line is "W H"; every further line is one triangle of 21 numbers, three
// vertices of "x y z w r g b" in clip space. Numbers are read as strtod
// reads them, so "nan" and "inf" are numbers.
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
#include <vector>

#include "../error.hpp"
#include "../framebuffer.hpp"
#include "../pipeline.hpp"
#include "../vertex.hpp"

namespace scanrast {

struct RawTriangles {
    int width = 0, height = 0;
    std::vector<ClipVertex> vertices;  // three per triangle
};

// Parses the raw format; throws scanrast::error naming `source` and the line
// number for a malformed size line, a short or long triangle line, or a word
// that is not a number.
inline RawTriangles parse_raw_triangles(std::istream& in, const std::string& source = "input") {
    RawTriangles raw;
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
        if (numbers.size() != 21)
            fail("expected 21 numbers (3 x 'x y z w r g b'), found " + std::to_string(numbers.size()));
        for (int k = 0; k < 3; ++k) {
            const double* n = &numbers[std::size_t(k) * 7];
            ClipVertex v;
            v.position = glm::vec4(float(n[0]), float(n[1]), float(n[2]), float(n[3]));
            v.colour = glm::vec4(float(n[4]), float(n[5]), float(n[6]), 1.0f);
            raw.vertices.push_back(v);
        }
    }
    if (!have_size) throw error(source + ": no size line 'W H'");
    return raw;
}

inline RawTriangles read_raw_triangles(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw error("cannot read " + path);
    return parse_raw_triangles(in, path);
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

// Renders raw triangles as the raw command does: no lighting, no culling,
// depth LESS, cleared to black (alpha 1) and depth 1; colours clamped.
template <class Colour> Stats render_raw(const RawTriangles& raw, BasicFramebuffer<Colour>& fb) {
    fb.clear({0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
    Options o;
    o.cull = CullMode::none;
    o.path = Path::reference;  // raw colours may be anything (outside [0, 1], NaN), which only the reference takes
    return draw_triangles(fb, std::span<const ClipVertex>(raw.vertices), o);
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
