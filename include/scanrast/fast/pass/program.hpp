// User programs (program.hpp) in one pass's lanes: the lane bundle a
// program is instantiated with, ddx and ddy, the program's vertex stage,
// its band rasterizer (coverage from the same exact edge functions as the
// built-in rasterizers; depth test, the fragment function, discard, blend
// and the store for every framebuffer format), and its reference entry
// points (one vertex, one fragment, in the width-1 lanes).
// No include guard: compiled once per pass (see fast/foreach_pass.hpp).
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS {

// The lane type L programs are written over.
struct Lanes {
    using F = simd::F;
    using I = simd::I;
    using M = simd::M;
    using V3 = lanes::V3;
    static constexpr int width = simd::width;
};

template <class P> inline constexpr int varying_count_of = int(std::size(P::varyings));

// The exact screen-space derivatives of varying k (per pixel, window y up):
// a smooth varying is a / q with a and q planes in the window position, so
// d(a / q)/dx = (da/dx - (a / q) dq/dx) / q, the quotient rule; a
// noperspective varying is a plane itself; a flat one is constant.
template <int N> SCANRAST_LANE_INLINE simd::F ddx(const FragmentIn<Lanes, N>& in, int k) {
    using simd::F;
    const std::size_t i = std::size_t(k);
    switch (in.qualifier[i]) {
        case Qualifier::flat: return F::set1(0.0f);
        case Qualifier::noperspective: return F::set1(in.plane_dx[i]);
        case Qualifier::smooth: break;
    }
    return (F::set1(in.plane_dx[i]) - in.varying[i] * F::set1(in.q_dx)) * in.inv_q;
}
template <int N> SCANRAST_LANE_INLINE simd::F ddy(const FragmentIn<Lanes, N>& in, int k) {
    using simd::F;
    const std::size_t i = std::size_t(k);
    switch (in.qualifier[i]) {
        case Qualifier::flat: return F::set1(0.0f);
        case Qualifier::noperspective: return F::set1(in.plane_dy[i]);
        case Qualifier::smooth: break;
    }
    return (F::set1(in.plane_dy[i]) - in.varying[i] * F::set1(in.q_dy)) * in.inv_q;
}

// GLSL's fwidth: |ddx| + |ddy|, how much varying k changes from one pixel
// to the next (outlines, antialiased edges).
template <int N> SCANRAST_LANE_INLINE simd::F fwidth(const FragmentIn<Lanes, N>& in, int k) {
    return simd::abs(ddx(in, k)) + simd::abs(ddy(in, k));
}

namespace program_detail {
using simd::F;
using simd::I;
using simd::M;
constexpr int N = simd::width;

// Lanes i of a mesh's per-vertex array of structures of C floats, vertices
// base + i (the last one repeated past `count`), component by component.
template <std::size_t C, class T>
SCANRAST_LANE_INLINE void load_columns(const T* a, std::size_t base, std::size_t count, F (&out)[C]) {
    const float* p = reinterpret_cast<const float*>(a);
    if constexpr (C == 3) {
        if (count == std::size_t(N)) {
            simd::load_vec3(p + 3 * base, out[0], out[1], out[2]);
            return;
        }
    }
    alignas(64) float cols[C][N];
    for (std::size_t i = 0; i < std::size_t(N); ++i) SCANRAST_UNROLL
    for (std::size_t c = 0; c < C; ++c) cols[c][i] = p[C * (base + std::min(i, count - 1)) + c];
    SCANRAST_UNROLL
    for (std::size_t c = 0; c < C; ++c) out[c] = F::load(cols[c]);
}

SCANRAST_LANE_INLINE void load_vertex_in(const Mesh& m, std::size_t base, std::size_t count, VertexIn<Lanes>& in) {
    F v[3];
    load_columns<3>(m.positions.data(), base, count, v);
    in.position = {v[0], v[1], v[2]};
    if (m.normals.empty()) {
        in.normal = {F::set1(0.0f), F::set1(0.0f), F::set1(0.0f)};
    } else {
        load_columns<3>(m.normals.data(), base, count, v);
        in.normal = {v[0], v[1], v[2]};
    }
    if (m.colours.empty()) {
        SCANRAST_UNROLL
        for (int c = 0; c < 4; ++c) in.colour[c] = F::set1(1.0f);
    } else {
        load_columns<3>(m.colours.data(), base, count, v);
        in.colour[0] = v[0], in.colour[1] = v[1], in.colour[2] = v[2];
        if (m.alphas.empty()) {
            in.colour[3] = F::set1(1.0f);
        } else {
            F a[1];
            load_columns<1>(m.alphas.data(), base, count, a);
            in.colour[3] = a[0];
        }
    }
    if (m.texcoords.empty()) {
        in.texcoord[0] = in.texcoord[1] = F::set1(0.0f);
    } else {
        load_columns<2>(m.texcoords.data(), base, count, in.texcoord);
    }
    for (std::size_t k = 0; k < std::size_t(max_attributes); ++k) {
        F(&a)[4] = in.attribute[k];
        a[0] = a[1] = a[2] = F::set1(0.0f), a[3] = F::set1(1.0f);
        if (k >= m.attributes.size()) continue;
        const VertexAttribute& src = m.attributes[k];
        alignas(64) float cols[4][N];
        for (std::size_t i = 0; i < std::size_t(N); ++i)
            for (int c = 0; c < src.size; ++c)
                cols[c][i] = src.values[std::size_t(src.size) * (base + std::min(i, count - 1)) + std::size_t(c)];
        for (int c = 0; c < src.size; ++c) a[c] = F::load(cols[c]);
    }
    in.index = I::ramp() + I::set1(std::int32_t(base));
}

// One triangle as the program rasterizer takes it: counter-clockwise,
// snapped, its window depth, q (1 / w, or 1 for screen-linear
// interpolation) and varyings per vertex.
struct Triangle {
    std::int64_t x[3], y[3];
    float z[3], inv_w[3];
    float v[3][max_varyings];
    int provoking = 2;            // the vertex whose flat varyings count
    std::uint32_t flat_mask = 0;  // varying k is flat where bit k is set (FastDraw::program_flat)
    bool front_facing = true;
    std::uint32_t primitive = 0;
};

// Per-triangle planes of a program's rasterizer, over the barycentrics l1,
// l2 of vertices 1 and 2 (as LanePlanes): z, q, each varying's (numerator
// planes a q for smooth ones), and their gradients per pixel for ddx, ddy.
template <int V> struct ProgramPlanes {
    Plane<F> z, q;
    Plane<F> v[scanrast::detail::slots(V)];
    F flat[scanrast::detail::slots(V)];
    std::uint32_t flat_mask;  // the Triangle's
    bool perspective;
    FragmentIn<Lanes, V> in;  // the per-triangle part of every fragment's input
};

// Whether varying k is flat: by its qualifier, or, for a program that
// takes its shading from Options (program.hpp), because the draw is flat.
template <class P, int V> SCANRAST_LANE_INLINE bool is_flat(const ProgramPlanes<V>& p, int k) {
    if (P::varyings[std::size_t(k)] == Qualifier::flat) return true;
    if constexpr (scanrast::detail::shading_from_options<P>) return (p.flat_mask >> k & 1u) != 0;
    return false;
}

template <class P, int V = varying_count_of<P>>
SCANRAST_LANE_INLINE void program_planes(const Triangle& t, const EdgeFunction (&e)[3], std::int64_t area,
                                         const RasterState& s, ProgramPlanes<V>& p) {
    p.perspective = s.interpolation == Interpolation::perspective;
    p.flat_mask = t.flat_mask;
    float q[3];
    SCANRAST_UNROLL
    for (int i = 0; i < 3; ++i) q[i] = p.perspective ? t.inv_w[i] : 1.0f;
    const Plane<float> zp = plane_of(t.z[0], t.z[1], t.z[2]), qp = plane_of(q[0], q[1], q[2]);
    p.z = broadcast(zp), p.q = broadcast(qp);
    // Barycentrics per pixel: l_i = E_i / area, E_i steps by a in x, b in y.
    const double inv_area = 1.0 / double(area);
    const double l1x = double(e[1].a) * inv_area, l2x = double(e[2].a) * inv_area;
    const double l1y = double(e[1].b) * inv_area, l2y = double(e[2].b) * inv_area;
    const auto gradient = [&](const Plane<float>& pl, double lx, double ly) { return pl.d1 * lx + pl.d2 * ly; };
    p.in.q_dx = p.perspective ? float(gradient(qp, l1x, l2x)) : 0.0f;
    p.in.q_dy = p.perspective ? float(gradient(qp, l1y, l2y)) : 0.0f;
    p.in.front_facing = t.front_facing;
    p.in.primitive = t.primitive;
    for (int k = 0; k < V; ++k) {
        const std::size_t j = std::size_t(k);
        const Qualifier qual = is_flat<P>(p, k) ? Qualifier::flat : P::varyings[j];
        p.in.qualifier[j] = qual;
        const float a[3] = {t.v[0][j], t.v[1][j], t.v[2][j]};
        if (qual == Qualifier::flat) {
            p.flat[j] = F::set1(a[t.provoking]);
            p.in.plane_dx[j] = p.in.plane_dy[j] = 0.0f;
            continue;
        }
        const bool smooth = qual == Qualifier::smooth && p.perspective;
        const Plane<float> pl = smooth ? numerator_plane(a, q) : plane_of(a[0], a[1], a[2]);
        p.v[j] = broadcast(pl);
        p.in.plane_dx[j] = float(gradient(pl, l1x, l2x));
        p.in.plane_dy[j] = float(gradient(pl, l1y, l2y));
    }
}

// Where a band's pixels are: colour rows of any format and stride, depth
// rows (or none), each read and written by lanes when its rows allow.
struct Rows {
    std::byte* colour;  // memory row `row`'s first pixel
    float* depth;       // the same row of depth (aligned), or null
    std::byte* depth_bytes;
};

SCANRAST_LANE_INLINE Rows rows_at(const BandTarget& bt, int row) {
    Rows r;
    r.colour = bt.pixels + std::ptrdiff_t(row) * bt.pitch;
    r.depth_bytes = bt.depth_pixels ? bt.depth_pixels + std::ptrdiff_t(row) * bt.depth_pitch : nullptr;
    r.depth = r.depth_bytes && bt.depth_aligned ? reinterpret_cast<float*>(r.depth_bytes) : nullptr;
    return r;
}

// `whole`: every lane lies in the row, so the vector is moved whole (see
// blend_whole_vectors: AVX2's masked moves are slow on AMD's cores).
SCANRAST_LANE_INLINE F load_depth(const Rows& r, int x, M m, bool whole) {
    if (r.depth) return load_lanes(r.depth + x, m, whole);
    alignas(64) float d[N];
    const std::uint32_t bits = m.bits();
    for (int i = 0; i < N; ++i)
        d[i] = bits >> i & 1u ? scanrast::detail::load_unaligned<float>(r.depth_bytes + 4 * (x + i)) : 0.0f;
    return F::load(d);
}
SCANRAST_LANE_INLINE void store_depth(const Rows& r, int x, F z, M m, bool whole, F there) {
    if (r.depth) return store_lanes(r.depth + x, z, m, whole, there);
    alignas(64) float d[N];
    z.store(d);
    const std::uint32_t bits = m.bits();
    for (int i = 0; i < N; ++i)
        if (bits >> i & 1u) scanrast::detail::store_unaligned(r.depth_bytes + 4 * (x + i), d[i]);
}

// byte / 255 rounded as the division rounds it (load_colour's): with fused
// multiply-add, the product by 1/255 and one correction step give the
// correctly rounded quotient for every byte (checked for all 256), at a
// fraction of a division's cost; without, the division itself.
SCANRAST_LANE_INLINE F unorm8_to_float(I byte) {
    const F x = simd::to_float(byte);
#if SCANRAST_PASS_WIDTH >= 8
    const F c = F::set1(1.0f / 255.0f), r = x * c;
    return simd::fmadd(simd::fmadd(F::set1(-255.0f), r, x), c, r);
#else
    return x / F::set1(255.0f);
#endif
}

// The colour lanes c of the pixels in `m` (from pixel x of the row) into
// the target: blended with what is stored and masked as blend.hpp says.
// RGBA8 and BGRA8 rows whose pixels are 4-byte aligned are moved in lanes
// (the blend equation in float lanes, rounded once); every other target
// pixel by pixel through blend.hpp's write_fragment.
SCANRAST_LANE_INLINE void store_fragment_colour(const BandTarget& bt, const RasterState& s, const Rows& r, int x,
                                                bool whole, const F (&c)[4], M m) {
    const bool eight_bit = bt.format != PixelFormat::rgba32f;
    if (eight_bit && bt.colour_aligned) {
        auto* p = reinterpret_cast<float*>(r.colour) + x;  // moved as float lanes: any bits
        const F zero = F::set1(0.0f), one = F::set1(1.0f), k = F::set1(255.0f);
        F src[4], out[4];
        SCANRAST_UNROLL
        for (int i = 0; i < 4; ++i) src[i] = simd::min(simd::max(c[i], zero), one);  // NaN as 0
        const bool plain = s.blend == BlendMode::none && s.colour_mask.all();
        I stored = I::set1(0);
        F dst[4] = {zero, zero, zero, zero};
        if (!plain) {
            stored = simd::as_int(load_lanes(p, m, whole));
            SCANRAST_UNROLL
            for (int i = 0; i < 4; ++i) {
                const I byte = i == 0   ? stored
                               : i == 1 ? stored.shr<8>()
                               : i == 2 ? stored.shr<16>()
                                        : stored.shr<24>();
                dst[i] = unorm8_to_float(byte & I::set1(0xff));
            }
            if (bt.format == PixelFormat::bgra8) std::swap(dst[0], dst[2]);
        }
        // The blend equation as src x sf + dst x df (blend.hpp's table), the
        // factors chosen once per vector rather than per channel.
        const F sa = src[3];
        const bool multiply = s.blend == BlendMode::multiply;
        F sf = one, df = zero;
        if (s.blend == BlendMode::alpha) sf = sa, df = one - sa;
        if (s.blend == BlendMode::premultiplied) df = one - sa;
        if (s.blend == BlendMode::additive) df = one;
        SCANRAST_UNROLL
        for (int i = 0; i < 4; ++i) {
            const F blended = multiply ? src[i] * dst[i] : src[i] * sf + dst[i] * df;
            out[i] = simd::min(simd::max(blended, zero), one);
        }
        if (bt.format == PixelFormat::bgra8) std::swap(out[0], out[2]);
        I px = simd::round_to_int(out[0] * k) | simd::round_to_int(out[1] * k).shl<8>() |
               simd::round_to_int(out[2] * k).shl<16>() | simd::round_to_int(out[3] * k).shl<24>();
        if (!s.colour_mask.all()) {
            const ColourMask& cm = s.colour_mask;
            bool keep[4] = {cm.r, cm.g, cm.b, cm.a};
            if (bt.format == PixelFormat::bgra8) std::swap(keep[0], keep[2]);
            std::uint32_t write = 0;
            for (int i = 0; i < 4; ++i) write |= keep[i] ? 0xffu << (8 * i) : 0u;
            px = (px & I::set1(std::int32_t(write))) | (stored & I::set1(std::int32_t(~write)));
        }
        store_lanes(reinterpret_cast<std::uint32_t*>(p), px, m, whole);
        return;
    }
    alignas(64) float cs[4][N];
    SCANRAST_UNROLL
    for (int i = 0; i < 4; ++i) c[i].store(cs[i]);
    const std::uint32_t bits = m.bits();
    const std::size_t bytes = std::size_t(pixel_bytes(bt.format));
    const auto update = [&]<class Px>(Px px) {
        for (int i = 0; i < N; ++i) {
            if (!(bits >> i & 1u)) continue;
            std::byte* at = r.colour + bytes * std::size_t(x + i);
            px = scanrast::detail::load_unaligned<Px>(at);
            write_fragment(px, glm::vec4(cs[0][i], cs[1][i], cs[2][i], cs[3][i]), s.blend, s.colour_mask);
            scanrast::detail::store_unaligned(at, px);
        }
    };
    switch (bt.format) {
        case PixelFormat::rgba8: return update(Rgba8{});
        case PixelFormat::bgra8: return update(Bgra8{});
        case PixelFormat::rgba32f: return update(glm::vec4{});
    }
}

// The pixels of `cover` from pixel x of window row py (barycentrics l1, l2):
// depth test, the fragment function, discard, depth write, colour store.
template <class P, int V = varying_count_of<P>>
SCANRAST_LANE_INLINE void shade(const typename P::Uniforms& u, const BandTarget& bt, const RasterState& s,
                                ProgramPlanes<V>& p, const Rows& r, int x, int py, M cover, F l1, F l2,
                                ShadeCounts& counts) {
    const F z = simd::clamp01(plane_at(p.z, l1, l2));
    M pass = cover;
    const bool test = s.depth_test && r.depth_bytes;
    const bool whole = blend_whole_vectors && cover.all();
    F stored = z;
    if (test) {
        stored = load_depth(r, x, cover, whole);
        // One instance per program and pass (its size multiplies with each), so
        // the depth function is the state's, chosen per vector.
        pass = pass & depth_pass<depth_func_of_state>(z, stored, s.depth_func);
        if (!pass.any()) return;
    }
    FragmentIn<Lanes, V>& in = p.in;
    constexpr bool any_smooth = [] {
        for (const Qualifier q : P::varyings)
            if (q == Qualifier::smooth) return true;
        return false;
    }();
    // 1/q for perspective-correct varyings and their derivatives (none to divide: none needed).
    in.inv_q = any_smooth && p.perspective ? simd::rcp(plane_at(p.q, l1, l2)) : F::set1(1.0f);
    for (int k = 0; k < V; ++k) {
        const std::size_t j = std::size_t(k);
        in.varying[j] = is_flat<P>(p, k)                                       ? p.flat[j]
                        : P::varyings[j] == Qualifier::smooth && p.perspective ? plane_at(p.v[j], l1, l2) * in.inv_q
                                                                               : plane_at(p.v[j], l1, l2);
    }
    in.x = F::ramp() + F::set1(float(x) + 0.5f);
    in.y = F::set1(float(py) + 0.5f);
    in.z = z;
    FragmentOut<Lanes> out;
    SCANRAST_UNROLL
    for (int i = 0; i < 4; ++i) out.colour[i] = F::set1(0.0f);
    out.discard = M::first(0);
    P::template fragment<Lanes>(u, in, out);
    pass = pass & ~out.discard;
    if (!pass.any()) return;
    counts.passed += unsigned(std::popcount(pass.bits()));
    if (test && s.depth_write) store_depth(r, x, z, pass, whole, stored);
    store_fragment_colour(bt, s, r, x, whole, out.colour, pass);
}

// One triangle into the rows of one band: every pixel of its box in lanes
// when its edge values fit int32 (as rasterize_band_impl), else each row's
// exact span (row_span) walked in lanes.
template <class P>
inline void rasterize(const typename P::Uniforms& u, const Triangle& t, const RasterState& s, const BandTarget& bt,
                      ShadeCounts& counts) {
    constexpr int V = varying_count_of<P>;
    EdgeFunction e[3];
    SCANRAST_UNROLL
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        e[i] = edge_function(t.x[a], t.y[a], t.x[b], t.y[b]);
    }
    const std::int64_t area = e[0](0, 0) + e[1](0, 0) + e[2](0, 0);
    if (area <= 0) return;
    const std::int64_t xmin = std::min(t.x[0], std::min(t.x[1], t.x[2])),
                       xmax = std::max(t.x[0], std::max(t.x[1], t.x[2]));
    const std::int64_t ymin = std::min(t.y[0], std::min(t.y[1], t.y[2])),
                       ymax = std::max(t.y[0], std::max(t.y[1], t.y[2]));
    const PixelRect box = intersect(
        {int(first_pixel(xmin)), int(first_pixel(ymin)), int(end_pixel(xmax)), int(end_pixel(ymax))}, bt.clip);
    if (box.empty()) return;
    ProgramPlanes<V> p;
    program_planes<P>(t, e, area, s, p);
    const F inv_area = F::set1(float(1.0 / double(area)));
    if (xmax - xmin <= small_triangle_extent && ymax - ymin <= small_triangle_extent) {
        std::int32_t step_x[3], step_y[3], row0[3];
        SCANRAST_UNROLL
        for (int i = 0; i < 3; ++i) {
            step_x[i] = std::int32_t(e[i].a), step_y[i] = std::int32_t(e[i].b);
            row0[i] = std::int32_t(e[i](box.x0, box.y0) + e[i].bias);
        }
        const I zero = I::set1(0);
        for (int py = box.y0; py < box.y1; ++py) {
            const std::int32_t dy = py - box.y0;
            const Rows r = rows_at(bt, memory_row(bt.height, py));
            I ev[3];
            SCANRAST_UNROLL
            for (int i = 0; i < 3; ++i) ev[i] = I::set1(row0[i] + step_y[i] * dy) + I::ramp() * I::set1(step_x[i]);
            for (int x = box.x0; x < box.x1; x += N) {
                const M cover = ((ev[0] | ev[1] | ev[2]) >= zero) & M::first(box.x1 - x);
                if (cover.any()) {
                    const F l1 = simd::to_float(ev[1] - I::set1(std::int32_t(e[1].bias))) * inv_area;
                    const F l2 = simd::to_float(ev[2] - I::set1(std::int32_t(e[2].bias))) * inv_area;
                    counts.fragments += unsigned(std::popcount(cover.bits()));
                    shade<P>(u, bt, s, p, r, x, py, cover, l1, l2, counts);
                }
                SCANRAST_UNROLL
                for (int i = 0; i < 3; ++i) ev[i] = ev[i] + I::set1(step_x[i] * N);
            }
        }
        return;
    }
    const double inv = 1.0 / double(area);
    const F step1 = F::set1(float(double(e[1].a) * inv)), step2 = F::set1(float(double(e[2].a) * inv));
    const F lanes = F::set1(float(N));
    for_each_span(span_setup(e, box), [&](const Span& span) {
        const Rows r = rows_at(bt, memory_row(bt.height, span.y));
        const F l1_0 = F::set1(float(double(e[1](span.x0, span.y)) * inv));
        const F l2_0 = F::set1(float(double(e[2](span.x0, span.y)) * inv));
        counts.fragments += std::uint64_t(span.x1 - span.x0);
        // Vectors start at pixels whose address is a multiple of the vector's
        // size (as shade_spans): no store splits a cache line.
        const int lead =
            int(reinterpret_cast<std::uintptr_t>(r.colour + std::ptrdiff_t(span.x0) * pixel_bytes(bt.format)) /
                std::uintptr_t(pixel_bytes(bt.format)) % unsigned(N));
        F k = F::ramp() - F::set1(float(lead));  // each lane's distance from the span's first pixel
        M cover = M::first(span.x1 - span.x0 + lead) & ~M::first(lead);
        // The span's state in locals: the pixel stores (vector stores, which
        // may alias anything) would otherwise make every vector reload it.
        ProgramPlanes<V> lp = p;
        const BandTarget lbt = bt;
        const RasterState ls = s;
        ShadeCounts n;
        for (int x = span.x0 - lead; x < span.x1; x += N, k = k + lanes, cover = M::first(span.x1 - x))
            shade<P>(u, lbt, ls, lp, r, x, span.y, cover, simd::fmadd(k, step1, l1_0), simd::fmadd(k, step2, l2_0), n);
        counts.passed += n.passed;
    });
}

// A folded clipped polygon (see FoldedPolygon), pixel by pixel as the
// reference draws it: each covered pixel in lane 0 of its piece.
template <class P>
inline void rasterize_folded(const typename P::Uniforms& u, const FoldedPolygon& f, const Triangle& attrs,
                             const RasterState& s, const BandTarget& bt, ShadeCounts& counts) {
    constexpr int V = varying_count_of<P>;
    for_each_folded_pixel(f, bt.clip, [&](const TriangleSetup& piece, int px, int py) {
        Triangle t = attrs;
        for (int k = 0; k < 3; ++k) {
            const std::size_t i = std::size_t(k);
            t.x[k] = piece.x[i], t.y[k] = piece.y[i], t.z[k] = piece.depth[i], t.inv_w[k] = piece.inv_w[i];
            for (int j = 0; j < V; ++j) t.v[k][j] = piece.vertices[i].varyings[std::size_t(j)];
        }
        EdgeFunction e[3];
        for (int i = 0; i < 3; ++i) e[i] = piece.edges[std::size_t(i)];
        ProgramPlanes<V> p;
        program_planes<P>(t, e, piece.area, s, p);
        const double l1 = double(e[1](px, py)) / double(piece.area), l2 = double(e[2](px, py)) / double(piece.area);
        ++counts.fragments;
        shade<P>(u, bt, s, p, rows_at(bt, memory_row(bt.height, py)), px, py, M::first(1), F::set1(float(l1)),
                 F::set1(float(l2)), counts);
    });
}

// A chunk's triangles binned to one band, in submission order.
template <class P>
inline void draw_band(const TriChunk& ch, std::size_t band, const BandTarget& bt, ShadeCounts& counts) {
    constexpr int V = varying_count_of<P>;
    const FastDraw& draw = *ch.draw;
    const auto& u = *static_cast<const typename P::Uniforms*>(draw.program_uniforms);
    const std::uint32_t* bin = ch.bins[band].data();
    const std::size_t bin_size = ch.bins[band].size();
    const bool perspective = draw.raster.interpolation == Interpolation::perspective;
    const bool ccw_front = draw.front_face == FrontFace::ccw;
    for (std::size_t n = 0; n < bin_size; ++n) {
        const std::uint32_t entry = bin[n];
        const TriRecord rec = binned(ch, draw.indices, entry);
        const std::uint32_t kind = rec.flags & 3u;
        Triangle t;
        t.primitive = kind == record_mesh ? std::uint32_t(ch.begin + (entry >> 8)) : rec.primitive;
        // Mesh entries are counter-clockwise when their provoking slot is 2 (as given).
        const bool cw = kind == record_mesh ? (rec.flags >> 2 & 3u) != 2 : (rec.flags & record_cw) != 0;
        t.front_facing = cw != ccw_front;
        t.provoking = int(rec.flags >> 2 & 3u);
        t.flat_mask = draw.program_flat;
        if (kind == record_folded) {
            rasterize_folded<P>(u, ch.folds[rec.v[0]], t, draw.raster, bt, counts);
            continue;
        }
        const VertexArrays& s = kind == record_pool ? ch.pool : draw.vertices;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t j = rec.v[k];
            const PackedVertex& pv = s.v[j];
            t.x[k] = pv.x, t.y[k] = pv.y, t.z[k] = pv.z, t.inv_w[k] = perspective ? pv.inv_w : 1.0f;
            const float* vary = s.varyings.data() + std::size_t(j) * std::size_t(V);
            for (int q = 0; q < V; ++q) t.v[k][q] = vary[q];
        }
        rasterize<P>(u, t, draw.raster, bt, counts);
    }
}

