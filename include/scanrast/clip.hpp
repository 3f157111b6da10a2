#pragma once
// Culling against the view volume and homogeneous Sutherland-Hodgman
// clipping, in clip space (before the divide by w).
//
// The clip volume: w > 0 always; the near plane z >= -w and the far plane
// z <= w; and for x and y a guard band, larger than the viewport, sized so
// that every window coordinate that reaches setup lies within
// +-guard_band_extent pixels, where 16.8 fixed point and 64-bit edge
// functions cannot overflow. Geometry outside the guard band is clipped,
// never wrapped. Triangles that lie wholly outside one plane of the view
// frustum (|x|, |y| <= w included) are rejected without clipping.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

#include "detail/exact.hpp"
#include "detail/numeric.hpp"
#include "vertex.hpp"

namespace scanrast {

// Window coordinates that reach setup lie within +-this many pixels.
inline constexpr double guard_band_extent = 32768.0;
// The smallest w kept by clipping: "w > 0" as a plane.
inline constexpr double min_clip_w = 1.17549435e-38;  // smallest normal float

// A plane of the clip volume: inside where a.x + b.y + c.z + d.w + e >= 0.
struct ClipPlane {
    glm::dvec4 normal;
    double offset = 0.0;
    double distance(const glm::dvec4& p) const noexcept {
        return normal.x * p.x + normal.y * p.y + normal.z * p.z + normal.w * p.w + offset;
    }
};

inline constexpr int clip_plane_count = 7;
// Each plane adds at most one vertex to a convex polygon.
inline constexpr int max_clip_vertices = 3 + clip_plane_count;

struct ClipVolume {
    // w > 0, near, far, then the guard band: left, right, bottom, top.
    std::array<ClipPlane, clip_plane_count> planes;
    // The view frustum's x and y planes (|x|, |y| <= w), for rejection only.
    std::array<ClipPlane, 4> frustum;
    // The guard band in NDC (each exactly a float).
    double left = 0, right = 0, bottom = 0, top = 0;
};

// The clip volume of a viewport at (x, y) of size w x h pixels: the guard
// band in NDC is where x_window = x + (x_ndc + 1) w / 2 stays within the
// guard band extent. Its bounds are floats (rounded inwards), so that every
// plane test below compares exact products of floats: the outcode of a
// vertex is the same however the arithmetic is scheduled (fused or not,
// scalar or SIMD).
inline ClipVolume clip_volume(int vx, int vy, int vw, int vh) noexcept {
    const double g = guard_band_extent;
    const auto inwards = [](double bound, bool upper) {
        const float f = float(bound);
        return double(upper ? (double(f) > bound ? std::nextafter(f, 0.0f) : f)
                            : (double(f) < bound ? std::nextafter(f, 0.0f) : f));
    };
    const double left = inwards(2.0 * (-g - vx) / vw - 1.0, false), right = inwards(2.0 * (g - vx) / vw - 1.0, true);
    const double bottom = inwards(2.0 * (-g - vy) / vh - 1.0, false), top = inwards(2.0 * (g - vy) / vh - 1.0, true);
    ClipVolume v;
    v.planes = {{
        {{0, 0, 0, 1}, -min_clip_w},  // w >= min_clip_w
        {{0, 0, 1, 1}, 0.0},          // near: z >= -w
        {{0, 0, -1, 1}, 0.0},         // far: z <= w
        {{1, 0, 0, -left}, 0.0},      // x >= left w
        {{-1, 0, 0, right}, 0.0},     // x <= right w
        {{0, 1, 0, -bottom}, 0.0},    // y >= bottom w
        {{0, -1, 0, top}, 0.0},       // y <= top w
    }};
    v.frustum = {{
        {{1, 0, 0, 1}, 0.0},
        {{-1, 0, 0, 1}, 0.0},
        {{0, 1, 0, 1}, 0.0},
        {{0, -1, 0, 1}, 0.0},
    }};
    v.left = left;
    v.right = right;
    v.bottom = bottom;
    v.top = top;
    return v;
}

// Bit i set: the point is outside clip plane i; bits 7..10: outside a
// frustum side (left, right, bottom, top); bit 11: a coordinate is NaN or
// infinite. Each test compares exact values (a float, or the product of
// two floats, in double).
inline constexpr std::uint32_t outcode_non_finite = 1u << 11;
inline std::uint32_t outcode(const ClipVolume& v, const glm::vec4& p) noexcept {
    const double x = p.x, y = p.y, z = p.z, w = p.w;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || !std::isfinite(w))
        return outcode_non_finite | 0x7ffu;
    std::uint32_t code = 0;
    code |= (w < min_clip_w) ? 1u << 0 : 0u;
    code |= (z < -w) ? 1u << 1 : 0u;
    code |= (z > w) ? 1u << 2 : 0u;
    code |= (x < v.left * w) ? 1u << 3 : 0u;
    code |= (x > v.right * w) ? 1u << 4 : 0u;
    code |= (y < v.bottom * w) ? 1u << 5 : 0u;
    code |= (y > v.top * w) ? 1u << 6 : 0u;
    code |= (x < -w) ? 1u << 7 : 0u;
    code |= (x > w) ? 1u << 8 : 0u;
    code |= (y < -w) ? 1u << 9 : 0u;
    code |= (y > w) ? 1u << 10 : 0u;
    return code;
}
inline constexpr std::uint32_t clip_planes_mask = (1u << clip_plane_count) - 1u;

