// Texture sampling in one pass's lanes, for fragment programs: GL's level
// of detail from the analytic derivatives (rho, texture.hpp), the level and
// texel coordinates per lane, the four texels of the bilinear footprint
// gathered and weighted in float lanes, trilinear between two levels. Each
// lane computes what the reference's sample_grad computes (texture.hpp),
// the footprint in float instead of double. Lanes the gathers do not cover
// are sampled one at a time by the reference: sRGB and RGBA32F textures,
// anisotropic sampling, coordinates beyond 2^22 texels or not finite. The
// width-1 pass (which the reference path runs programs in) samples every
// lane so, so that the reference path's texels are the reference's.
// No include guard: compiled once per pass (see fast/foreach_pass.hpp).
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS {
namespace lanes {

namespace texture_detail {
using simd::F;
using simd::I;
using simd::M;
constexpr int N = simd::width;

// log2(x) for finite x > 0, for the level of detail: simd::log2's series in
// s = (m - 1) / (m + 1), the quotient from a reciprocal estimate refined
// once (no division on the way to the level; relative error about 1e-7,
// far below what moves a level or a trilinear weight), four terms (the next
// is below 1e-8). A subnormal x comes out near -126, still magnified.
SCANRAST_LANE_INLINE F lod_log2(F x) {
    const I bits = simd::as_int(x);
    const I e = (bits.shr<23>() & I::set1(0xff)) - I::set1(127);
    F m = simd::as_float((bits & I::set1(0x007fffff)) | I::set1(0x3f800000));  // [1, 2)
    const M big = m > F::set1(1.41421356f);
    m = simd::select(big, m * F::set1(0.5f), m);
    const F ef = simd::to_float(e) + simd::select(big, F::set1(1.0f), F::set1(0.0f));
    const F d = m + F::set1(1.0f);
    F r = simd::rcp_estimate(d);
    r = r * simd::fmadd(F::set1(-1.0f) * d, r, F::set1(2.0f));  // Newton: r (2 - d r)
    const F q = (m - F::set1(1.0f)) * r, q2 = q * q;
    F p = F::set1(2.0f / 7.0f);
    p = simd::fmadd(p, q2, F::set1(2.0f / 5.0f));
    p = simd::fmadd(p, q2, F::set1(2.0f / 3.0f));
    p = simd::fmadd(p, q2, F::set1(2.0f));
    return simd::fmadd(p * q, F::set1(1.44269504f), ef);
}

// One axis of the level each lane reads: its size in texels (as int and
// float) and the reciprocal the wrap reduces by, exactly as the scalar
// wrap's float(1 / size).
struct Axis {
    I size;
    F n, inv_n;
};
SCANRAST_LANE_INLINE Axis axis(I size) {
    const F n = simd::to_float(size);
    return {size, n, F::set1(1.0f) / n};
}
SCANRAST_LANE_INLINE Axis axis(int size) {
    return {I::set1(size), F::set1(float(size)), F::set1(1.0f / float(size))};
}

// The texel index along one axis for integer-valued c (|c| < 2^22), as
// detail::wrap_texel; -1 or `size` where the border shows. `pow2`: the
// size is a power of two, so repeat is c mod size in two's complement.
SCANRAST_LANE_INLINE I wrap_lanes(Wrap wrap, F c, const Axis& a, bool pow2) {
    switch (wrap) {
        case Wrap::repeat: {
            if (pow2) return simd::truncate_to_int(c) & (a.size - I::set1(1));
            F r = c - simd::floor(c * a.inv_n) * a.n;  // c mod size, then set right at the ends
            r = simd::select(r < F::set1(0.0f), r + a.n, r);
            r = simd::select(r >= a.n, r - a.n, r);
            return simd::truncate_to_int(r);
        }
        case Wrap::mirrored_repeat: {
            const F n2 = a.n + a.n;
            F r = c - simd::floor(c * (F::set1(0.5f) * a.inv_n)) * n2;
            r = simd::select(r < F::set1(0.0f), r + n2, r);
            r = simd::select(r >= n2, r - n2, r);
            const I m = simd::truncate_to_int(r) - a.size;
            const I mirror = simd::as_int(simd::select(m >= I::set1(0), simd::as_float(m),
                                                       simd::as_float(I::set1(-1) - m)));  // m, or -(1 + m)
            return a.size - I::set1(1) - mirror;
        }
        case Wrap::clamp_to_border: return simd::truncate_to_int(simd::min(simd::max(c, F::set1(-1.0f)), a.n));
        case Wrap::clamp_to_edge: break;
    }
    return simd::truncate_to_int(simd::min(simd::max(c, F::set1(0.0f)), a.n - F::set1(1.0f)));
}

// The filtered colour at (s, t), for the lanes of `m`, of the level each
// lane reads: `level` (one level for all of them where `uniform`, else a
// level per lane, their sizes and places gathered from the texture's
// tables). Bilinear where `linear`, else the nearest texel (the same four
// taps, weights 1, 0). Texels are weighted as bytes and divided by 255
// once.
SCANRAST_LANE_INLINE void filter_levels(const Texture& tex, I level, bool uniform, const Sampler& sm, F s, F t,
                                        M linear, M m, F (&out)[4]) {
    I offset;
    Axis ax, ay;
    if (uniform) {
        alignas(64) std::int32_t lv[N];
        level.store(lv);
        const detail::TextureLevel& l = tex.level_at(lv[std::countr_zero(m.bits())]);
        ax = axis(l.width), ay = axis(l.height), offset = I::set1(std::int32_t(l.offset));
    } else {
        const detail::LevelGeometry& g = tex.level_geometry();
        ax = axis(I::gather(g.width.data(), level)), ay = axis(I::gather(g.height.data(), level));
        offset = I::gather(g.offset.data(), level);
    }
    // Clamp modes: clamped to [-1, size + 1] first, as safe_texel_coordinate.
    const auto safe = [](F c, Wrap w, const Axis& a) {
        if (w == Wrap::repeat || w == Wrap::mirrored_repeat) return c;
        return simd::min(simd::max(c, F::set1(-1.0f)), a.n + F::set1(1.0f));
    };
    const F half = simd::select(linear, F::set1(0.5f), F::set1(0.0f));
    const F x = safe(s * ax.n, sm.wrap_s, ax) - half, y = safe(t * ay.n, sm.wrap_t, ay) - half;
    const F fx = simd::floor(x), fy = simd::floor(y);
    const F alpha = simd::select(linear, x - fx, F::set1(0.0f)), beta = simd::select(linear, y - fy, F::set1(0.0f));
    const bool pow2 = tex.level_geometry().power_of_two;
    const I i0 = wrap_lanes(sm.wrap_s, fx, ax, pow2), i1 = wrap_lanes(sm.wrap_s, fx + F::set1(1.0f), ax, pow2);
    const I j0 = wrap_lanes(sm.wrap_t, fy, ay, pow2), j1 = wrap_lanes(sm.wrap_t, fy + F::set1(1.0f), ay, pow2);
    const auto* texels = reinterpret_cast<const std::int32_t*>(tex.rgba8_levels());
    const F one = F::set1(1.0f), unorm = F::set1(1.0f / 255.0f);
    const F weight[4] = {(one - alpha) * (one - beta), alpha * (one - beta), (one - alpha) * beta, alpha * beta};
    const I is[4] = {i0, i1, i0, i1}, js[4] = {j0, j0, j1, j1};
    const I zero = I::set1(0), mask = I::set1(0xff);
    // Only clamp_to_border reaches outside a level: the others' taps are all texels.
    const bool border = sm.wrap_s == Wrap::clamp_to_border || sm.wrap_t == Wrap::clamp_to_border;
    const glm::vec4 border_colour = detail::border_of(tex, sm);
    // An opaque texture's alpha is 1 wherever no border shows: not unpacked.
    const int channels = tex.level_geometry().opaque && !border ? 3 : 4;
    if (channels == 3) out[3] = F::set1(255.0f);
    const int taps = linear.any() ? 4 : 1;  // nearest everywhere: the first tap, weight 1
    SCANRAST_UNROLL
    for (int k = 0; k < 4; ++k) {
        if (k >= taps) continue;  // (not break: the loop stays one clang can unroll)
        M in = m;
        if (border) in = in & (is[k] >= zero) & ~(is[k] >= ax.size) & (js[k] >= zero) & ~(js[k] >= ay.size);
        const I index = offset + js[k] * ax.size + is[k];
        const I texel = I::gather(texels, simd::as_int(simd::select(in, simd::as_float(index), simd::as_float(zero))));
        SCANRAST_UNROLL
        for (int c = 0; c < 4; ++c) {
            if (c >= channels) continue;
            const I byte = c == 0 ? texel : c == 1 ? texel.shr<8>() : c == 2 ? texel.shr<16>() : texel.shr<24>();
            F value = simd::to_float(byte & mask);
            if (border) value = simd::select(in, value, F::set1(255.0f * border_colour[c]));
            out[c] = k == 0 ? weight[0] * value : simd::fmadd(weight[k], value, out[c]);
        }
    }
    // x / 255 as the division rounds it where x is a byte (nearest: a
    // texel exactly as the reference reads it), one correction step after
    // the product by 1/255 (as unorm8_to_float).
    SCANRAST_UNROLL
    for (int c = 0; c < 4; ++c) {
        const F r = out[c] * unorm;
        out[c] = simd::fmadd(simd::fmadd(F::set1(-255.0f), r, out[c]), unorm, r);
    }
}

}  // namespace texture_detail

// GLSL's textureGrad in lanes: texture `tex` through sampler `sm` at
// (s, t), with the texture coordinates' derivatives per pixel in x and y
// (from ddx, ddy), into out (RGBA, float; RGBA8 texels as byte / 255).
// Only the lanes of `active` are sampled (the others read 0).
SCANRAST_LANE_INLINE void sample_grad(const Texture& tex, const Sampler& sm, simd::F s, simd::F t, simd::F ds_dx,
                                      simd::F dt_dx, simd::F ds_dy, simd::F dt_dy, simd::F (&out)[4],
                                      simd::M active = simd::M::first(simd::width)) {
    using simd::F;
    using simd::I;
    using simd::M;
    using namespace texture_detail;
    M scalar = M::first(N);  // the lanes the reference samples
    const bool lanes_ok = N > 1 && tex.format() == TextureFormat::rgba8 && !tex.srgb() && sm.max_anisotropy < 2.0f;
    F lambda = F::set1(0.0f);
    if (lanes_ok) {
        const F limit = F::set1(4194304.0f);  // 2^22: floor, wrap and index stay exact in float and int32
        const F u = s * F::set1(float(tex.width())), v = t * F::set1(float(tex.height()));
        scalar = ~(simd::abs(u) < limit) | ~(simd::abs(v) < limit);  // NaN and infinities included
        // GL's rho: the longer of the two footprint edges in texels (NaN components as 0).
        const auto texels = [](F d, int size) { return simd::select(d == d, d, F::set1(0.0f)) * F::set1(float(size)); };
        const F ax = texels(ds_dx, tex.width()), bx = texels(dt_dx, tex.height());
        const F ay = texels(ds_dy, tex.width()), by = texels(dt_dy, tex.height());
        // rho squared (no square roots on the way to the level): log2(rho) = log2(rho^2) / 2.
        const F rho2 = simd::max(ax * ax + bx * bx, ay * ay + by * by);
        scalar = scalar | ~simd::is_finite(rho2) | (rho2 > F::set1(1e30f));
        // lambda = log2(rho) + bias, clamped as detail::clamp_lod (rho = 0: min_lod).
        const float bias =
            std::clamp(sm.lod_bias == sm.lod_bias ? sm.lod_bias : 0.0f, -max_texture_lod_bias, max_texture_lod_bias);
        const float lo = sm.min_lod == sm.min_lod ? sm.min_lod : -1000.0f;
        const float hi = sm.max_lod == sm.max_lod ? sm.max_lod : 1000.0f;
        const M zero_rho = rho2 == F::set1(0.0f);
        lambda = simd::fmadd(lod_log2(simd::select(zero_rho, F::set1(1.0f), rho2)), F::set1(0.5f), F::set1(bias));
        lambda = simd::select(zero_rho, F::set1(lo), lambda);
        lambda = simd::min(simd::max(lambda, F::set1(lo)), F::set1(hi));
    }
    SCANRAST_UNROLL
    for (int c = 0; c < 4; ++c) out[c] = F::set1(0.0f);
    scalar = scalar & active;  // helper lanes (outside the triangle, say) may hold any coordinates
    const M gathered = ~scalar & active;
    if (gathered.any()) {
        // Each lane's two taps (level, weight): magnified lanes take level 0
        // with the mag filter; the min filter's level(s) as GL selects them.
        const int q = tex.levels() - 1;
        const M mag = lambda <= F::set1(0.0f);
        const bool min_linear = detail::texel_linear(sm.min_filter);
        const M linear = simd::select(mag, F::set1(sm.mag_filter == Filter::linear ? 1.0f : 0.0f),
                                      F::set1(min_linear ? 1.0f : 0.0f)) > F::set1(0.5f);
        I level0 = I::set1(0);
        F frac = F::set1(0.0f);
        switch (sm.min_filter) {
            case Filter::nearest_mipmap_nearest:
            case Filter::linear_mipmap_nearest: {
                const F x = lambda + F::set1(0.5f), fl = simd::floor(x);
                F level = simd::select(fl == x, fl - F::set1(1.0f), fl);  // ceil(lambda + 1/2) - 1
                level = simd::select(lambda <= F::set1(0.5f), F::set1(0.0f), level);
                level = simd::min(level, F::set1(float(q)));
                level0 = simd::truncate_to_int(level);
                break;
            }
            case Filter::nearest_mipmap_linear:
            case Filter::linear_mipmap_linear: {
                const M top = lambda >= F::set1(float(q));
                const F d1 = simd::floor(simd::min(lambda, F::set1(float(q))));
                frac = simd::select(top, F::set1(0.0f), lambda - d1);
                level0 = simd::truncate_to_int(simd::select(top, F::set1(float(q)), d1));
                break;
            }
            case Filter::nearest:
            case Filter::linear: break;
        }
        level0 = simd::as_int(simd::select(mag, simd::as_float(I::set1(0)), simd::as_float(level0)));
        frac = simd::select(mag, F::set1(0.0f), frac);
        const M second = gathered & (frac > F::set1(0.0f));
        // One pass per level of the filter (two for trilinear), each lane at
        // its own level: one level for the vector where its lanes agree
        // (neighbouring pixels mostly do), else gathered per lane.
        const auto accumulate = [&](M lanes_of, I lane_level, F weight) {
            alignas(64) std::int32_t lv[N];
            lane_level.store(lv);
            const I first = I::set1(lv[std::countr_zero(lanes_of.bits())]);
            const bool uniform = (lanes_of & ~((lane_level >= first) & (first >= lane_level))).bits() == 0;
            F c[4];
            filter_levels(tex, lane_level, uniform, sm, s, t, linear, lanes_of, c);
            SCANRAST_UNROLL
            for (int k = 0; k < 4; ++k) out[k] = simd::select(lanes_of, simd::fmadd(weight, c[k], out[k]), out[k]);
        };
        accumulate(gathered, level0, F::set1(1.0f) - frac);
        if (second.any()) accumulate(second, level0 + I::set1(1), frac);
    }
    if (!scalar.any()) return;
    alignas(64) float ls[N], lt[N], lsx[N], ltx[N], lsy[N], lty[N], o[4][N];
    s.store(ls), t.store(lt), ds_dx.store(lsx), dt_dx.store(ltx), ds_dy.store(lsy), dt_dy.store(lty);
    SCANRAST_UNROLL
    for (int c = 0; c < 4; ++c) out[c].store(o[c]);
    const std::uint32_t bits = scalar.bits();
    for (int i = 0; i < N; ++i) {
        if (!(bits >> i & 1u)) continue;
        const glm::vec4 r = scanrast::sample_grad(tex, sm, {ls[i], lt[i]}, {lsx[i], ltx[i]}, {lsy[i], lty[i]});
        for (int c = 0; c < 4; ++c) o[c][i] = r[c];
    }
    SCANRAST_UNROLL
    for (int c = 0; c < 4; ++c) out[c] = F::load(o[c]);
}

}  // namespace lanes

// A texture sampled at varyings k (s) and k + 1 (t) of a fragment, with
// their exact derivatives: GLSL's texture(sampler, uv).
template <int V>
SCANRAST_LANE_INLINE void sample(const Texture& tex, const Sampler& sm, const FragmentIn<Lanes, V>& in, int k,
                                 simd::F (&out)[4]) {
    lanes::sample_grad(tex, sm, in.varying[std::size_t(k)], in.varying[std::size_t(k) + 1], ddx(in, k), ddx(in, k + 1),
                       ddy(in, k), ddy(in, k + 1), out, in.active);
}

// GL_MODULATE by Pipeline::texture at varyings k and k + 1. Not inlined:
// the sampler's registers and stack would weigh on every untextured draw
// of the built-in programs (a third of the blend scene's time).
template <int V>
[[gnu::noinline, gnu::cold]] inline void modulate(const VertexUniforms& v, const FragmentIn<Lanes, V>& in, int k,
                                       FragmentOut<Lanes>& out) {
    simd::F texel[4];
    sample(*v.texture, v.sampler, in, k, texel);
    SCANRAST_UNROLL
    for (int c = 0; c < 4; ++c) out.colour[c] = out.colour[c] * texel[c];
}

// How the built-in lighting's fragments end (programs/gouraud.hpp,
// phong.hpp): the texture, then the alpha test (Pipeline::alpha_cutoff:
// alpha below it discarded).
template <int V>
SCANRAST_LANE_INLINE void modulate_and_test(const VertexUniforms& v, const FragmentIn<Lanes, V>& in, int k,
                                            FragmentOut<Lanes>& out) {
    if (v.texture != nullptr) modulate(v, in, k, out);
    if (v.alpha_cutoff > 0.0f) out.discard = out.discard | (out.colour[3] < simd::F::set1(v.alpha_cutoff));
}

}  // namespace scanrast::fast::SCANRAST_PASS_NS
