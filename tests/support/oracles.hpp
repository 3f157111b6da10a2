#pragma once
// Oracles: what the rasterizer must give, computed from the definitions in
// exact integer arithmetic, never by the code under test.
//
// Points are in 16.8 fixed point relative to pixel centres: window
// coordinate x = fx / 256 + 0.5, so the centre of pixel (px, py) is
// (256 px, 256 py). A pixel is covered when its centre is inside the
// triangle, or on an edge that owns its centres: a left edge (the interior
// on its +x side) or a bottom edge (horizontal, the interior on its +y
// side), in OpenGL window coordinates.

#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <scanrast/framebuffer.hpp>

#include <glm/glm.hpp>

namespace test_support {

using i64 = std::int64_t;
__extension__ typedef __int128 i128;

inline constexpr i64 one = 256;  // one pixel in 16.8 fixed point

struct Fix {
    i64 x = 0, y = 0;
    friend bool operator==(const Fix&, const Fix&) = default;
};

inline Fix centre(i64 px, i64 py) { return {px * one, py * one}; }

// Twice the signed area of (o, a, b); > 0 when counter-clockwise (y up).
inline i64 cross(Fix o, Fix a, Fix b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Is p admitted by the directed edge a -> b whose interior is on its left?
inline bool edge_admits(Fix a, Fix b, Fix p) {
    const i64 e = cross(a, b, p);
    if (e != 0) return e > 0;
    // p is on the edge's line. The left normal (-dy, dx) points into the
    // interior: a left edge has it towards +x, a bottom edge (horizontal)
    // towards +y.
    const i64 dx = b.x - a.x, dy = b.y - a.y;
    const bool left_edge = -dy > 0;
    const bool bottom_edge = dy == 0 && dx > 0;
    return left_edge || bottom_edge;
}

// Does the triangle cover pixel (px, py)? Either winding; zero area covers nothing.
inline bool oracle_covers(Fix a, Fix b, Fix c, i64 px, i64 py) {
    const i64 area = cross(a, b, c);
    if (area == 0) return false;
    if (area < 0) std::swap(b, c);
    const Fix p = centre(px, py);
    return edge_admits(a, b, p) && edge_admits(b, c, p) && edge_admits(c, a, p);
}
inline bool oracle_covers(const std::array<Fix, 3>& t, i64 px, i64 py) {
    return oracle_covers(t[0], t[1], t[2], px, py);
}

// Does the convex polygon (counter-clockwise) cover pixel (px, py)?
inline bool oracle_polygon_covers(const std::vector<Fix>& ccw, i64 px, i64 py) {
    const Fix p = centre(px, py);
    for (std::size_t i = 0; i < ccw.size(); ++i)
        if (!edge_admits(ccw[i], ccw[(i + 1) % ccw.size()], p)) return false;
    return true;
}

// Exactly round_half_even((x_window - 0.5) 256) for x_window = (ndc + 1) size / 2 + origin,
// from the binary expansion of the float, in 128-bit integers.
inline i64 snap_oracle(float ndc, int origin, int size) {
    int e = 0;
    const float m = std::frexp(ndc, &e);
    const i64 mant = i64(std::ldexp(m, 24));  // ndc = mant 2^(e - 24), exactly
    e -= 24;
    const i64 scale = 128 * i64(size);
    const i64 offset = 128 * i64(size) + 256 * i64(origin) - 128;  // even
    const i128 num = i128(mant) * scale;                           // times 2^e
    if (e >= 0) return i64((num << e) + offset);
    const int k = -e;
    // |num 2^-k| < 2^45 2^-90 < 1/2 and the offset is even: the result is the offset.
    if (k > 90) return offset;
    const i128 total = num + (i128(offset) << k);
    const i128 q = total >> k;  // floor
    const i128 r = total - (q << k);
    const i128 half = i128(1) << (k - 1);
    if (r > half || (r == half && (q & 1) != 0)) return i64(q + 1);
    return i64(q);
}

// NDC of a fixed-point window coordinate (an exact float when size is a power of two).
inline float ndc_of(i64 f, int origin, int size) {
    const double window = double(f) / 256.0 + 0.5;
    return float(2.0 * (window - double(origin)) / double(size) - 1.0);
}

// 8-bit unorm by the definition: clamp to [0, 1] (NaN to 0), the product
// c 255 in float, rounded half to even.
inline std::uint8_t unorm8_oracle(float c) {
    if (!(c > 0.0f)) return 0;
    if (c >= 1.0f) return 255;
    const float p = c * 255.0f;
    const double fl = std::floor(double(p));
    const double frac = double(p) - fl;
    int k = int(fl);
    if (frac > 0.5 || (frac == 0.5 && k % 2 == 1)) ++k;
    return std::uint8_t(k);
}

inline scanrast::Rgba8 rgba8_oracle(glm::vec4 c) {
    return {unorm8_oracle(c.r), unorm8_oracle(c.g), unorm8_oracle(c.b), unorm8_oracle(c.a)};
}

}  // namespace test_support
