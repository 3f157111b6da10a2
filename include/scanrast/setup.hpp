#pragma once
// Triangle setup: perspective divide, viewport transform, snapping to 16.8
// fixed point, the integer edge functions with the fill rule as a bias,
// facing and zero-area culling.
//
// Fixed point: a window coordinate x becomes round_half_even((x - 0.5) 256),
// so pixel (px, py) has its centre at the integer point (256 px, 256 py)
// (llvmpipe snaps the same way). Edge functions are exact in 64 bits for
// every coordinate within the guard band.
//
// Fill rule: top-left in Direct3D's sense, applied in OpenGL's window
// coordinates (y up) as llvmpipe does: a pixel whose centre lies exactly on
// an edge belongs to the triangle if the edge is a left edge (the interior
// on its +x side) or a bottom edge (horizontal, the interior on its +y
// side), never for right or top edges. On a shared edge exactly one of the
// two triangles owns each pixel.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "clip.hpp"
#include "detail/numeric.hpp"
#include "framebuffer.hpp"
#include "vertex.hpp"

namespace scanrast {

inline constexpr int subpixel_bits = 8;
inline constexpr std::int64_t subpixel_one = std::int64_t(1) << subpixel_bits;

struct Viewport {
    int x = 0, y = 0;           // lower left corner, window coordinates
    int width = 0, height = 0;  // pixels
};

// A viewport's size must be 1 .. max_framebuffer_size and its corner within
// +-max_framebuffer_size; throws scanrast::error otherwise.
inline void validate(const Viewport& v) {
    validate_size(v.width, v.height, "viewport");
    if (std::abs(v.x) > max_framebuffer_size || std::abs(v.y) > max_framebuffer_size)
        throw error("viewport corner (" + std::to_string(v.x) + ", " + std::to_string(v.y) + ") is outside +-" +
                    std::to_string(max_framebuffer_size));
}

enum class CullMode { none, back, front };
enum class FrontFace { ccw, cw };

// Twice the signed area of the triangle (x0, y0), (x1, y1), (x2, y2): the
// edge function of the edge from vertex 0 to vertex 1 at vertex 2, > 0 when
// the triangle is counter-clockwise in window coordinates (y up). For any
// type with + - * (64-bit integers, int32 or double lanes); exact for
// snapped coordinates in 64 bits.
template <class T>
SCANRAST_RULE T signed_area2(const T& x0, const T& y0, const T& x1, const T& y1, const T& x2, const T& y2) noexcept {
    return (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
}

// Facing and culling from the winding (the sign of the snapped area):
// `ccw` where it is > 0, `cw` where it is < 0, as bool for one triangle or
// as bit masks for lanes of triangles. A triangle is front-facing when it
// winds as FrontFace says; CullMode::back removes the others,
// CullMode::front the front-facing ones. cull_keeps gives the triangles that
// are kept (a zero area is neither ccw nor cw: never kept).
template <class Mask> SCANRAST_RULE Mask front_facing(FrontFace front, Mask ccw, Mask cw) noexcept {
    return front == FrontFace::ccw ? ccw : cw;
}
template <class Mask> SCANRAST_RULE Mask cull_keeps(CullMode cull, FrontFace front, Mask ccw, Mask cw) noexcept {
    return cull == CullMode::back    ? front_facing(front, ccw, cw)
           : cull == CullMode::front ? front_facing(front, cw, ccw)
                                     : Mask(ccw | cw);
}

// A vertex after the perspective divide: NDC position and 1/w.
struct NdcVertex {
    glm::vec3 ndc{0.0f};
    float inv_w = 1.0f;
};

// The perspective divide of an input vertex, in float.
inline NdcVertex perspective_divide(const glm::vec4& clip) noexcept {
    return {glm::vec3(clip.x / clip.w, clip.y / clip.w, clip.z / clip.w), 1.0f / clip.w};
}
// The perspective divide of a vertex made by clipping, from its double position.
inline NdcVertex perspective_divide(const glm::dvec4& clip) noexcept {
    return {glm::vec3(clip.x / clip.w, clip.y / clip.w, clip.z / clip.w), float(1.0 / clip.w)};
}

// The perspective divide of vertex k of a clipped polygon: an input vertex
// exactly as in a triangle that needed no clipping, a vertex made by
// clipping from its double position.
inline NdcVertex perspective_divide(const ClipPolygon& poly, int k) noexcept {
    const std::size_t i = std::size_t(k);
    return poly.source[i] >= 0 ? perspective_divide(poly.vertices[i].position) : perspective_divide(poly.positions[i]);
}

// The viewport transform and snap of one NDC coordinate to 16.8 fixed point
// relative to pixel centres: round_half_even(((ndc + 1) size / 2 + origin - 0.5) 256).
// The product of a float and an integer below 2^22 is exact in double, so the
// result is the same with or without fused multiply-add.
inline std::int64_t snap_to_fixed(float ndc, int origin, int size) noexcept {
    const double scale = double(size) * double(subpixel_one / 2);
    const double offset = scale + double(origin) * double(subpixel_one) - double(subpixel_one / 2);
    return std::int64_t(std::nearbyint(double(ndc) * scale + offset));
}

// snap_to_fixed for a vertex of any NDC value: within the guard band (where
// clipping keeps every vertex) it is snap_to_fixed itself; the clamp, one
// pixel beyond the band, only catches what rounding left just outside, and
// keeps the fixed-point edge functions from overflowing whatever comes in.
inline std::int64_t snap_to_fixed_clamped(float ndc, int origin, int size) noexcept {
    const auto limit = std::int64_t((guard_band_extent + 1.0) * double(subpixel_one));
    return std::clamp<std::int64_t>(snap_to_fixed(std::clamp(ndc, -1e9f, 1e9f), origin, size), -limit, limit);
}

// How to draw a clipped polygon as a fan of triangles (apex, apex + i,
// apex + i + 1), from its snapped vertices: bit i - 1 of `keep` set for
// piece i. A clipped polygon is convex, but snapping to 1/256 pixel can
// make a thin one slightly non-convex; a fan from a vertex it is not
// star-shaped from then has pieces of the opposite winding, which overlap
// the others (their pixels would be drawn twice, or a neighbour's drawn).
// So the apex is the first vertex from which every piece winds as the
// whole polygon does (for a convex polygon, vertex 0; for one reflex
// vertex, that vertex). Where there is none the polygon is `folded`: it is
// drawn by winding number instead (FoldedPolygon). Zero-area pieces cover
// nothing and are left out.
struct Fan {
    int apex = 0;
    std::uint32_t keep = 0;
    int winding = 0;      // the polygon's: +1 counter-clockwise, -1 clockwise, 0 no area
    bool folded = false;  // no apex works: see FoldedPolygon (raster.hpp)
};
inline Fan fan_pieces(const std::int64_t* x, const std::int64_t* y, int count) noexcept {
    std::int64_t total = 0;  // twice the signed area (shoelace)
    for (int k = 0; k < count; ++k) {
        const int j = (k + 1) % count;
        total += x[k] * y[j] - x[j] * y[k];
    }
    Fan best;
    if (total == 0 || count < 3) return best;
    best.winding = total > 0 ? 1 : -1;
    best.folded = true;
    int fewest = count;
    for (int apex = 0; apex < count; ++apex) {
        Fan f{apex, 0, best.winding, true};
        int opposite = 0;
        for (int i = 1; i + 1 < count; ++i) {
            const int p = (apex + i) % count, q = (apex + i + 1) % count;
            const std::int64_t area = signed_area2(x[apex], y[apex], x[p], y[p], x[q], y[q]);
            if (area != 0 && (area > 0) == (total > 0)) f.keep |= 1u << (i - 1);
            opposite += area != 0 && (area > 0) != (total > 0);
        }
        if (opposite == 0) return {apex, f.keep, best.winding, false};
        if (opposite < fewest) fewest = opposite, best = f;
    }
    return best;
}

// Window depth from NDC z: z_ndc 0.5 + 0.5, clamped to [0, 1].
inline float window_depth(float z_ndc) noexcept { return std::clamp(z_ndc * 0.5f + 0.5f, 0.0f, 1.0f); }

// The fill rule as a bias for the edge function of the directed edge with
// direction (dx, dy): 0 if the edge owns the pixel centres on it, else -1,
// so that a pixel is inside when E + bias >= 0. Top-left with y up: a left
// edge (the interior, E > 0, towards +x: dE/dx = -dy > 0) or a bottom edge
// (horizontal, the interior towards +y: dx > 0) owns them. For scalar
// integers and int32 lanes.
template <class T> SCANRAST_RULE T fill_rule_bias(const T& dx, const T& dy) noexcept {
    using O = detail::IntOps<T>;
    const T zero = O::splat(0), minus_one = O::splat(-1);
    const auto left = O::ge(minus_one, dy);                                                          // dy < 0
    const auto bottom = O::both(O::both(O::ge(dy, zero), O::ge(zero, dy)), O::ge(dx, O::splat(1)));  // dy == 0 < dx
    return O::select(O::either(left, bottom), zero, minus_one);
}

// The edge function of the directed edge from a to b, in fixed point:
// E(p) = (b.x - a.x)(p.y - a.y) - (b.y - a.y)(p.x - a.x), positive on the
// left of the edge (the interior of a counter-clockwise triangle).
// As a function of pixel indices: E(px, py) = a px + b py + c.
struct EdgeFunction {
    std::int64_t a = 0, b = 0, c = 0;
    // 0 if the edge owns pixel centres on it (left or bottom edge), else -1:
    // a pixel is inside when E + bias >= 0.
    std::int64_t bias = 0;

    std::int64_t operator()(std::int64_t px, std::int64_t py) const noexcept { return a * px + b * py + c; }
    bool inside(std::int64_t px, std::int64_t py) const noexcept { return (*this)(px, py) + bias >= 0; }
};

inline EdgeFunction edge_function(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by) noexcept {
    const std::int64_t dx = bx - ax, dy = by - ay;
    EdgeFunction e;
    e.a = -dy * subpixel_one;
    e.b = dx * subpixel_one;
    e.c = dy * ax - dx * ay;
    e.bias = fill_rule_bias(dx, dy);
    return e;
}

// Pixel rectangle [x0, x1) x [y0, y1) in window coordinates.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const noexcept { return x0 >= x1 || y0 >= y1; }
};

inline PixelRect intersect(const PixelRect& a, const PixelRect& b) noexcept {
    return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
}

// The pixel box of a snapped triangle: the pixels whose centres lie within
// [min, max] of its vertices' coordinates (1/256 pixel, pixel centres at
// multiples of 256), from (min + 255) >> 8 to (max >> 8) + 1 exclusive
// (v >> 8 is floor(v / 256)). For scalar integers and int32 lanes.
template <class T> SCANRAST_RULE T first_pixel(const T& min) noexcept {
    using O = detail::IntOps<T>;
    return O::template shr<subpixel_bits>(min + O::splat(std::int32_t(subpixel_one - 1)));
}
template <class T> SCANRAST_RULE T end_pixel(const T& max) noexcept {
    using O = detail::IntOps<T>;
    return O::template shr<subpixel_bits>(max) + O::splat(1);
}
template <class T> struct PixelBounds {
    T x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
};
template <class T>
SCANRAST_RULE PixelBounds<T> pixel_bounds(const T& xa, const T& ya, const T& xb, const T& yb, const T& xc,
                                          const T& yc) noexcept {
    using O = detail::IntOps<T>;
    return {first_pixel(O::min(xa, O::min(xb, xc))), first_pixel(O::min(ya, O::min(yb, yc))),
            end_pixel(O::max(xa, O::max(xb, xc))), end_pixel(O::max(ya, O::max(yb, yc)))};
}

// A triangle ready for the rasterizer: counter-clockwise in window
// coordinates, edges[i] the edge opposite vertex i, so the barycentric
// coordinate of vertex i at a pixel is edges[i](px, py) / area.
struct TriangleSetup {
    std::array<std::int64_t, 3> x{}, y{};  // 16.8 fixed, relative to pixel centres
    std::array<EdgeFunction, 3> edges{};
    std::int64_t area = 0;                 // E0 + E1 + E2 (twice the area, in 1/65536 pixel^2), > 0
    std::array<float, 3> depth{};          // window depth
    std::array<float, 3> inv_w{};          // 1 / w_clip
    std::array<ClipVertex, 3> vertices{};  // the attributes
    PixelRect bounds;                      // pixels that may be covered, clipped to the scissor
    bool front_facing = true;
};

enum class SetupStatus { visible, culled, degenerate };

struct SetupInput {
    NdcVertex ndc;
    const ClipVertex* vertex;
};

// A clipped polygon projected and snapped as setup does it, and how it is to
// be drawn; both paths take it from here, so they draw the same pieces.
struct SnappedPolygon {
    std::array<SetupInput, max_clip_vertices> in;  // point into the polygon's vertices
    std::int64_t x[max_clip_vertices], y[max_clip_vertices];
    Fan fan;  // nothing to draw (keep 0, not folded) where the polygon is degenerate
};
inline SnappedPolygon snap_polygon(const ClipPolygon& poly, const Viewport& viewport) noexcept {
    SnappedPolygon s;
    bool finite = true;
    for (int k = 0; k < poly.count; ++k) {
        const std::size_t i = std::size_t(k);
        s.in[i] = {perspective_divide(poly, k), &poly.vertices[i]};
        finite = finite && detail::all_finite(s.in[i].ndc.ndc) && std::isfinite(s.in[i].ndc.inv_w);
        s.x[i] = finite ? snap_to_fixed_clamped(s.in[i].ndc.ndc.x, viewport.x, viewport.width) : 0;
        s.y[i] = finite ? snap_to_fixed_clamped(s.in[i].ndc.ndc.y, viewport.y, viewport.height) : 0;
    }
    // Clipping keeps every vertex finite; were one not, the polygon is degenerate. A polygon whose
    // snapped winding is not its projection's was turned round by snapping: degenerate too.
    if (finite) s.fan = fan_pieces(s.x, s.y, poly.count);
    if (s.fan.winding != projected_winding(poly.input[0].position, poly.input[1].position, poly.input[2].position))
        s.fan = Fan{};
    return s;
}

// Draws the fan of a clipped polygon of `count` vertices that is not folded:
// piece(a, b, c) for each kept piece (apex, apex + k, apex + k + 1; vertex
// indices into the polygon) returns that piece's SetupStatus. The polygon
// is visible if any piece is, else culled if any piece is, else degenerate.
template <class Piece> SetupStatus draw_fan(const Fan& fan, int count, Piece&& piece) {
    bool any_visible = false, any_culled = false;
    for (int k = 1; k + 1 < count; ++k) {
        if (!(fan.keep & (1u << (k - 1)))) continue;
        const auto at = [&](int i) { return (fan.apex + i) % count; };
        const SetupStatus s = piece(at(0), at(k), at(k + 1));
        any_visible |= s == SetupStatus::visible;
        any_culled |= s == SetupStatus::culled;
    }
    return any_visible ? SetupStatus::visible : any_culled ? SetupStatus::culled : SetupStatus::degenerate;
}

// Sets up one triangle. `scissor` is the pixel rectangle that may be
// written (the viewport within the framebuffer). NDC x and y must lie
// within the guard band (clipping sees to that); values beyond it are
// clamped to it, NaN is reported as degenerate.
inline SetupStatus setup_triangle(const SetupInput& v0, const SetupInput& v1, const SetupInput& v2,
                                  const Viewport& viewport, const PixelRect& scissor, CullMode cull, FrontFace front,
                                  TriangleSetup& out) noexcept {
    const SetupInput* in[3] = {&v0, &v1, &v2};
    for (int i = 0; i < 3; ++i) {
        const glm::vec3 n = in[i]->ndc.ndc;
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z) || !std::isfinite(in[i]->ndc.inv_w))
            return SetupStatus::degenerate;
        out.x[std::size_t(i)] = snap_to_fixed_clamped(n.x, viewport.x, viewport.width);
        out.y[std::size_t(i)] = snap_to_fixed_clamped(n.y, viewport.y, viewport.height);
        out.depth[std::size_t(i)] = window_depth(n.z);
        out.inv_w[std::size_t(i)] = in[i]->ndc.inv_w;
        out.vertices[std::size_t(i)] = *in[i]->vertex;
    }
    // Twice the signed area; > 0 is counter-clockwise in window coordinates (y up).
    std::int64_t area = signed_area2(out.x[0], out.y[0], out.x[1], out.y[1], out.x[2], out.y[2]);
    if (area == 0) return SetupStatus::degenerate;
    const bool ccw = area > 0;
    out.front_facing = front_facing(front, ccw, !ccw);
    if (!cull_keeps(cull, front, ccw, !ccw)) return SetupStatus::culled;
    if (!ccw) {  // make it counter-clockwise, keeping each vertex's attributes
        std::swap(out.x[1], out.x[2]);
        std::swap(out.y[1], out.y[2]);
        std::swap(out.depth[1], out.depth[2]);
        std::swap(out.inv_w[1], out.inv_w[2]);
        std::swap(out.vertices[1], out.vertices[2]);
        area = -area;
    }
    out.area = area;
    for (int i = 0; i < 3; ++i) {
        const std::size_t a = std::size_t((i + 1) % 3), b = std::size_t((i + 2) % 3);
        out.edges[std::size_t(i)] = edge_function(out.x[a], out.y[a], out.x[b], out.y[b]);
    }
    const PixelBounds<std::int64_t> box = pixel_bounds(out.x[0], out.y[0], out.x[1], out.y[1], out.x[2], out.y[2]);
    out.bounds = intersect({int(box.x0), int(box.y0), int(box.x1), int(box.y1)}, scissor);
    return SetupStatus::visible;
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
