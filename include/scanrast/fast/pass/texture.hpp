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

// The texel index along one axis of `size` texels for integer-valued c
// (|c| < 2^22), as detail::wrap_texel; -1 or `size` where the border shows.
SCANRAST_LANE_INLINE I wrap_lanes(Wrap wrap, F c, int size) {
    const F n = F::set1(float(size));
    switch (wrap) {
        case Wrap::repeat: {
            F r = c - simd::floor(c * F::set1(1.0f / float(size))) * n;  // c mod size, then set right at the ends
            r = simd::select(r < F::set1(0.0f), r + n, r);
            r = simd::select(r >= n, r - n, r);
            return simd::truncate_to_int(r);
        }
        case Wrap::mirrored_repeat: {
            const F n2 = F::set1(2.0f * float(size));
            F r = c - simd::floor(c * F::set1(0.5f / float(size))) * n2;
            r = simd::select(r < F::set1(0.0f), r + n2, r);
            r = simd::select(r >= n2, r - n2, r);
            const I a = simd::truncate_to_int(r) - I::set1(size);
            const I mirror = simd::as_int(simd::select(a >= I::set1(0), simd::as_float(a),
                                                       simd::as_float(I::set1(-1) - a)));  // a, or -(1 + a)
            return I::set1(size - 1) - mirror;
        }
        case Wrap::clamp_to_border: return simd::truncate_to_int(simd::min(simd::max(c, F::set1(-1.0f)), n));
        case Wrap::clamp_to_edge: break;
    }
    return simd::truncate_to_int(simd::min(simd::max(c, F::set1(0.0f)), F::set1(float(size - 1))));
}

// One level's filtered colour at (s, t) for the lanes of `m`: bilinear
// where `linear`, else the nearest texel (the same four taps, weights 1, 0).
SCANRAST_LANE_INLINE void filter_level(const Texture& tex, int level, const Sampler& sm, F s, F t, M linear, M m,
                                       F (&out)[4]) {
    const detail::TextureLevel& l = tex.level_at(level);
    const F u = s * F::set1(float(l.width)), v = t * F::set1(float(l.height));
    // Clamp modes: clamped to [-1, size + 1] first, as safe_texel_coordinate.
    const auto safe = [](F c, Wrap w, int size) {
        if (w == Wrap::repeat || w == Wrap::mirrored_repeat) return c;
        return simd::min(simd::max(c, F::set1(-1.0f)), F::set1(float(size) + 1.0f));
    };
    const F x = safe(u, sm.wrap_s, l.width) - simd::select(linear, F::set1(0.5f), F::set1(0.0f));
    const F y = safe(v, sm.wrap_t, l.height) - simd::select(linear, F::set1(0.5f), F::set1(0.0f));
    const F fx = simd::floor(x), fy = simd::floor(y);
    const F alpha = simd::select(linear, x - fx, F::set1(0.0f)), beta = simd::select(linear, y - fy, F::set1(0.0f));
    const I i0 = wrap_lanes(sm.wrap_s, fx, l.width), i1 = wrap_lanes(sm.wrap_s, fx + F::set1(1.0f), l.width);
    const I j0 = wrap_lanes(sm.wrap_t, fy, l.height), j1 = wrap_lanes(sm.wrap_t, fy + F::set1(1.0f), l.height);
    const I w = I::set1(l.width), h = I::set1(l.height), zero = I::set1(0);
    const auto inside = [&](I i, I j) { return (i >= zero) & ~(i >= w) & (j >= zero) & ~(j >= h) & m; };
    const glm::vec4 border = detail::border_of(tex, sm);
    const auto* texels = reinterpret_cast<const std::int32_t*>(l.rgba8.data());
    const F one = F::set1(1.0f);
    const F weight[4] = {(one - alpha) * (one - beta), alpha * (one - beta), (one - alpha) * beta, alpha * beta};
    const I is[4] = {i0, i1, i0, i1}, js[4] = {j0, j0, j1, j1};
    SCANRAST_UNROLL
    for (int k = 0; k < 4; ++k) {
        const M in = inside(is[k], js[k]);
        const I index = simd::as_int(simd::select(in, simd::as_float(js[k] * w + is[k]), simd::as_float(zero)));
        const I texel = I::gather(texels, index);
        SCANRAST_UNROLL
        for (int c = 0; c < 4; ++c) {
            const I byte = c == 0 ? texel : c == 1 ? texel.shr<8>() : c == 2 ? texel.shr<16>() : texel.shr<24>();
            const F value = simd::select(in, program_detail::unorm8_to_float(byte & I::set1(0xff)), F::set1(border[c]));
            out[c] = k == 0 ? weight[0] * value : out[c] + weight[k] * value;
        }
    }
}

}  // namespace texture_detail

