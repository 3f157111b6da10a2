// The fast path's rasterizers in one pass's lanes: one set-up triangle into
// the rows of one band. Coverage is the reference's, from the same exact
// integer edge functions: tiny triangles (unlit: most of a dense mesh)
// test the pixels of up to 2 x 2 tiles of lanes straight from their packed
// vertices, small ones every pixel of their bounding box row by row in
// int32 lanes (exact: their edge values stay below 2^31); large ones solve
// each row's span exactly (as row_span) and walk it in lanes, with masks
// only at the span ends. Attributes come from barycentrics in float lanes.
// No include guard: compiled once per pass (see fast/foreach_pass.hpp).
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS {
// The rasterizers are compiled for the common depth functions (less,
// lequal) and once more for the others, which compare by the state's
// function at run time: each instance is a large function, compiled once
// per SIMD pass, and the other five are rare.
inline constexpr DepthFunc depth_func_of_state = static_cast<DepthFunc>(-1);

template <DepthFunc Func> SCANRAST_LANE_INLINE simd::M depth_pass(simd::F incoming, simd::F stored, DepthFunc state) {
    using simd::M;
    if constexpr (Func == depth_func_of_state) {
        switch (state) {
            case DepthFunc::never: return depth_pass<DepthFunc::never>(incoming, stored, state);
            case DepthFunc::less: return depth_pass<DepthFunc::less>(incoming, stored, state);
            case DepthFunc::equal: return depth_pass<DepthFunc::equal>(incoming, stored, state);
            case DepthFunc::lequal: return depth_pass<DepthFunc::lequal>(incoming, stored, state);
            case DepthFunc::greater: return depth_pass<DepthFunc::greater>(incoming, stored, state);
            case DepthFunc::notequal: return depth_pass<DepthFunc::notequal>(incoming, stored, state);
            case DepthFunc::gequal: return depth_pass<DepthFunc::gequal>(incoming, stored, state);
            case DepthFunc::always: break;
        }
        return depth_pass<DepthFunc::always>(incoming, stored, state);
    } else if constexpr (Func == DepthFunc::less)
        return incoming < stored;
    else if constexpr (Func == DepthFunc::lequal)
        return incoming <= stored;
    else if constexpr (Func == DepthFunc::equal)
        return incoming == stored;
    else if constexpr (Func == DepthFunc::greater)
        return incoming > stored;
    else if constexpr (Func == DepthFunc::gequal)
        return incoming >= stored;
    else if constexpr (Func == DepthFunc::notequal)
        return incoming != stored;
    else if constexpr (Func == DepthFunc::never)
        return incoming != incoming & (incoming == incoming);
    else
        return incoming == incoming | (incoming != incoming);
}

// An attribute as a plane over the barycentrics l1, l2 (of vertices 1 and
// 2): a = a0 + l1 (a1 - a0) + l2 (a2 - a0). For float, double or float lanes.
template <class T> struct Plane { T base, d1, d2; };
// Inlined as the span loops' helpers are (SCANRAST_LANE_INLINE): a call
// would return the planes through memory, per tile of a tiny triangle.
template <class T> SCANRAST_LANE_INLINE constexpr Plane<T> plane_of(T a0, T a1, T a2) noexcept {
    return {a0, a1 - a0, a2 - a0};
}
// The plane of a x q: perspective-correct interpolation interpolates each
// attribute times q (q = 1/w) and q itself, and divides.
template <class T> SCANRAST_LANE_INLINE constexpr Plane<T> numerator_plane(const T (&a)[3], const T (&q)[3]) noexcept {
    return plane_of(a[0] * q[0], a[1] * q[1], a[2] * q[2]);
}

// The planes every fast rasterizer interpolates: window depth z, q, and the
// colour's: numerator planes when `perspective` (a pixel's colour is then
// its numerators over its q), else the colour's own planes (q unused).
template <class T> struct ColourPlanes { Plane<T> z, q, r, g, b; };
template <class T>
SCANRAST_LANE_INLINE constexpr ColourPlanes<T> colour_planes(const T (&z)[3], const T (&q)[3], const T (&r)[3],
                                                             const T (&g)[3], const T (&b)[3],
                                                             bool perspective) noexcept {
    if (perspective)
        return {plane_of(z[0], z[1], z[2]), plane_of(q[0], q[1], q[2]), numerator_plane(r, q), numerator_plane(g, q),
                numerator_plane(b, q)};
    return {plane_of(z[0], z[1], z[2]), plane_of(q[0], q[1], q[2]), plane_of(r[0], r[1], r[2]),
            plane_of(g[0], g[1], g[2]), plane_of(b[0], b[1], b[2])};
}

// A plane at the barycentrics of lanes, and a triangle's plane in every lane.
SCANRAST_LANE_INLINE simd::F plane_at(const Plane<simd::F>& p, simd::F l1, simd::F l2) {
    return simd::fmadd(l2, p.d2, simd::fmadd(l1, p.d1, p.base));
}
SCANRAST_LANE_INLINE Plane<simd::F> broadcast(const Plane<float>& p) {
    return {simd::F::set1(p.base), simd::F::set1(p.d1), simd::F::set1(p.d2)};
}

// Per-triangle constants of the span loop, broadcast to lanes: the planes
// of z, q (1/w, or 1 for screen-linear interpolation) and colour; lit per
// pixel, where its fragments are recorded and as which triangle.
inline constexpr int plane_count = 5;

struct LanePlanes {
    Plane<simd::F> plane[plane_count];
    simd::F flat[3];
    bool perspective, flat_shaded;
    DeferredPixels* deferred;  // per-pixel shading: where fragments are recorded, else null
    std::int32_t id;           // the triangle's index in deferred->triangles

    SCANRAST_LANE_INLINE LanePlanes(const FastTriangle& t, const RasterState& s, const float provoking[3],
                                    DeferredPixels* deferred_pixels = nullptr, std::int32_t deferred_id = -1)
        : perspective(s.interpolation == Interpolation::perspective),
          flat_shaded(s.shading == Shading::flat),
          deferred(deferred_pixels),
          id(deferred_id) {
        float q[3];
        SCANRAST_UNROLL
        for (int i = 0; i < 3; ++i) q[i] = perspective ? t.inv_w[i] : 1.0f;
        const ColourPlanes<float> c = colour_planes(t.z, q, t.r, t.g, t.b, perspective);
        plane[0] = broadcast(c.z), plane[1] = broadcast(c.q);
        SCANRAST_UNROLL
        for (int k = 0; k < 3; ++k) flat[k] = simd::F::set1(provoking[k]);
        if (!flat_shaded && !deferred) plane[2] = broadcast(c.r), plane[3] = broadcast(c.g), plane[4] = broadcast(c.b);
    }
};

// Colour lanes in [0, 1] as RGBA8 pixels (8-bit colour: round(c * 255));
// the pack saturates, so no clamp to [0, 1] first.
SCANRAST_LANE_INLINE simd::I rgba8_lanes(simd::F r, simd::F g, simd::F b) {
    const simd::F k = simd::F::set1(255.0f);
    return simd::pack_rgba8(simd::round_to_int(r * k), simd::round_to_int(g * k), simd::round_to_int(b * k));
}

// The colour of lanes at barycentrics l1, l2, packed to RGBA8 (not lit
// per pixel: see record_lanes).
SCANRAST_LANE_INLINE simd::I colour_lanes(const LanePlanes& p, simd::F l1, simd::F l2) {
    using simd::F;
    using simd::I;
    const auto attr = [&](int a) { return plane_at(p.plane[a], l1, l2); };
    F r, g, b;
    if (p.flat_shaded) {
        r = p.flat[0], g = p.flat[1], b = p.flat[2];
    } else {
        r = attr(2), g = attr(3), b = attr(4);
        if (p.perspective) {
            const F inv_q = simd::rcp(attr(1));
            r = r * inv_q, g = g * inv_q, b = b * inv_q;
        }
    }
    return rgba8_lanes(r, g, b);
}

// Visibility first: triangle `id` is what the pixels `pass` of the ids
// from `at` show now (DeferredPixels' padded rows: a whole vector fits).
SCANRAST_LANE_INLINE void store_ids(std::int32_t* at, std::int32_t id, simd::M pass) {
    using simd::I;
    const I mine = I::set1(id);
    (pass.all() ? mine : simd::as_int(simd::select(pass, simd::as_float(mine), simd::as_float(I::load(at))))).store(at);
}

// Visibility first, second half, the visiting shared by per-pixel Phong
// (shade_deferred) and programs (shade_visible): for each vector of `d`'s
// rows that shows a pixel (from pixel x of window row py), first
// `triangle(py, x, t, mine, first)` for each triangle t it shows (lowest
// lane first; `mine` its lanes), then `vector(py, x, pixels)`. Then the
// rows are emptied.
template <class Each, class Vector>
inline void visit_deferred(DeferredPixels& d, const BandTarget& bt, Each&& triangle, Vector&& vector) {
    using simd::I;
    using simd::M;
    constexpr int N = simd::width;
    for (int row = 0; row < bt.clip.y1 - bt.clip.y0; ++row) {
        const std::size_t r = std::size_t(row);
        if (d.lo[r] >= d.hi[r]) continue;
        const int py = bt.clip.y0 + row;
        std::int32_t* ids = d.row_ids(row);
        const int x0 = d.lo[r] / N * N, x1 = d.hi[r];
        for (int x = x0; x < x1; x += N) {
            const I id = I::load(ids + x);
            const M pixels = id >= I::set1(0);
            if (!pixels.any()) continue;
            // The lanes left as a mask, not as bits in an integer: GCC 12 at
            // -O1 may store such bits as 16 and reload them as 32 (kmovw).
            M left = pixels;
            for (bool first = true; left.any(); first = false) {
                // The lowest lane's triangle, read from memory (no store to forward).
                const std::int32_t t = ids[x + std::countr_zero(left.bits())];
                const M mine = (id >= I::set1(t)) & (I::set1(t) >= id);
                left = left & ~mine;
                triangle(py, x, t, mine, first);
            }
            vector(py, x, pixels);
        }
        std::fill(ids + x0, ids + x1, -1);
        d.lo[r] = int(d.stride), d.hi[r] = 0;
    }
}

// Per-pixel Phong, first half: the triangle p.id is what the pixels `pass`
// from x of window row `py` show (see DeferredPixels); shade_deferred
// (band.hpp) lights them.
SCANRAST_LANE_INLINE void record_lanes(const LanePlanes& p, const BandTarget& bt, int x, int py, simd::M pass) {
    store_ids(p.deferred->row_ids(py - bt.clip.y0) + x, p.id, pass);
}

SCANRAST_LANE_INLINE simd::F depth_lanes(const LanePlanes& p, simd::F l1, simd::F l2) {
    return simd::clamp01(plane_at(p.plane[0], l1, l2));
}

// A tiny triangle's box is covered by at most 2 x 2 vectors of
// tile_width x tile_height pixels (rasterize_tiny).
inline constexpr int tile_width = 4;
inline constexpr int tile_height = simd::width / tile_width;  // 4 with AVX-512, 2 with AVX2

// Edge functions of triangles in lanes, one counter-clockwise triangle per
// lane (vertices x[k], y[k] in 1/256 pixel), as edge_function defines them:
// edge i from vertex i + 1 to i + 2, its value at (ox, oy), the fill rule's
// bias (0 for a left or bottom edge, else -1: inside is E + bias >= 0) and
// its steps per pixel. Exact in 32 bits for boxes of a few pixels.
struct LaneEdges {
    simd::I at[3], bias[3], step_x[3], step_y[3];
};

SCANRAST_LANE_INLINE LaneEdges lane_edges(const simd::I (&x)[3], const simd::I (&y)[3], simd::I ox, simd::I oy) {
    using simd::I;
    const I zero = I::set1(0);
    LaneEdges e;
    SCANRAST_UNROLL
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        const I dx = x[b] - x[a], dy = y[b] - y[a];
        e.at[i] = dx * (oy - y[a]) - dy * (ox - x[a]);
        e.bias[i] = fill_rule_bias(dx, dy);
        e.step_x[i] = zero - dy.shl<subpixel_bits>();
        e.step_y[i] = dx.shl<subpixel_bits>();
    }
    return e;
}