// A clipped polygon. Positions are kept in double while clipping; `source`
// says which input vertex a polygon vertex is (0..2) or -1 where clipping
// made it, so that setup projects input vertices exactly as it does for
// triangles that needed no clipping (their window positions, and so shared
// edges, are then the same whichever neighbour was clipped). `on_edge` has
// bit e set where the vertex lies on input edge e (from vertex e to e + 1),
// `on_plane` bit i where clipping put it on clip plane i: an edge of the
// polygon lies on the input edge or the plane its two ends share.
struct ClipPolygon {
    std::array<ClipVertex, max_clip_vertices> vertices;
    std::array<glm::dvec4, max_clip_vertices> positions;
    std::array<int, max_clip_vertices> source;
    std::array<std::uint8_t, max_clip_vertices> on_edge;
    std::array<std::uint8_t, max_clip_vertices> on_plane;
    std::array<ClipVertex, 3> input;  // the input triangle
    int count = 0;
};

namespace detail {
// The signed distance of a float point to a clip plane, exactly.
inline Expansion<8> exact_distance(const ClipPlane& plane, const glm::vec4& p) noexcept {
    Expansion<8> d;
    for (int c = 0; c < 4; ++c)
        if (plane.normal[c] != 0.0) d.add_product(plane.normal[c], double(p[c]));
    if (plane.offset != 0.0) d.add(plane.offset);
    return d;
}

// Where input edge (a, b) meets the plane: (d_b a - d_a b) / (d_b - d_a),
// each coordinate's numerator and the denominator summed exactly, so the
// point is right to a rounding even when a and b are 1e38 apart and it lies
// near the origin. The endpoints are taken in a fixed order, so both
// triangles of a shared edge get the same bits.
inline glm::dvec4 exact_edge_intersection(const ClipPlane& plane, glm::vec4 a, glm::vec4 b) noexcept {
    const auto before = [](const glm::vec4& u, const glm::vec4& v) {
        for (int c = 0; c < 4; ++c)
            if (u[c] != v[c]) return u[c] < v[c];
        return false;
    };
    if (before(b, a)) std::swap(a, b);
    const Expansion<8> da = exact_distance(plane, a), db = exact_distance(plane, b);
    Expansion<8> den;
    for (std::size_t i = 0; i < db.count; ++i) den.add(db.terms[i]);
    for (std::size_t i = 0; i < da.count; ++i) den.add(-da.terms[i]);
    const double denominator = den.value();
    glm::dvec4 p;
    for (int c = 0; c < 4; ++c) {
        Expansion<32> num;
        for (std::size_t i = 0; i < db.count; ++i) num.add_product(db.terms[i], double(a[c]));
        for (std::size_t i = 0; i < da.count; ++i) num.add_product(-da.terms[i], double(b[c]));
        p[c] = num.value() / denominator;
    }
    return p;
}

// Where the line along which plane k cuts the triangle (a point of the
// polygon's edge along k) crosses plane p, exactly. A point of the triangle
// in 4D is sum c_i P_i with barycentric coordinates c summing to 1, and a
// plane's distance there is sum c_i d(P_i): so with D_k and D_p the planes'
// distances at the input vertices, c is D_k x D_p normalised to sum 1 (the
// only point of the triangle's plane on both). Sums and products are exact
// (expansions), so points of very different size (near w = 0, "at
// infinity", beside w = 1e38) meet without cancellation. False where the
// planes cut the triangle along one line, in parallel, or outside it: the
// caller interpolates instead.
inline bool exact_plane_intersection(const ClipPlane& k, const ClipPlane& p, const std::array<glm::vec4, 3>& in,
                                     glm::dvec4& point, glm::dvec3& bary) noexcept {
    std::array<Expansion<8>, 3> dk, dp;
    for (std::size_t i = 0; i < 3; ++i) dk[i] = exact_distance(k, in[i]), dp[i] = exact_distance(p, in[i]);
    std::array<Expansion<32>, 3> c;
    Expansion<32> sum;
    for (std::size_t i = 0; i < 3; ++i) {
        const std::size_t j = (i + 1) % 3, l = (i + 2) % 3;
        c[i] = difference<32>(product<32>(dk[j], dp[l]), product<32>(dk[l], dp[j]));
        for (std::size_t t = 0; t < c[i].count; ++t) sum.add(c[i].terms[t]);
    }
    const double s = sum.value();
    if (!(s != 0.0) || !std::isfinite(s)) return false;
    for (std::size_t i = 0; i < 3; ++i) {
        bary[int(i)] = c[i].value() / s;
        if (!(bary[int(i)] >= 0.0)) return false;
    }
    for (int a = 0; a < 4; ++a) {
        Expansion<32> num;
        for (std::size_t i = 0; i < 3; ++i)
            for (std::size_t t = 0; t < c[i].count; ++t) num.add_product(c[i].terms[t], double(in[i][a]));
        point[a] = num.value() / s;
    }
    return all_finite(point);
}
}  // namespace detail

