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
template <int N>
SCANRAST_LANE_INLINE simd::F derivative(const FragmentIn<Lanes, N>& in, int k, float plane_d, float q_d) {
    using simd::F;
    const std::size_t i = std::size_t(k);
    switch (in.gradients->qualifier[i]) {
        case Qualifier::flat: return F::set1(0.0f);
        case Qualifier::noperspective: return F::set1(plane_d);
        case Qualifier::smooth: break;
    }
    return (F::set1(plane_d) - in.varying[i] * F::set1(q_d)) * in.inv_q;
}
template <int N> SCANRAST_LANE_INLINE simd::F ddx(const FragmentIn<Lanes, N>& in, int k) {
    const scanrast::detail::Gradients& g = *in.gradients;
    return derivative(in, k, g.plane_dx[std::size_t(k)], g.q_dx);
}
template <int N> SCANRAST_LANE_INLINE simd::F ddy(const FragmentIn<Lanes, N>& in, int k) {
    const scanrast::detail::Gradients& g = *in.gradients;
    return derivative(in, k, g.plane_dy[std::size_t(k)], g.q_dy);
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
// l2 of vertices 1 and 2 (as LanePlanes): z, q and each varying's (the
// numerator plane a q for smooth ones), flat values, and the gradients per
// pixel that ddx and ddy read and the span loop steps by.
template <int V> struct ProgramPlanes {
    Plane<float> z, q, v[scanrast::detail::slots(V)];
    float z_dx;
    float flat[scanrast::detail::slots(V)];
    std::uint32_t flat_mask;  // the Triangle's
    bool perspective;
    scanrast::detail::Gradients gradients;
};

// Whether varying k is flat: by its qualifier, or, for a program whose
// draws may make varyings flat (detail::flat_per_draw, program.hpp),
// because the draw's mask says so.
template <class P, int V> SCANRAST_LANE_INLINE bool is_flat(const ProgramPlanes<V>& p, int k) {
    if (P::varyings[std::size_t(k)] == Qualifier::flat) return true;
    if constexpr (scanrast::detail::flat_per_draw<P>) return (p.flat_mask >> k & 1u) != 0;
    return false;
}
template <class P>
inline constexpr bool any_smooth = [] {
    for (const Qualifier q : P::varyings)
        if (q == Qualifier::smooth) return true;
    return false;
}();

template <class P, int V = varying_count_of<P>>
SCANRAST_LANE_INLINE void program_planes(const Triangle& t, const EdgeFunction (&e)[3], std::int64_t area,
                                         const RasterState& s, ProgramPlanes<V>& p) {
    p.perspective = s.interpolation == Interpolation::perspective;
    p.flat_mask = t.flat_mask;
    float q[3];
    SCANRAST_UNROLL
    for (int i = 0; i < 3; ++i) q[i] = p.perspective ? t.inv_w[i] : 1.0f;
    p.z = plane_of(t.z[0], t.z[1], t.z[2]), p.q = plane_of(q[0], q[1], q[2]);
    // Barycentrics per pixel: l_i = E_i / area, E_i steps by a in x, b in y.
    const double inv_area = 1.0 / double(area);
    const double l1x = double(e[1].a) * inv_area, l2x = double(e[2].a) * inv_area;
    const double l1y = double(e[1].b) * inv_area, l2y = double(e[2].b) * inv_area;
    const auto gradient = [&](const Plane<float>& pl, double lx, double ly) {
        return float(double(pl.d1) * lx + double(pl.d2) * ly);
    };
    scanrast::detail::Gradients& g = p.gradients;
    p.z_dx = gradient(p.z, l1x, l2x);
    g.q_dx = p.perspective ? gradient(p.q, l1x, l2x) : 0.0f;
    g.q_dy = p.perspective ? gradient(p.q, l1y, l2y) : 0.0f;
    for (int k = 0; k < V; ++k) {
        const std::size_t j = std::size_t(k);
        const Qualifier qual = is_flat<P>(p, k) ? Qualifier::flat : P::varyings[j];
        g.qualifier[j] = qual;
        const float a[3] = {t.v[0][j], t.v[1][j], t.v[2][j]};
        if (qual == Qualifier::flat) {
            p.flat[j] = a[t.provoking];
            p.v[j] = {a[t.provoking], 0.0f, 0.0f};
            g.plane_dx[j] = g.plane_dy[j] = 0.0f;
            continue;
        }
        p.flat[j] = 0.0f;
        const bool smooth = qual == Qualifier::smooth && p.perspective;
        p.v[j] = smooth ? numerator_plane(a, q) : plane_of(a[0], a[1], a[2]);
        g.plane_dx[j] = gradient(p.v[j], l1x, l2x);
        g.plane_dy[j] = gradient(p.v[j], l1y, l2y);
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

// What a band's fragments are tested, blended and stored with, as scalars
// made once per band. The loops keep it in locals: a vector store may
// alias anything in memory, so state read through a pointer would be read
// again after every store.
struct PixelState {
    PixelFormat format;
    bool lanes;          // 8-bit pixels, 4-byte aligned: moved and blended in lanes
    bool bgra;           // lanes: red in the third byte
    bool plain;          // no blending, every channel written: the stored colour is not read
    bool masked;         // some channel not written
    std::uint32_t keep;  // masked: the bytes written, in the format's order
    BlendMode blend;
    ColourMask mask;
    bool depth_test, depth_write;  // depth_test: and the target has depth
    DepthFunc depth_func;
};

inline PixelState pixel_state(const BandTarget& bt, const RasterState& s) {
    PixelState ps;
    ps.format = bt.format;
    ps.lanes = bt.format != PixelFormat::rgba32f && bt.colour_aligned;
    ps.bgra = bt.format == PixelFormat::bgra8;
    ps.plain = s.blend == BlendMode::none && s.colour_mask.all();
    ps.masked = !s.colour_mask.all();
    bool keep[4] = {s.colour_mask.r, s.colour_mask.g, s.colour_mask.b, s.colour_mask.a};
    if (ps.bgra) std::swap(keep[0], keep[2]);
    ps.keep = 0;
    for (int i = 0; i < 4; ++i) ps.keep |= keep[i] ? 0xffu << (8 * i) : 0u;
    ps.blend = s.blend;
    ps.mask = s.colour_mask;
    ps.depth_test = s.depth_test && bt.depth_pixels != nullptr;
    ps.depth_write = s.depth_write;
    ps.depth_func = s.depth_func;
    return ps;
}

// The colour lanes c of the pixels in `m` (from pixel x of the row) into
// the target: blended with what is stored and masked as blend.hpp says.
// RGBA8 and BGRA8 rows whose pixels are 4-byte aligned are moved in lanes
// (the blend equation in float lanes, rounded once); every other target
// pixel by pixel through blend.hpp's write_fragment.
SCANRAST_LANE_INLINE void store_fragment_colour(const PixelState& ps, std::byte* row, int x, bool whole,
                                                const F (&c)[4], M m) {
    if (ps.lanes) {
        auto* p = reinterpret_cast<float*>(row) + x;  // moved as float lanes: any bits
        const F zero = F::set1(0.0f), one = F::set1(1.0f), k = F::set1(255.0f);
        F src[4], out[4];
        SCANRAST_UNROLL
        for (int i = 0; i < 4; ++i) src[i] = simd::min(simd::max(c[i], zero), one);  // NaN as 0
        I stored = I::set1(0);
        if (ps.plain) {
            SCANRAST_UNROLL
            for (int i = 0; i < 4; ++i) out[i] = src[i];
        } else {
            F dst[4];
            stored = simd::as_int(load_lanes(p, m, whole));
            SCANRAST_UNROLL
            for (int i = 0; i < 4; ++i) {
                const I byte = i == 0   ? stored
                               : i == 1 ? stored.shr<8>()
                               : i == 2 ? stored.shr<16>()
                                        : stored.shr<24>();
                dst[i] = unorm8_to_float(byte & I::set1(0xff));
            }
            if (ps.bgra) std::swap(dst[0], dst[2]);
            // The blend equation as src x sf + dst x df (blend.hpp's table), the
            // factors chosen once per vector rather than per channel.
            const F sa = src[3];
            F sf = one, df = zero;
            if (ps.blend == BlendMode::alpha) sf = sa, df = one - sa;
            if (ps.blend == BlendMode::premultiplied) df = one - sa;
            if (ps.blend == BlendMode::additive) df = one;
            const bool multiply = ps.blend == BlendMode::multiply;
            SCANRAST_UNROLL
            for (int i = 0; i < 4; ++i) out[i] = multiply ? src[i] * dst[i] : src[i] * sf + dst[i] * df;
        }
        if (ps.bgra) std::swap(out[0], out[2]);
        // Every factor is at least 0 and src and dst lie in [0, 1], so each
        // result lies in [0, 2]: the saturating packs clamp it to [0, 255].
        I px = simd::pack_rgba8(simd::round_to_int(out[0] * k), simd::round_to_int(out[1] * k),
                                simd::round_to_int(out[2] * k), simd::round_to_int(out[3] * k));
        if (ps.masked) px = (px & I::set1(std::int32_t(ps.keep))) | (stored & I::set1(std::int32_t(~ps.keep)));
        store_lanes(reinterpret_cast<std::uint32_t*>(p), px, m, whole);
        return;
    }
    alignas(64) float cs[4][N];
    SCANRAST_UNROLL
    for (int i = 0; i < 4; ++i) c[i].store(cs[i]);
    const std::uint32_t bits = m.bits();
    const std::size_t bytes = std::size_t(pixel_bytes(ps.format));
    const BlendMode blend = ps.blend;
    const ColourMask mask = ps.mask;
    const auto update = [&]<class Px>(Px px) {
        for (int i = 0; i < N; ++i) {
            if (!(bits >> i & 1u)) continue;
            std::byte* at = row + bytes * std::size_t(x + i);
            px = scanrast::detail::load_unaligned<Px>(at);
            write_fragment(px, glm::vec4(cs[0][i], cs[1][i], cs[2][i], cs[3][i]), blend, mask);
            scanrast::detail::store_unaligned(at, px);
        }
    };
    switch (ps.format) {
        case PixelFormat::rgba8: return update(Rgba8{});
        case PixelFormat::bgra8: return update(Bgra8{});
        case PixelFormat::rgba32f: return update(glm::vec4{});
    }
}

// The fragment function on lanes `active` from pixel x of a row at depth
// z (`in`'s varyings and y set), its output starting as black, nothing
// discarded.
template <class P, int V>
SCANRAST_LANE_INLINE void run_fragment(const typename P::Uniforms& u, FragmentIn<Lanes, V>& in, int x, F z, M active,
                                       FragmentOut<Lanes>& out) {
    in.active = active;
    in.x = F::ramp() + F::set1(float(x) + 0.5f);
    in.z = z;
    SCANRAST_UNROLL
    for (int i = 0; i < 4; ++i) out.colour[i] = F::set1(0.0f);
    out.discard = M::first(0);
    P::template fragment<Lanes>(u, in, out);
}

// The pixels of `cover` from pixel x of a row (fragment input `in`, its y
// set): depth test at depth z, then the varyings (`interpolate(in)` sets
// in.varying and in.inv_q, only where some pixel passed), the fragment
// function, discard, depth write, colour store. Returns the pixels written.
//
// Visibility first (`ids`, the row's triangle ids, not null): the passing
// pixels' depth is written and their id set to `id` instead, for
// shade_visible to shade.
template <class P, int V, class Interpolate>
SCANRAST_LANE_INLINE unsigned shade(const typename P::Uniforms& u, const PixelState& ps, FragmentIn<Lanes, V>& in,
                                    const Rows& r, int x, M cover, F z, Interpolate&& interpolate,
                                    std::int32_t* ids = nullptr, std::int32_t id = -1) {
    M pass = cover;
    const bool whole = blend_whole_vectors && cover.all();
    F stored = z;
    if (ps.depth_test) {
        stored = load_depth(r, x, cover, whole);
        // One instance per program and pass (its size multiplies with each), so
        // the depth function is the state's, chosen per vector.
        pass = pass & depth_pass<depth_func_of_state>(z, stored, ps.depth_func);
        if (!pass.any()) return 0;
    }
    if (ids) {
        if (ps.depth_test && ps.depth_write) store_depth(r, x, z, pass, whole, stored);
        store_ids(ids + x, id, pass);
        return unsigned(std::popcount(pass.bits()));
    }
    interpolate(in);
    FragmentOut<Lanes> out;
    run_fragment<P>(u, in, x, z, pass, out);
    pass = pass & ~out.discard;
    if (!pass.any()) return 0;
    if (ps.depth_test && ps.depth_write) store_depth(r, x, z, pass, whole, stored);
    store_fragment_colour(ps, r.colour, x, whole, out.colour, pass);
    return unsigned(std::popcount(pass.bits()));
}

// in.varying and in.inv_q from the planes' values at the lanes, `at(0)` q's
// and `at(1 + k)` varying k's (not asked for flat varyings).
template <class P, int V, class At>
SCANRAST_LANE_INLINE void interpolate_varyings(const ProgramPlanes<V>& p, const F (&flat)[scanrast::detail::slots(V)],
                                               FragmentIn<Lanes, V>& in, At&& at) {
    in.inv_q = any_smooth<P> && p.perspective ? simd::rcp(at(0)) : F::set1(1.0f);
    SCANRAST_UNROLL
    for (int k = 0; k < V; ++k) {
        const std::size_t j = std::size_t(k);
        if (is_flat<P>(p, k))
            in.varying[j] = flat[j];
        else if (P::varyings[j] == Qualifier::smooth && p.perspective)
            in.varying[j] = at(1 + k) * in.inv_q;
        else
            in.varying[j] = at(1 + k);
    }
}

// The fragment input shared by a triangle's pixels.
template <int V>
SCANRAST_LANE_INLINE void triangle_input(const Triangle& t, const ProgramPlanes<V>& p, FragmentIn<Lanes, V>& in) {
    in.front_facing = t.front_facing;
    in.primitive = t.primitive;
    in.gradients = &p.gradients;
}

// Visibility first (program.hpp's visibility_first): what shade_visible
// needs of a triangle whose fragments it shades, and the pixels' triangle
// ids (the band's DeferredPixels rows, as per-pixel Phong's).
template <int V> struct VisibleTriangle {
    ProgramPlanes<V> planes;
    EdgeFunction e1, e2;  // the barycentrics l1, l2 = E / area
    double inv_area;
    bool front_facing;
    std::uint32_t primitive;
};
template <int V> struct Visibility {
    DeferredPixels* pixels = nullptr;  // null: each fragment shaded as it comes
    std::vector<VisibleTriangle<V>>* triangles = nullptr;
};
template <int V> inline Visibility<V> thread_visibility(const BandTarget& bt) {
    thread_local std::vector<VisibleTriangle<V>> triangles;
    DeferredPixels& d = thread_deferred_pixels();
    d.prepare(bt.clip.y1 - bt.clip.y0, bt.width);
    return {&d, &triangles};
}

// Visibility first, second half: the fragment function for each pixel the
// ids hold, with its triangle's varyings, derivatives and depth there (the
// barycentrics in double at each vector's first pixel, stepped in float
// across it); one call per triangle a vector shows, its lanes active. Then
// the ids are emptied.
template <class P, int V = varying_count_of<P>>
inline void shade_visible(const typename P::Uniforms& u, const PixelState& ps, const BandTarget& bt,
                          const Visibility<V>& vis) {
    constexpr std::size_t S = scanrast::detail::slots(V);
    const std::vector<VisibleTriangle<V>>& tris = *vis.triangles;
    // Each vector's first triangle sets every lane.
    F colour[4] = {F::set1(0.0f), F::set1(0.0f), F::set1(0.0f), F::set1(0.0f)};
    visit_deferred(
        *vis.pixels, bt,
        [&](int py, int x, std::int32_t ti, M mine, bool first) {
            const VisibleTriangle<V>& t = tris[std::size_t(ti)];
            const ProgramPlanes<V>& p = t.planes;
            const auto bary = [&](const EdgeFunction& e) {
                return simd::fmadd(F::ramp(), F::set1(float(double(e.a) * t.inv_area)),
                                   F::set1(float(double(e(x, py)) * t.inv_area)));
            };
            const F l1 = bary(t.e1), l2 = bary(t.e2);
            F flat[S];
            SCANRAST_UNROLL
            for (std::size_t k = 0; k < std::size_t(V); ++k) flat[k] = F::set1(p.flat[k]);
            FragmentIn<Lanes, V> in;
            in.front_facing = t.front_facing;
            in.primitive = t.primitive;
            in.gradients = &p.gradients;
            interpolate_varyings<P>(p, flat, in,
                                    [&](int i) { return plane_at(broadcast(i == 0 ? p.q : p.v[i - 1]), l1, l2); });
            in.y = F::set1(float(py) + 0.5f);
            FragmentOut<Lanes> out;
            run_fragment<P>(u, in, x, simd::clamp01(plane_at(broadcast(p.z), l1, l2)), mine, out);
            SCANRAST_UNROLL
            for (int i = 0; i < 4; ++i)
                colour[i] = first ? out.colour[i] : simd::select(mine, out.colour[i], colour[i]);
        },
        [&](int py, int x, M pixels) {
            store_fragment_colour(ps, rows_at(bt, memory_row(bt.height, py)).colour, x,
                                  blend_whole_vectors && pixels.all(), colour, pixels);
        });
    vis.triangles->clear();
}

// One triangle into the rows of one band: every pixel of its box in lanes
// when its edge values fit int32 (as rasterize_band_impl), else each row's
// exact span (row_span) walked in lanes, every plane stepped along it.
template <class P, int V = varying_count_of<P>>
inline void rasterize(const typename P::Uniforms& u, const Triangle& t, const RasterState& s, const PixelState& state,
                      const BandTarget& bt, ShadeCounts& counts, const Visibility<V>& vis = {}) {
    constexpr std::size_t S = scanrast::detail::slots(V);
    const EdgeSetup setup = edge_setup(t.x, t.y, bt.clip);
    const EdgeFunction(&e)[3] = setup.e;
    const std::int64_t area = setup.area;
    const PixelRect box = setup.box;
    if (area <= 0 || box.empty()) return;
    ProgramPlanes<V> p;
    program_planes<P>(t, e, area, s, p);
    F flat[S];
    SCANRAST_UNROLL
    for (std::size_t k = 0; k < std::size_t(V); ++k) flat[k] = F::set1(p.flat[k]);
    std::int32_t id = -1;  // visibility first: the triangle's index in vis.triangles
    if (vis.pixels) {
        id = std::int32_t(vis.triangles->size());
        vis.triangles->push_back({p, e[1], e[2], 1.0 / double(area), t.front_facing, t.primitive});
    }
    // The row's triangle ids where visibility comes first, its pixels [x0, x1) touched.
    const auto ids_of = [&](int py, int x0, int x1) -> std::int32_t* {
        if (!vis.pixels) return nullptr;
        vis.pixels->touch(py - bt.clip.y0, x0, x1);
        return vis.pixels->row_ids(py - bt.clip.y0);
    };
    if (setup.small()) {
        const PixelState ps = state;
        const F inv_area = F::set1(float(1.0 / double(area)));
        const Plane<F> z = broadcast(p.z), q = broadcast(p.q);
        Plane<F> v[S];
        SCANRAST_UNROLL
        for (std::size_t k = 0; k < std::size_t(V); ++k) v[k] = broadcast(p.v[k]);
        FragmentIn<Lanes, V> in;
        triangle_input(t, p, in);
        std::int32_t step_x[3], step_y[3], row0[3];
        SCANRAST_UNROLL
        for (int i = 0; i < 3; ++i) {
            step_x[i] = std::int32_t(e[i].a), step_y[i] = std::int32_t(e[i].b);
            row0[i] = std::int32_t(e[i](box.x0, box.y0) + e[i].bias);
        }
        const I zero = I::set1(0);
        unsigned passed = 0;
        for (int py = box.y0; py < box.y1; ++py) {
            const std::int32_t dy = py - box.y0;
            const Rows r = rows_at(bt, memory_row(bt.height, py));
            std::int32_t* const ids = ids_of(py, box.x0, box.x1);
            in.y = F::set1(float(py) + 0.5f);
            I ev[3];
            SCANRAST_UNROLL
            for (int i = 0; i < 3; ++i) ev[i] = I::set1(row0[i] + step_y[i] * dy) + I::ramp() * I::set1(step_x[i]);
            for (int x = box.x0; x < box.x1; x += N) {
                const M cover = ((ev[0] | ev[1] | ev[2]) >= zero) & M::first(box.x1 - x);
                if (cover.any()) {
                    const F l1 = simd::to_float(ev[1] - I::set1(std::int32_t(e[1].bias))) * inv_area;
                    const F l2 = simd::to_float(ev[2] - I::set1(std::int32_t(e[2].bias))) * inv_area;
                    counts.fragments += unsigned(std::popcount(cover.bits()));
                    passed += shade<P>(
                        u, ps, in, r, x, cover, simd::clamp01(plane_at(z, l1, l2)), [&](FragmentIn<Lanes, V>& f) {
                            interpolate_varyings<P>(p, flat, f,
                                                    [&](int i) { return plane_at(i == 0 ? q : v[i - 1], l1, l2); });
                        }, ids, id);
                }
                SCANRAST_UNROLL
                for (int i = 0; i < 3; ++i) ev[i] = ev[i] + I::set1(step_x[i] * N);
            }
        }
        counts.passed += passed;
        return;
    }
    // Spans: z, q and each varying evaluated in double at the span's first
    // pixel (as shade_spans), then stepped by its gradient per pixel.
    constexpr std::size_t A = 2 + std::size_t(V);  // z, q, the varyings
    const double inv = 1.0 / double(area);
    float step[A];
    step[0] = p.z_dx, step[1] = p.gradients.q_dx;
    for (int k = 0; k < V; ++k) step[2 + k] = p.gradients.plane_dx[k];
    for_each_span(span_setup(e, box), [&](const Span& span) {
        // The span's state in locals: for_each_span's lambda is a function of
        // its own, which reads what it captured through pointers.
        const PixelState ps = state;
        const ProgramPlanes<V> lp = p;
        const Rows r = rows_at(bt, memory_row(bt.height, span.y));
        std::int32_t* const ids = ids_of(span.y, span.x0, span.x1);
        const double l1 = double(e[1](span.x0, span.y)) * inv, l2 = double(e[2](span.x0, span.y)) * inv;
        const auto start = [&](const Plane<float>& pl) {
            return float(double(pl.base) + l1 * double(pl.d1) + l2 * double(pl.d2));
        };
        F at[A], dx[A], lflat[S];
        at[0] = F::set1(start(lp.z)), at[1] = F::set1(start(lp.q));
        SCANRAST_UNROLL
        for (int k = 0; k < V; ++k) at[2 + k] = F::set1(start(lp.v[k]));
        SCANRAST_UNROLL
        for (std::size_t a = 0; a < A; ++a) dx[a] = F::set1(step[a]);
        SCANRAST_UNROLL
        for (std::size_t k = 0; k < std::size_t(V); ++k) lflat[k] = flat[k];
        FragmentIn<Lanes, V> in;
        triangle_input(t, lp, in);
        in.y = F::set1(float(span.y) + 0.5f);
        counts.fragments += std::uint64_t(span.x1 - span.x0);
        // Vectors start at pixels whose address is a multiple of the vector's
        // size (as shade_spans): no store splits a cache line.
        const int bytes = pixel_bytes(ps.format);
        const int lead = int(reinterpret_cast<std::uintptr_t>(r.colour + std::ptrdiff_t(span.x0) * bytes) /
                             std::uintptr_t(bytes) % unsigned(N));
        const F lanes = F::set1(float(N));
        F k = F::ramp() - F::set1(float(lead));  // each lane's distance from the span's first pixel
        M cover = M::first(span.x1 - span.x0 + lead) & ~M::first(lead);
        unsigned passed = 0;
        for (int x = span.x0 - lead; x < span.x1; x += N, k = k + lanes, cover = M::first(span.x1 - x))
            passed += shade<P>(
                u, ps, in, r, x, cover, simd::clamp01(simd::fmadd(k, dx[0], at[0])), [&](FragmentIn<Lanes, V>& f) {
                    interpolate_varyings<P>(lp, lflat, f, [&](int i) { return simd::fmadd(k, dx[1 + i], at[1 + i]); });
                }, ids, id);
        counts.passed += passed;
    });
}

// A folded clipped polygon (see FoldedPolygon), pixel by pixel as the
// reference draws it: each covered pixel in lane 0 of its piece.
template <class P>
inline void rasterize_folded(const typename P::Uniforms& u, const FoldedPolygon& f, const Triangle& attrs,
                             const RasterState& s, const PixelState& ps, const BandTarget& bt, ShadeCounts& counts) {
    constexpr int V = varying_count_of<P>;
    constexpr std::size_t S = scanrast::detail::slots(V);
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
        F flat[S];
        for (std::size_t k = 0; k < std::size_t(V); ++k) flat[k] = F::set1(p.flat[k]);
        const float l1 = float(double(e[1](px, py)) / double(piece.area)),
                    l2 = float(double(e[2](px, py)) / double(piece.area));
        const auto at = [&](const Plane<float>& pl) { return plane_at(broadcast(pl), F::set1(l1), F::set1(l2)); };
        FragmentIn<Lanes, V> in;
        triangle_input(t, p, in);
        in.y = F::set1(float(py) + 0.5f);
        ++counts.fragments;
        counts.passed +=
            shade<P>(u, ps, in, rows_at(bt, memory_row(bt.height, py)), px, M::first(1), simd::clamp01(at(p.z)),
                     [&](FragmentIn<Lanes, V>& fi) {
                         interpolate_varyings<P>(p, flat, fi, [&](int i) { return at(i == 0 ? p.q : p.v[i - 1]); });
                     });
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
    const PixelState ps = pixel_state(bt, draw.raster);
    // Unblended, with the program's promise: visibility first.
    const Visibility<V> vis = ps.blend == BlendMode::none && scanrast::detail::visibility_first<P>(u)
                                  ? thread_visibility<V>(bt)
                                  : Visibility<V>{};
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
            if (vis.pixels) shade_visible<P>(u, ps, bt, vis);  // drawn before it, shaded before it
            rasterize_folded<P>(u, ch.folds[rec.v[0]], t, draw.raster, ps, bt, counts);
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
        rasterize<P>(u, t, draw.raster, ps, bt, counts, vis);
    }
    if (vis.pixels) shade_visible<P>(u, ps, bt, vis);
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
    for (int k = 0; k < V; ++k) in.varying[std::size_t(k)] = F::set1(f.varying[std::size_t(k)]);
    in.gradients = &f.gradients;
    in.inv_q = F::set1(f.inv_q);
    in.x = F::set1(f.x), in.y = F::set1(f.y), in.z = F::set1(f.z);
    in.front_facing = f.front_facing;
    in.primitive = f.primitive;
    in.active = simd::M::first(1);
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