// Which of the 4 x 4 pixels from each lane's (ox, oy) of lane_edges its
// triangle covers: bit 4 py + px is pixel (ox + px, oy + py), counted only
// within the lane's w x h pixels and in `lanes`.
SCANRAST_LANE_INLINE simd::I tile_coverage(const LaneEdges& e, simd::I w, simd::I h, simd::M lanes) {
    using simd::I;
    using simd::M;
    const I zero = I::set1(0);
    I masks = zero, row[3];
    SCANRAST_UNROLL
    for (int i = 0; i < 3; ++i) row[i] = e.at[i] + e.bias[i];
    SCANRAST_UNROLL
    for (int py = 0; py < 4; ++py) {
        const M rows = lanes & (h >= I::set1(py + 1));
        I e0 = row[0], e1 = row[1], e2 = row[2];
        SCANRAST_UNROLL
        for (int px = 0; px < 4; ++px) {
            const M cover = rows & (w >= I::set1(px + 1)) & ((e0 | e1 | e2) >= zero);
            masks = masks | simd::as_int(
                                simd::select(cover, simd::as_float(I::set1(1 << (4 * py + px))), simd::as_float(zero)));
            e0 = e0 + e.step_x[0], e1 = e1 + e.step_x[1], e2 = e2 + e.step_x[2];
        }
        SCANRAST_UNROLL
        for (int i = 0; i < 3; ++i) row[i] = row[i] + e.step_y[i];
    }
    return masks;
}