template <class P> inline std::uint32_t vertex_stage(FastDraw& d, std::size_t begin, std::size_t end) {
    constexpr int V = varying_count_of<P>;
    const auto& u = *static_cast<const typename P::Uniforms*>(d.program_uniforms);
    const Mesh& mesh = *d.mesh;
    VertexArrays& out = d.vertices;
    I codes_seen = I::set1(0);
    for (std::size_t base = begin; base < end; base += N) {
        const std::size_t n = std::min<std::size_t>(N, end - base);
        VertexIn<Lanes> in;
        load_vertex_in(mesh, base, n, in);
        VertexOut<Lanes, V> vo;
        SCANRAST_UNROLL
        for (int r = 0; r < 4; ++r) vo.position[r] = F::set1(r == 3 ? 1.0f : 0.0f);
        for (int k = 0; k < V; ++k) vo.varying[k] = F::set1(0.0f);
        P::template vertex<Lanes>(u, in, vo);
        alignas(64) float c[4][N], zs[N], iws[N], vary[scanrast::detail::slots(V)][N];
        alignas(64) std::int32_t xs[N], ys[N];
        alignas(64) std::uint32_t code[N];
        SCANRAST_UNROLL
        for (int r = 0; r < 4; ++r) vo.position[r].store(c[r]);
        project_lanes(c[0], c[1], c[2], c[3], d.uniforms, zs, iws, xs, ys, code);
        codes_seen = codes_seen | I::load(reinterpret_cast<const std::int32_t*>(code));
        for (int k = 0; k < V; ++k) vo.varying[k].store(vary[k]);
        for (std::size_t i = 0; i < n; ++i) {
            out.v[base + i] = {xs[i], ys[i], zs[i], iws[i], {0, 0, 0}, std::uint16_t(code[i])};
            out.clip[base + i] = {c[0][i], c[1][i], c[2][i], c[3][i]};
            float* dst = out.varyings.data() + (base + i) * std::size_t(V);
            for (int k = 0; k < V; ++k) dst[k] = vary[k][i];
        }
    }
    alignas(64) std::int32_t seen[N];
    codes_seen.store(seen);
    std::uint32_t any = 0;
    for (const std::int32_t c : seen) any |= std::uint32_t(c);
    return any;
}
}  // namespace program_detail