// The intersection of edge (inside, outside) with a plane. On an input edge
// it is computed exactly from that edge's input endpoints (see above), so an
// edge shared by two triangles clips to the same point from both sides;
// along an earlier clip plane, exactly as the point of the triangle on both
// planes. Only where neither applies (rounding made the two ends share no
// line, or the corner lies off the edge) is the edge interpolated, with
// t = d_in / (d_in - d_out) in [0, 1], from its nearer end.
// Either way the point is then put exactly onto the plane, so rounding
// cannot leave it on the wrong side (at w <= 0, say).
inline void clip_intersection(const ClipPlane& plane, int plane_index, const ClipPolygon& in, int i_in, double d_in,
                              int i_out, double d_out, ClipPolygon& out, const ClipVolume& volume) noexcept {
    const double t = std::clamp(d_in / (d_in - d_out), 0.0, 1.0), t_out = std::clamp(-d_out / (d_in - d_out), 0.0, 1.0);
    const std::size_t ia = std::size_t(i_in), ib = std::size_t(i_out);
    const glm::dvec4 a = in.positions[ia], b = in.positions[ib];
    const auto edge = std::uint8_t(in.on_edge[ia] & in.on_edge[ib]);
    const auto planes = std::uint8_t(in.on_plane[ia] & in.on_plane[ib] & ~(1u << plane_index));
    // From the nearer end: a + t (b - a) near b cancels when |a| >> |b|.
    glm::dvec4 p = t <= 0.5 ? a + t * (b - a) : b + t_out * (a - b);
    const std::size_t k = std::size_t(out.count++);
    out.vertices[k] = lerp(in.vertices[ia], in.vertices[ib], float(t));
    const std::array<glm::vec4, 3> corners = {in.input[0].position, in.input[1].position, in.input[2].position};
    if (edge != 0) {
        const int e = (edge & 1) ? 0 : (edge & 2) ? 1 : 2;
        const glm::dvec4 q =
            detail::exact_edge_intersection(plane, corners[std::size_t(e)], corners[std::size_t((e + 1) % 3)]);
        if (detail::all_finite(q)) p = q;
    } else if (planes != 0) {
        int along = 0;
        while (!(planes & (1u << along))) ++along;
        glm::dvec4 q;
        glm::dvec3 c;
        // The corner must lie on the edge (a, b), so inside the planes clipped
        // before this one: where the ends' distances to this plane are
        // rounding noise of the wrong sign (both ends on a line near w = 0,
        // say), the true corner lies beyond them.
        const auto inside_earlier = [&](const glm::dvec4& point) {
            const double size = std::max({std::abs(point.x), std::abs(point.y), std::abs(point.z), std::abs(point.w)});
            for (int j = 0; j < plane_index; ++j) {
                const ClipPlane& e = volume.planes[std::size_t(j)];
                const double scale =
                    std::abs(e.normal.x) + std::abs(e.normal.y) + std::abs(e.normal.z) + std::abs(e.normal.w);
                if (e.distance(point) < -1e-9 * scale * size) return false;
            }
            return true;
        };
        if (detail::exact_plane_intersection(volume.planes[std::size_t(along)], plane, corners, q, c) &&
            inside_earlier(q)) {
            p = q;
            // The attributes at the same barycentric coordinates, as u + c1 (v - u)
            // + c2 (w - u): exact where the three are equal (flat shading).
            const ClipVertex &u = in.input[0], &v = in.input[1], &w = in.input[2];
            const float c1 = float(c.y), c2 = float(c.z);
            ClipVertex& o = out.vertices[k];
            o.colour = u.colour + c1 * (v.colour - u.colour) + c2 * (w.colour - u.colour);
            o.eye_position =
                u.eye_position + c1 * (v.eye_position - u.eye_position) + c2 * (w.eye_position - u.eye_position);
            o.eye_normal = u.eye_normal + c1 * (v.eye_normal - u.eye_normal) + c2 * (w.eye_normal - u.eye_normal);
            for (std::size_t j = 0; j < o.varyings.size(); ++j)
                o.varyings[j] =
                    u.varyings[j] + c1 * (v.varyings[j] - u.varyings[j]) + c2 * (w.varyings[j] - u.varyings[j]);
        }
    }
    // Every point of the polygon has w >= min_clip_w once that plane has
    // clipped it (and before, if no vertex was below), so an intersection
    // has too.
    p.w = std::max(p.w, min_clip_w);
    switch (plane_index) {
        case 0: p.w = -plane.offset; break;  // w = min_clip_w
        case 1: p.z = -p.w; break;           // near: z = -w
        case 2: p.z = p.w; break;            // far: z = w
        case 3:
        case 4: p.x = -plane.normal.w / plane.normal.x * p.w; break;   // x = left w, x = right w
        default: p.y = -plane.normal.w / plane.normal.y * p.w; break;  // y = bottom w, y = top w
    }
    out.vertices[k].position = glm::vec4(p);
    out.positions[k] = p;
    out.source[k] = -1;
    out.on_edge[k] = edge;
    out.on_plane[k] = std::uint8_t(planes | (1u << plane_index));
}