// Masked moves of a lane vector of a row. `whole`: every lane lies in the
// row (any vector that ends within it), so with AVX2 the vector is read and
// written whole, a masked store becoming a blend with what is there and a
// plain store:
// AVX2's masked stores (vmaskmov) take tens of cycles on AMD's cores (fill
// ran 2.3x faster). AVX-512's masked stores are as fast as plain ones; SSE2's
// (fast/lanes.hpp) already store a whole vector whole, and gained nothing.
inline constexpr bool blend_whole_vectors = simd::width == 8;

SCANRAST_LANE_INLINE simd::F load_lanes(const float* p, simd::M m, bool whole) {
    return whole ? simd::F::load(p) : simd::F::load(p, m);
}
// `there`: what p holds (load_lanes), where whole.
SCANRAST_LANE_INLINE void store_lanes(float* p, simd::F v, simd::M m, bool whole, simd::F there) {
    if (whole)
        simd::select(m, v, there).store(p);
    else
        v.store(p, m);
}
SCANRAST_LANE_INLINE void store_lanes(std::uint32_t* p, simd::I v, simd::M m, bool whole) {
    if (!whole) return v.store(p, m);
    auto* q = reinterpret_cast<std::int32_t*>(p);
    (m.all() ? v : simd::as_int(simd::select(m, simd::as_float(v), simd::as_float(simd::I::load(q))))).store(q);
}