// The reference's entry points: one vertex, one fragment, in these lanes
// (width 1 for the reference's own use).
template <class P>
inline void reference_vertex(const void* uniforms, const Mesh& mesh, std::size_t i, ClipVertex& out) {
    constexpr int V = varying_count_of<P>;
    const auto& u = *static_cast<const typename P::Uniforms*>(uniforms);
    VertexIn<Lanes> in;
    program_detail::load_vertex_in(mesh, i, 1, in);
    VertexOut<Lanes, V> vo;
    for (int r = 0; r < 4; ++r) vo.position[r] = simd::F::set1(r == 3 ? 1.0f : 0.0f);
    for (int k = 0; k < V; ++k) vo.varying[k] = simd::F::set1(0.0f);
    P::template vertex<Lanes>(u, in, vo);
    alignas(64) float lane0[simd::width];
    for (int r = 0; r < 4; ++r) {
        vo.position[r].store(lane0);
        out.position[r] = lane0[0];
    }
    for (int k = 0; k < V; ++k) {
        vo.varying[k].store(lane0);
        out.varyings[std::size_t(k)] = lane0[0];
    }
}

template <class P>
inline bool reference_fragment(const void* uniforms, const scanrast::detail::ReferenceFragment& f, float (&colour)[4]) {
    using simd::F;
    constexpr int V = varying_count_of<P>;
    const auto& u = *static_cast<const typename P::Uniforms*>(uniforms);
    FragmentIn<Lanes, V> in;
    for (int k = 0; k < V; ++k) {
        const std::size_t j = std::size_t(k);
        in.varying[j] = F::set1(f.varying[j]);
        in.plane_dx[j] = f.plane_dx[j], in.plane_dy[j] = f.plane_dy[j];
        in.qualifier[j] = P::varyings[j];
    }
    in.q_dx = f.q_dx, in.q_dy = f.q_dy, in.inv_q = F::set1(f.inv_q);
    in.x = F::set1(f.x), in.y = F::set1(f.y), in.z = F::set1(f.z);
    in.front_facing = f.front_facing;
    in.primitive = f.primitive;
    FragmentOut<Lanes> out;
    for (int i = 0; i < 4; ++i) out.colour[i] = F::set1(0.0f);
    out.discard = simd::M::first(0);
    P::template fragment<Lanes>(u, in, out);
    alignas(64) float lane0[simd::width];
    for (int i = 0; i < 4; ++i) {
        out.colour[i].store(lane0);
        colour[i] = lane0[0];
    }
    return !(out.discard.bits() & 1u);
}

// Program P's table in this pass.
template <class P>
inline constexpr scanrast::detail::ProgramKernels program_kernels{simd::width,
                                                                  varying_count_of<P>,
                                                                  std::data(P::varyings),
                                                                  scanrast::detail::shading_from_options<P>,
                                                                  &program_detail::vertex_stage<P>,
                                                                  &program_detail::draw_band<P>,
                                                                  &reference_vertex<P>,
                                                                  &reference_fragment<P>};

}  // namespace scanrast::fast::SCANRAST_PASS_NS