// The winding of a triangle's projection (its part in front of the eye):
// the sign of det(h0, h1, h2) with h = (x, y, w), computed exactly (each
// product of three floats as two doubles). +1 counter-clockwise, -1
// clockwise, 0 seen edge-on. Its clipped polygon winds the same way;
// where snapping its vertices turned it round (a sliver thinner than the
// 1/256 pixel grid), the snapped polygon covers only what rounding gave it.
inline int projected_winding(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c) noexcept {
    detail::Expansion<16> d;
    const auto term = [&](float u, float v, float w, double sign) {
        d.add_product(sign * double(u) * double(v), double(w));
    };
    term(a.x, b.y, c.w, 1), term(a.x, b.w, c.y, -1), term(a.y, b.x, c.w, -1);
    term(a.y, b.w, c.x, 1), term(a.w, b.x, c.y, 1), term(a.w, b.y, c.x, -1);
    const double v = d.value();
    return v > 0.0 ? 1 : v < 0.0 ? -1 : 0;
}

// Sutherland-Hodgman: clips the polygon against one plane.
inline void clip_against(const ClipVolume& volume, int plane_index, ClipPolygon& poly) noexcept {
    const ClipPlane& plane = volume.planes[std::size_t(plane_index)];
    ClipPolygon out;
    out.input = poly.input;
    for (int i = 0; i < poly.count; ++i) {
        const int j = (i + 1) % poly.count;
        const double dc = plane.distance(poly.positions[std::size_t(i)]);
        const double dn = plane.distance(poly.positions[std::size_t(j)]);
        const bool cur_in = dc >= 0.0, next_in = dn >= 0.0;
        // The count checks only matter for polygons made non-convex by rounding.
        if (cur_in != next_in && out.count < max_clip_vertices) {
            if (cur_in)
                clip_intersection(plane, plane_index, poly, i, dc, j, dn, out, volume);
            else
                clip_intersection(plane, plane_index, poly, j, dn, i, dc, out, volume);
        }
        if (next_in && out.count < max_clip_vertices) {
            const std::size_t k = std::size_t(out.count++);
            out.vertices[k] = poly.vertices[std::size_t(j)];
            out.positions[k] = poly.positions[std::size_t(j)];
            out.source[k] = poly.source[std::size_t(j)];
            out.on_edge[k] = poly.on_edge[std::size_t(j)];
            out.on_plane[k] = poly.on_plane[std::size_t(j)];
        }
    }
    poly = out;
}

// Clips triangle (a, b, c) against the planes named in `planes_mask`
// (normally the union of its vertices' outcodes). The result is a convex
// polygon of 0 or 3..max_clip_vertices vertices, in the triangle's winding.
inline ClipPolygon clip_triangle(const ClipVolume& v, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                                 std::uint32_t planes_mask = clip_planes_mask) noexcept {
    ClipPolygon poly;
    const ClipVertex* in[3] = {&a, &b, &c};
    for (int i = 0; i < 3; ++i) {
        poly.vertices[std::size_t(i)] = *in[i];
        poly.positions[std::size_t(i)] = glm::dvec4(in[i]->position);
        poly.source[std::size_t(i)] = i;
        poly.on_edge[std::size_t(i)] = std::uint8_t((1u << i) | (1u << ((i + 2) % 3)));
        poly.on_plane[std::size_t(i)] = 0;
        poly.input[std::size_t(i)] = *in[i];
    }
    poly.count = 3;
    for (int i = 0; i < clip_plane_count && poly.count >= 3; ++i)
        if (planes_mask & (1u << i)) clip_against(v, i, poly);
    if (poly.count < 3) poly.count = 0;
    return poly;
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