// Shades the lanes whose first pixel is x of window row py, side by side,
// given coverage `cover` and barycentrics l1, l2 (lit per pixel: records
// them, see record_lanes).
template <DepthFunc Func>
SCANRAST_LANE_INLINE void shade_lanes(const BandTarget& bt, const LanePlanes& p, const RasterState& s, int x, int py,
                                      simd::M cover, simd::F l1, simd::F l2, ShadeCounts& counts) {
    using simd::F;
    using simd::M;
    const int row = memory_row(bt.height, py);
    const std::size_t at = std::size_t(row) * std::size_t(bt.width) + std::size_t(x);
    const F z = depth_lanes(p, l1, l2);
    counts.fragments += unsigned(std::popcount(cover.bits()));
    // Whole where the vector lies within the row, covered or not: the
    // pixels it does not cover are this band's, rewritten as they are.
    const bool whole = blend_whole_vectors && x + simd::width <= bt.width;
    M pass = cover;
    if (s.depth_test) {
        const F stored = load_lanes(bt.depth + at, cover, whole);
        pass = pass & depth_pass<Func>(z, stored, s.depth_func);
        if (!pass.any()) return;
        if (s.depth_write) store_lanes(bt.depth + at, z, pass, whole, stored);
    }
    counts.passed += unsigned(std::popcount(pass.bits()));
    if (p.deferred)
        record_lanes(p, bt, x, py, pass);
    else
        store_lanes(bt.colour + at, colour_lanes(p, l1, l2), pass, whole);
}

// One tile of rasterize_tiny: pixels x.. x + tile_width - 1 of rows y..
// y + tile_height - 1 (w, h of them in the box), edge values e.
template <DepthFunc Func>
SCANRAST_LANE_INLINE void tiny_tile(const PackedVertex& v0, const PackedVertex& v1, const PackedVertex& v2,
                                    const RasterState& s, const float provoking[3], const BandTarget& bt, int x, int y,
                                    int w, int h, const simd::I (&e)[3], const simd::I (&threshold)[3],
                                    ShadeCounts& counts) {
    using simd::F;
    using simd::I;
    using simd::M;
    const I lx = I::ramp() & I::set1(tile_width - 1), ly = I::ramp().shr<2>();
    const M cover = (I::set1(w - 1) >= lx) & (I::set1(h - 1) >= ly) & (e[0] >= threshold[0]) & (e[1] >= threshold[1]) &
                    (e[2] >= threshold[2]);
    if (!cover.any()) return;
    // The barycentrics and planes as LanePlanes and colour_lanes have them.
    const std::int64_t area = signed_area2<std::int64_t>(v0.x, v0.y, v1.x, v1.y, v2.x, v2.y);
    const F inv_area = F::set1(float(1.0 / double(area)));
    const F l1 = simd::to_float(e[1]) * inv_area, l2 = simd::to_float(e[2]) * inv_area;
    const std::size_t at = std::size_t(memory_row(bt.height, y)) * std::size_t(bt.width) + std::size_t(x);
    const std::ptrdiff_t up = -std::ptrdiff_t(bt.width);  // window row y + 1 is the memory row before
    const F z = simd::clamp01(plane_at(broadcast(plane_of(v0.z, v1.z, v2.z)), l1, l2));
    counts.fragments += unsigned(std::popcount(cover.bits()));
    M pass = cover;
    if (s.depth_test) {
        pass = pass & depth_pass<Func>(z, F::load_rows(bt.depth + at, up, cover), s.depth_func);
        if (!pass.any()) return;
        if (s.depth_write) z.store_rows(bt.depth + at, up, pass);
    }
    counts.passed += unsigned(std::popcount(pass.bits()));
    F r, g, b;
    if (s.shading == Shading::flat) {
        r = F::set1(provoking[0]), g = F::set1(provoking[1]), b = F::set1(provoking[2]);
    } else {
        float c[3][3];
        colour_of(v0, c[0]), colour_of(v1, c[1]), colour_of(v2, c[2]);
        const float z3[3] = {v0.z, v1.z, v2.z}, q[3] = {v0.inv_w, v1.inv_w, v2.inv_w};
        const float r3[3] = {c[0][0], c[1][0], c[2][0]}, g3[3] = {c[0][1], c[1][1], c[2][1]},
                    b3[3] = {c[0][2], c[1][2], c[2][2]};
        const bool perspective = s.interpolation == Interpolation::perspective;
        const ColourPlanes<float> p = colour_planes(z3, q, r3, g3, b3, perspective);
        r = plane_at(broadcast(p.r), l1, l2), g = plane_at(broadcast(p.g), l1, l2);
        b = plane_at(broadcast(p.b), l1, l2);
        if (perspective) {
            const F inv_q = simd::rcp(plane_at(broadcast(p.q), l1, l2));
            r = r * inv_q, g = g * inv_q, b = b * inv_q;
        }
    }
    rgba8_lanes(r, g, b).store_rows(bt.colour + at, up, pass);
}