// GLSL's textureGrad in lanes: texture `tex` through sampler `sm` at
// (s, t), with the texture coordinates' derivatives per pixel in x and y
// (from ddx, ddy), into out (RGBA, float; RGBA8 texels as byte / 255).
SCANRAST_LANE_INLINE void sample_grad(const Texture& tex, const Sampler& sm, simd::F s, simd::F t, simd::F ds_dx,
                                      simd::F dt_dx, simd::F ds_dy, simd::F dt_dy, simd::F (&out)[4]) {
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
        const F rho = simd::max(simd::sqrt(ax * ax + bx * bx), simd::sqrt(ay * ay + by * by));
        scalar = scalar | ~simd::is_finite(rho) | (rho > F::set1(1e30f));
        // lambda = log2(rho) + bias, clamped as detail::clamp_lod (rho = 0: min_lod).
        const float bias =
            std::clamp(sm.lod_bias == sm.lod_bias ? sm.lod_bias : 0.0f, -max_texture_lod_bias, max_texture_lod_bias);
        const float lo = sm.min_lod == sm.min_lod ? sm.min_lod : -1000.0f;
        const float hi = sm.max_lod == sm.max_lod ? sm.max_lod : 1000.0f;
        const M zero_rho = rho == F::set1(0.0f);
        lambda = simd::log2(simd::select(zero_rho, F::set1(1.0f), rho)) + F::set1(bias);
        lambda = simd::select(zero_rho, F::set1(lo), lambda);
        lambda = simd::min(simd::max(lambda, F::set1(lo)), F::set1(hi));
    }
    SCANRAST_UNROLL
    for (int c = 0; c < 4; ++c) out[c] = F::set1(0.0f);
    const M gathered = ~scalar;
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
        // The lanes of each level present, a level at a time (neighbouring
        // pixels mostly share theirs).
        const auto accumulate = [&](M lanes_of, I base_level, F weight) {
            M left = lanes_of;
            alignas(64) std::int32_t lv[N];
            base_level.store(lv);
            while (left.any()) {
                const int first = std::countr_zero(left.bits());
                const int level = lv[first];
                const M these = left & (base_level >= I::set1(level)) & (I::set1(level) >= base_level);
                F c[4];
                filter_level(tex, level, sm, s, t, linear, these, c);
                SCANRAST_UNROLL
                for (int k = 0; k < 4; ++k) out[k] = simd::select(these, out[k] + weight * c[k], out[k]);
                left = left & ~these;
            }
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
                       ddy(in, k), ddy(in, k + 1), out);
}

// How the built-in lighting's fragments end (programs/gouraud.hpp,
// phong.hpp): GL_MODULATE by Pipeline::texture at varyings k and k + 1,
// then the alpha test (Pipeline::alpha_cutoff: alpha below it discarded).
template <int V>
SCANRAST_LANE_INLINE void modulate_and_test(const VertexUniforms& v, const FragmentIn<Lanes, V>& in, int k,
                                            FragmentOut<Lanes>& out) {
    if (v.texture != nullptr) {
        simd::F texel[4];
        sample(*v.texture, v.sampler, in, k, texel);
        SCANRAST_UNROLL
        for (int c = 0; c < 4; ++c) out.colour[c] = out.colour[c] * texel[c];
    }
    if (v.alpha_cutoff > 0.0f) out.discard = out.discard | (out.colour[3] < simd::F::set1(v.alpha_cutoff));
}

}  // namespace scanrast::fast::SCANRAST_PASS_NS