// A tiny triangle, its box in this band at most 2 x 2 tiles, straight from
// its packed vertices (counter-clockwise) in 32-bit lanes: the most common
// case by far in dense meshes, so nothing is set up that a few tiles do not
// use. Lane i of a tile is pixel (x + i % tile_width, y + i / tile_width),
// each row of the tile tile_width pixels side by side in memory (moved by
// load_rows and store_rows). Computes what the general path computes for
// the same pixels (the same edge values, barycentrics and planes), bit for
// bit. Returns false, having drawn nothing, when the triangle is larger:
// the caller takes the general path.
template <DepthFunc Func>
SCANRAST_LANE_INLINE bool rasterize_tiny(const PackedVertex& v0, const PackedVertex& v1, const PackedVertex& v2,
                                         const RasterState& s, const float provoking[3], const BandTarget& bt,
                                         ShadeCounts& counts) {
    if constexpr (tile_height < 2) {
        return false;
    } else {
        using simd::I;
        const std::int32_t xmin = std::min(v0.x, std::min(v1.x, v2.x)), xmax = std::max(v0.x, std::max(v1.x, v2.x));
        const std::int32_t ymin = std::min(v0.y, std::min(v1.y, v2.y)), ymax = std::max(v0.y, std::max(v1.y, v2.y));
        // Snapped coordinates within the guard band are below 2^24: no difference overflows.
        if (xmax - xmin > small_triangle_extent || ymax - ymin > small_triangle_extent) return false;
        const int x0 = std::max(first_pixel(xmin), bt.clip.x0), y0 = std::max(first_pixel(ymin), bt.clip.y0);
        const int w = std::min(end_pixel(xmax), bt.clip.x1) - x0, h = std::min(end_pixel(ymax), bt.clip.y1) - y0;
        if (w > 2 * tile_width || h > 2 * tile_height) return false;
        if (w <= 0 || h <= 0) return true;  // no pixel centre of this band
        // Edge function i, from vertex i + 1 to i + 2, at the first tile's
        // pixels. The box's first pixel lies within the vertices' extent (at
        // most 64 pixels) and the tiles at most 7 pixels beyond it, so every
        // edge value there is below 2^29 in magnitude.
        const PackedVertex* v[3] = {&v0, &v1, &v2};
        static_assert(tile_width == 4);
        const I lx = I::ramp() & I::set1(tile_width - 1), ly = I::ramp().shr<2>();
        I e[3], threshold[3];
        std::int32_t step_x[3], step_y[3];
        SCANRAST_UNROLL
        for (int i = 0; i < 3; ++i) {
            const PackedVertex &a = *v[(i + 1) % 3], &b = *v[(i + 2) % 3];
            const EdgeFunction f = edge_function(a.x, a.y, b.x, b.y);
            step_x[i] = std::int32_t(f.a), step_y[i] = std::int32_t(f.b);
            e[i] = I::set1(std::int32_t(f(x0, y0))) + I::set1(step_x[i]) * lx + I::set1(step_y[i]) * ly;
            threshold[i] = I::set1(std::int32_t(-f.bias));  // inside: E + bias >= 0
        }
        if (w <= tile_width && h <= tile_height) {  // one tile: most tiny triangles
            tiny_tile<Func>(v0, v1, v2, s, provoking, bt, x0, y0, w, h, e, threshold, counts);
            return true;
        }
        for (int ty = 0; ty < h; ty += tile_height)
            for (int tx = 0; tx < w; tx += tile_width) {
                I te[3];
                SCANRAST_UNROLL
                for (int i = 0; i < 3; ++i) te[i] = e[i] + I::set1(step_x[i] * tx + step_y[i] * ty);
                tiny_tile<Func>(v0, v1, v2, s, provoking, bt, x0 + tx, y0 + ty, w - tx, h - ty, te, threshold, counts);
            }
        return true;
    }
}

// The edges and box of a large triangle as for_each_span takes them.
inline TriangleSetup span_setup(const EdgeFunction (&e)[3], const PixelRect& box) noexcept {
    TriangleSetup ts;
    ts.bounds = box;
    SCANRAST_UNROLL
    for (int i = 0; i < 3; ++i) ts.edges[std::size_t(i)] = e[i];
    return ts;
}

// The span loop of a large triangle: each row's exact span (row_span), its
// attributes from the barycentrics at its first pixel (in double) plus a
// step per pixel, lanes aligned in memory (the first and last vector of a
// span masked), colour packed with saturation; lit per pixel, triangle `id`
// recorded in `deferred` instead (record_lanes).
template <DepthFunc Func>
inline void shade_spans(const FastTriangle& t, const EdgeFunction (&e)[3], std::int64_t area, const PixelRect& box,
                        const RasterState& s, const float provoking[3], const BandTarget& bt, ShadeCounts& counts,
                        DeferredPixels* deferred, std::int32_t id) {
    using simd::F;
    using simd::I;
    using simd::M;
    constexpr int N = simd::width;
    const bool perspective = s.interpolation == Interpolation::perspective, flat = s.shading == Shading::flat;
    const bool divide = perspective && !flat, depth_test = s.depth_test, depth_write = s.depth_write;
    // The planes (colour_planes) of z, q and 255 times the colour, in double.
    double vz[3], vq[3], vr[3], vg[3], vb[3];
    SCANRAST_UNROLL
    for (int i = 0; i < 3; ++i) {
        vz[i] = t.z[i], vq[i] = perspective ? double(t.inv_w[i]) : 1.0;
        vr[i] = 255.0 * double(t.r[i]), vg[i] = 255.0 * double(t.g[i]), vb[i] = 255.0 * double(t.b[i]);
    }
    const ColourPlanes<double> planes = colour_planes(vz, vq, vr, vg, vb, perspective);
    const Plane<double> v[5] = {planes.z, planes.q, planes.r, planes.g, planes.b};
    const double inv_area = 1.0 / double(area);
    const double dl1 = double(e[1].a) * inv_area, dl2 = double(e[2].a) * inv_area;  // barycentrics per pixel in x
    F step[5];
    SCANRAST_UNROLL
    for (int a = 0; a < 5; ++a) step[a] = F::set1(float(v[a].d1 * dl1 + v[a].d2 * dl2));
    const I flat_rgba = simd::pack_rgba8(simd::round_to_int(F::set1(provoking[0] * 255.0f)),
                                         simd::round_to_int(F::set1(provoking[1] * 255.0f)),
                                         simd::round_to_int(F::set1(provoking[2] * 255.0f)));
    const F lanes = F::set1(float(N));
    const I deferred_id = I::set1(id);
    for_each_span(span_setup(e, box), [&](const Span& span) {
        const int py = span.y;
        std::int32_t* ids = nullptr;
        if (deferred) {
            deferred->touch(py - bt.clip.y0, span.x0, span.x1);
            ids = deferred->row_ids(py - bt.clip.y0);
        }
        const double l1 = double(e[1](span.x0, py)) * inv_area, l2 = double(e[2](span.x0, py)) * inv_area;
        F at[5];
        SCANRAST_UNROLL
        for (int a = 0; a < 5; ++a) at[a] = F::set1(float(v[a].base + l1 * v[a].d1 + l2 * v[a].d2));
        const std::size_t row = std::size_t(memory_row(bt.height, py)) * std::size_t(bt.width);
        std::uint32_t* colour = bt.colour + row;
        float* depth = bt.depth + row;
        // The first vector starts at the pixel whose address is a multiple of the vector's size.
        const int lead = int(reinterpret_cast<std::uintptr_t>(colour + span.x0) / sizeof(std::uint32_t) % unsigned(N));
        counts.fragments += std::uint64_t(span.x1 - span.x0);
        F k = F::ramp() - F::set1(float(lead));  // each lane's distance from the span's first pixel
        M cover = M::first(span.x1 - span.x0 + lead) & ~M::first(lead);
        for (int x = span.x0 - lead; x < span.x1; x += N, k = k + lanes, cover = M::first(span.x1 - x)) {
            const bool whole = blend_whole_vectors && cover.all();
            M pass = cover;
            if (depth_test) {
                const F z = simd::clamp01(simd::fmadd(k, step[0], at[0]));
                const F stored = load_lanes(depth + x, cover, whole);
                pass = pass & depth_pass<Func>(z, stored, s.depth_func);
                if (!pass.any()) continue;
                if (depth_write) store_lanes(depth + x, z, pass, whole, stored);
            }
            counts.passed += unsigned(std::popcount(pass.bits()));
            if (deferred) {  // padded rows: a whole vector always fits
                (pass.all()
                     ? deferred_id
                     : simd::as_int(simd::select(pass, simd::as_float(deferred_id), simd::as_float(I::load(ids + x)))))
                    .store(ids + x);
                continue;
            }
            I rgba = flat_rgba;
            if (!flat) {
                F r = simd::fmadd(k, step[2], at[2]), g = simd::fmadd(k, step[3], at[3]),
                  b = simd::fmadd(k, step[4], at[4]);
                if (divide) {
                    const F inv_q = simd::rcp(simd::fmadd(k, step[1], at[1]));
                    r = r * inv_q, g = g * inv_q, b = b * inv_q;
                }
                rgba = simd::pack_rgba8(simd::round_to_int(r), simd::round_to_int(g), simd::round_to_int(b));
            }
            store_lanes(colour + x, rgba, pass, whole);
        }
    });
}

// The planes of t (DeferredTriangle) from its edge functions (edge i
// opposite vertex i) and twice its area, from the pixel of its vertex 0
// (so that the planes are evaluated near where they are exact): the
// barycentrics of vertices 1 and 2 are e[1] / area and e[2] / area. All
// eight planes at once, in lanes.
inline DeferredTriangle deferred_triangle(const FastTriangle& t, const EdgeFunction (&e)[3], std::int64_t area,
                                          bool perspective) noexcept {
    using simd::F;
    constexpr int N = simd::width;
    DeferredTriangle d;
    d.x = int(t.x[0] >> subpixel_bits), d.y = int(t.y[0] >> subpixel_bits);
    const float inv_area = float(1.0 / double(area));
    const F l1 = F::set1(float(e[1](d.x, d.y)) * inv_area), l2 = F::set1(float(e[2](d.x, d.y)) * inv_area);
    const F l1x = F::set1(float(e[1].a) * inv_area), l2x = F::set1(float(e[2].a) * inv_area);
    const F l1y = F::set1(float(e[1].b) * inv_area), l2y = F::set1(float(e[2].b) * inv_area);
    F q[3];
    SCANRAST_UNROLL
    for (int i = 0; i < 3; ++i) q[i] = F::set1(perspective ? t.inv_w[i] : 1.0f);
    const simd::M eight = simd::M::first(8);  // the 16-lane pass: only 8 planes
    SCANRAST_UNROLL
    for (int k = 0; k < 8; k += N) {
        const auto load = [&](const float* p) { return N > 8 ? F::load(p, eight) : F::load(p); };
        const auto store = [&](F v, float* p) { return N > 8 ? v.store(p, eight) : v.store(p); };
        const F v0 = load(t.eye[0] + k) * q[0], v1 = load(t.eye[1] + k) * q[1], v2 = load(t.eye[2] + k) * q[2];
        const F d1 = v1 - v0, d2 = v2 - v0;
        store(simd::fmadd(l2, d2, simd::fmadd(l1, d1, v0)), d.at + k);
        store(simd::fmadd(l2x, d2, l1x * d1), d.step_x + k);
        store(simd::fmadd(l2y, d2, l1y * d1), d.step_y + k);
    }
    return d;
}

// Lit per pixel: t's planes into deferred->triangles; returns its index
// there. Else -1.
SCANRAST_LANE_INLINE std::int32_t record_deferred(const FastTriangle& t, const EdgeFunction (&e)[3], std::int64_t area,
                                                  const RasterState& s, DeferredPixels* deferred) {
    if (!deferred) return -1;
    deferred->triangles.push_back(deferred_triangle(t, e, area, s.interpolation == Interpolation::perspective));
    return std::int32_t(deferred->triangles.size() - 1);
}

// A triangle's set-up in a band, as both rasterizers (this one and the
// programs', program.hpp) begin: the edge functions (edge i from vertex
// i + 1 to i + 2), twice the signed area, the bounds in subpixels and the
// pixel box within `clip`.
struct EdgeSetup {
    EdgeFunction e[3];
    std::int64_t area;
    std::int64_t xmin, xmax, ymin, ymax;
    PixelRect box;
    // Every edge value inside the box fits int32: pixels tested in lanes.
    bool small() const noexcept {
        return xmax - xmin <= small_triangle_extent && ymax - ymin <= small_triangle_extent;
    }
};
SCANRAST_LANE_INLINE EdgeSetup edge_setup(const std::int64_t (&x)[3], const std::int64_t (&y)[3], const PixelRect& clip) {
    EdgeSetup t;
    SCANRAST_UNROLL
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        t.e[i] = edge_function(x[a], y[a], x[b], y[b]);
    }
    t.area = t.e[0](0, 0) + t.e[1](0, 0) + t.e[2](0, 0);
    // Not std::minmax of a list: in a large translation unit GCC calls it out of line.
    t.xmin = std::min(x[0], std::min(x[1], x[2])), t.xmax = std::max(x[0], std::max(x[1], x[2]));
    t.ymin = std::min(y[0], std::min(y[1], y[2])), t.ymax = std::max(y[0], std::max(y[1], y[2]));
    t.box = intersect({int(first_pixel(t.xmin)), int(first_pixel(t.ymin)), int(end_pixel(t.xmax)), int(end_pixel(t.ymax))},
                      clip);
    return t;
}

template <DepthFunc Func>
ShadeCounts rasterize_band_impl(const FastTriangle& t, const RasterState& s, const float provoking[3],
                                const BandTarget& bt, DeferredPixels* deferred) {
    using simd::F;
    using simd::I;
    using simd::M;
    constexpr int N = simd::width;
    ShadeCounts counts;
    const EdgeSetup setup = edge_setup(t.x, t.y, bt.clip);
    const EdgeFunction(&e)[3] = setup.e;
    const std::int64_t area = setup.area;
    const PixelRect box = setup.box;
    if (box.empty()) return counts;
    if (setup.small()) {
        // Every edge value inside the box fits in int32: test pixels in lanes.
        std::int32_t step_x[3], step_y[3];
        std::int32_t row0[3];
        SCANRAST_UNROLL
        for (int i = 0; i < 3; ++i) {
            step_x[i] = std::int32_t(e[i].a);
            step_y[i] = std::int32_t(e[i].b);
            row0[i] = std::int32_t(e[i](box.x0, box.y0) + e[i].bias);
        }
        // Row by row from the box's lower left: the edge values step by a
        // per lane and b per row; a vector is covered where no edge value is
        // negative (the sign bit of their or).
        const I zero = I::set1(0);
        I lane_x[3], vector_x[3];
        SCANRAST_UNROLL
        for (int i = 0; i < 3; ++i) {
            lane_x[i] = I::ramp() * I::set1(step_x[i]);
            vector_x[i] = I::set1(step_x[i] * N);
        }
        const LanePlanes planes(t, s, provoking, deferred, record_deferred(t, e, area, s, deferred));
        const F inv_area = F::set1(float(1.0 / double(area)));
        for (int py = box.y0; py < box.y1; ++py) {
            const std::int32_t dy = py - box.y0;
            if (deferred) deferred->touch(py - bt.clip.y0, box.x0, box.x1);
            I e0 = I::set1(row0[0] + step_y[0] * dy) + lane_x[0];
            I e1 = I::set1(row0[1] + step_y[1] * dy) + lane_x[1];
            I e2 = I::set1(row0[2] + step_y[2] * dy) + lane_x[2];
            for (int x = box.x0; x < box.x1;
                 x += N, e0 = e0 + vector_x[0], e1 = e1 + vector_x[1], e2 = e2 + vector_x[2]) {
                const M cover = ((e0 | e1 | e2) >= zero) & M::first(box.x1 - x);
                if (!cover.any()) continue;
                // Undo the bias for the barycentrics: E = (E + bias) - bias.
                const F l1 = simd::to_float(e1 - I::set1(std::int32_t(e[1].bias))) * inv_area;
                const F l2 = simd::to_float(e2 - I::set1(std::int32_t(e[2].bias))) * inv_area;
                shade_lanes<Func>(bt, planes, s, x, py, cover, l1, l2, counts);
            }
        }
        return counts;
    }
    // Large: the exact span per row, then lanes along it.
    shade_spans<Func>(t, e, area, box, s, provoking, bt, counts, deferred, record_deferred(t, e, area, s, deferred));
    return counts;
}

// Calls f(std::integral_constant<DepthFunc, func>{}) with the state's depth
// function where the rasterizers have an instance for it (less, lequal),
// else with depth_func_of_state (the test off included: the loops check
// s.depth_test before any comparison).
template <class Fn> SCANRAST_LANE_INLINE decltype(auto) with_depth_func(const RasterState& s, Fn&& f) {
    using D = DepthFunc;
    if (s.depth_test && s.depth_func == D::less) return f(std::integral_constant<D, D::less>{});
    if (s.depth_test && s.depth_func == D::lequal) return f(std::integral_constant<D, D::lequal>{});
    return f(std::integral_constant<D, depth_func_of_state>{});
}

inline bool rasterize_tiny(const PackedVertex& v0, const PackedVertex& v1, const PackedVertex& v2, const RasterState& s,
                           const float provoking[3], const BandTarget& bt, ShadeCounts& counts) {
    return with_depth_func(
        s, [&](auto func) { return rasterize_tiny<decltype(func)::value>(v0, v1, v2, s, provoking, bt, counts); });
}

// `deferred`: per-pixel shading, the fragments recorded there (record_lanes), else null.
inline ShadeCounts rasterize_band(const FastTriangle& t, const RasterState& s, const float provoking[3],
                                  const BandTarget& bt, DeferredPixels* deferred) {
    return with_depth_func(
        s, [&](auto func) { return rasterize_band_impl<decltype(func)::value>(t, s, provoking, bt, deferred); });
}

}  // namespace scanrast::fast::SCANRAST_PASS_NS
