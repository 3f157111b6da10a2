// The fast path's vertex stage in one pass's lanes: batches of simd::width
// vertices in structure-of-arrays form through transform, lighting (every
// light type, both models, pow in lanes), perspective divide, snapping and
// outcodes. Positions, snapped coordinates and outcodes are bit-identical
// to the reference (transform_point, snap_to_fixed, outcode): the same
// exact double arithmetic, in lanes. Colours agree with the reference
// within the error of simd::pow.
// No include guard: compiled once per pass (see fast/foreach_pass.hpp).
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS {
namespace lanes {
using simd::F;
using simd::M;

// The lighting equations of lighting.hpp over lanes (see there for each
// term), for K batches at once: each step is done for every batch before
// the next, so that K independent dependency chains (a light's is a few
// hundred cycles deep: square roots, reciprocals, pow) run side by side.
template <std::size_t K>
inline void illuminate(const VertexUniforms& u, const V3 (&p)[K], const V3 (&n)[K], V3 (&out)[K]) {
    const Material& m = u.material;
    const F zero = F::set1(0.0f), one = F::set1(1.0f), shininess = F::set1(m.shininess);
    V3 c[K], view[K];
    SCANRAST_UNROLL
    for (std::size_t j = 0; j < K; ++j) {
        c[j] = splat(emission_and_global_ambient(m, u.global_ambient));
        view[j] = {zero - p[j].x, zero - p[j].y, zero - p[j].z};
    }
    unit_or_zero(view);
    SCANRAST_UNROLL
    for (std::size_t j = 0; j < K; ++j)  // the eye itself: look along +z
        view[j].z = simd::select(dot(view[j], view[j]) == zero, one, view[j].z);
    for (const PreparedLight& light : u.lights_prepared) {
        V3 l[K];
        F k[K];  // attenuation x spot
        if (light.directional) {
            SCANRAST_UNROLL
            for (std::size_t j = 0; j < K; ++j) l[j] = splat(light.direction), k[j] = one;
        } else {
            V3 towards[K];
            F d2[K], d[K];
            bool ordinary = true;
            SCANRAST_UNROLL
            for (std::size_t j = 0; j < K; ++j) {
                towards[j] = splat(light.position) - p[j];
                d2[j] = dot(towards[j], towards[j]);
                ordinary = ordinary && ((d2[j] > F::set1(1e-30f)) & (d2[j] < F::set1(1e30f))).all();
            }
            SCANRAST_UNROLL
            for (std::size_t j = 0; j < K; ++j) {
                if (ordinary) {  // the common case: 1 / d from one rsqrt, and d = d^2 / d
                    const F inv_d = simd::rsqrt(d2[j]);
                    d[j] = d2[j] * inv_d;
                    l[j] = towards[j] * inv_d;
                } else {
                    const M ok = d2[j] > zero;
                    d[j] = simd::sqrt(d2[j]);
                    l[j] = towards[j] * simd::select(ok, simd::rcp(simd::select(ok, d[j], one)), zero);
                }
            }
            const Attenuation& a = light.attenuation;
            SCANRAST_UNROLL
            for (std::size_t j = 0; j < K; ++j)
                k[j] = simd::rcp(
                    simd::fmadd(simd::fmadd(F::set1(a.quadratic), d[j], F::set1(a.linear)), d[j], F::set1(a.constant)));
            if (light.spot) {
                SCANRAST_UNROLL
                for (std::size_t j = 0; j < K; ++j) {
                    const F cos_angle = zero - dot(l[j], splat(light.axis));
                    const M inside = cos_angle >= F::set1(light.cos_cutoff);
                    k[j] =
                        k[j] *
                        simd::select(inside, simd::pow(simd::max(cos_angle, zero), F::set1(light.spot_exponent)), zero);
                }
            }
        }
        F n_dot_l[K], spec_base[K];
        SCANRAST_UNROLL
        for (std::size_t j = 0; j < K; ++j) n_dot_l[j] = dot(n[j], l[j]);
        if (u.model == LightingModel::phong) {
            SCANRAST_UNROLL
            for (std::size_t j = 0; j < K; ++j) {
                const V3 r = n[j] * (F::set1(2.0f) * n_dot_l[j]) - l[j];  // mirror direction
                spec_base[j] = simd::max(dot(view[j], r), zero);
            }
        } else {
            V3 h[K];  // Blinn's half vector
            SCANRAST_UNROLL
            for (std::size_t j = 0; j < K; ++j) h[j] = l[j] + view[j];
            unit_or_zero(h);
            SCANRAST_UNROLL
            for (std::size_t j = 0; j < K; ++j) spec_base[j] = simd::max(dot(n[j], h[j]), zero);
        }
        const glm::vec3 &ka = light.ka, &kd = light.kd, &ks = light.ks;
        SCANRAST_UNROLL
        for (std::size_t j = 0; j < K; ++j) {
            const M lit = n_dot_l[j] > zero;
            const F spec = simd::select(lit, simd::pow(spec_base[j], shininess), zero);
            const F diff = simd::select(lit, n_dot_l[j], zero);
            const F ambient_k = u.model == LightingModel::phong ? one : k[j];
            const F dk = diff * k[j], sk = spec * k[j];
            c[j].x = c[j].x + simd::fmadd(F::set1(ka.x), ambient_k, simd::fmadd(F::set1(kd.x), dk, F::set1(ks.x) * sk));
            c[j].y = c[j].y + simd::fmadd(F::set1(ka.y), ambient_k, simd::fmadd(F::set1(kd.y), dk, F::set1(ks.y) * sk));
            c[j].z = c[j].z + simd::fmadd(F::set1(ka.z), ambient_k, simd::fmadd(F::set1(kd.z), dk, F::set1(ks.z) * sk));
        }
    }
    SCANRAST_UNROLL
    for (std::size_t j = 0; j < K; ++j) out[j] = {simd::clamp01(c[j].x), simd::clamp01(c[j].y), simd::clamp01(c[j].z)};
}

inline V3 illuminate(const VertexUniforms& u, const V3& p, const V3& n) {
    const V3 ps[1] = {p}, ns[1] = {n};
    V3 out[1];
    illuminate<1>(u, ps, ns, out);
    return out[0];
}
}  // namespace lanes

// The low 8 bits of `bits` spread to the low bit of each byte.
inline std::uint64_t spread_bits(std::uint32_t bits) noexcept {
    std::uint64_t x = bits & 0xffu;
    x = (x | (x << 28)) & 0x0000000f0000000fULL;
    x = (x | (x << 14)) & 0x0003000300030003ULL;
    x = (x | (x << 7)) & 0x0101010101010101ULL;
    return x;
}

// Clip positions cx..cw of a batch through the perspective divide (1 / w,
// window depth), the viewport and snapping (as snap_to_fixed) and outcodes
// (as outcode), in double lanes where the reference uses double.
SCANRAST_LANE_INLINE void project_lanes(const float* cx, const float* cy, const float* cz, const float* cw,
                                        const VertexUniforms& u, float* zs, float* iws, std::int32_t* xs,
                                        std::int32_t* ys, std::uint32_t* code) {
    using simd::D;
    using simd::F;
    constexpr int N = simd::width, DW = simd::double_width;
    alignas(64) float ndcx[N], ndcy[N];
    const Viewport& vp = u.viewport;
    const double sx = double(vp.width) * double(subpixel_one / 2), sy = double(vp.height) * double(subpixel_one / 2);
    const double ox = sx + double(vp.x) * double(subpixel_one) - double(subpixel_one / 2);
    const double oy = sy + double(vp.y) * double(subpixel_one) - double(subpixel_one / 2);
    const F w = F::load(cw), inv_w = F::set1(1.0f) / w;
    (F::load(cx) / w).store(ndcx);
    (F::load(cy) / w).store(ndcy);
    inv_w.store(iws);
    simd::clamp01(simd::fmadd(F::load(cz) / w, F::set1(0.5f), F::set1(0.5f))).store(zs);
    // Snap (as snap_to_fixed) and outcode (as outcode), in double lanes.
    SCANRAST_UNROLL
    for (int h = 0; h < N; h += DW) {
        (D::load_float(ndcx + h) * D::set1(sx) + D::set1(ox)).store_rounded(xs + h);
        (D::load_float(ndcy + h) * D::set1(sy) + D::set1(oy)).store_rounded(ys + h);
        const D x = D::load_float(cx + h), y = D::load_float(cy + h), z = D::load_float(cz + h),
                wd = D::load_float(cw + h);
        const ClipVolume& cv = u.volume;
        const std::uint32_t bits[11] = {wd < D::set1(min_clip_w),
                                        z<-wd, z>
                                            wd,
                                        x<D::set1(cv.left) * wd, x> D::set1(cv.right) * wd,
                                        y<D::set1(cv.bottom) * wd, y> D::set1(cv.top) * wd,
                                        x<-wd, x>
                                            wd,
                                        y<-wd, y>
                                            wd};
        std::uint32_t outside = 0;
        for (const std::uint32_t plane : bits) outside |= plane;
        if (outside == 0) {  // the common case: every lane inside every plane
            SCANRAST_UNROLL
            for (int j = 0; j < DW; ++j) code[h + j] = 0;
            continue;
        }
        // Byte j of spread(bits) is bit j of bits: eight lanes' codes at once.
        std::uint64_t low = 0, high = 0;
        for (int plane = 0; plane < 8; ++plane) low |= spread_bits(bits[plane]) << plane;
        for (int plane = 8; plane < 11; ++plane) high |= spread_bits(bits[plane]) << (plane - 8);
        SCANRAST_UNROLL
        for (int j = 0; j < DW; ++j)
            code[h + j] = std::uint32_t(((low >> (8 * j)) & 0xffu) | (((high >> (8 * j)) & 0xffu) << 8));
    }
    if (!(simd::is_finite(F::load(cx)) & simd::is_finite(F::load(cy)) & simd::is_finite(F::load(cz)) &
          simd::is_finite(w))
             .all())
        for (std::size_t i = 0; i < std::size_t(N); ++i)
            if (!std::isfinite(cx[i]) || !std::isfinite(cy[i]) || !std::isfinite(cz[i]) || !std::isfinite(cw[i]))
                code[i] = outcode_non_finite | 0x7ffu;
}

// Vertices [begin, end) (any count) into `out` at the same indices: of
// `*mesh`, transformed and lit, or (clip_input) of `clip`, whose positions
// are already in clip space and whose colours are used as they are (u.lighting
// off). Either way the clip position goes through the same divide, snapping
// and outcodes. `out` is sized padded(vertex count). Returns the or of their
// outcodes: 0 when every vertex is inside every plane.
template <bool clip_input>
inline std::uint32_t vertex_stage_lanes(const Mesh* mesh, const ClipVertex* clip, const VertexUniforms& u,
                                        std::size_t begin, std::size_t end, VertexArrays& out) {
    using simd::D;
    using simd::F;
    constexpr int N = simd::width, DW = simd::double_width;
    alignas(64) float px[N], py[N], pz[N], nx[N], ny[N], nz[N], ur[N], ug[N], ub[N];
    alignas(64) float cx[N], cy[N], cz[N], cw[N];
    const glm::vec3 fallback = u.material.diffuse;
    // A batch waiting for its colour: lit batches are lit two at a time
    // (illuminate<2>), their records stored after.
    struct Batch {
        lanes::V3 p, n;
        std::size_t base = 0;
        alignas(64) float zs[N], iws[N], rs[N], gs[N], bs[N];
        alignas(64) std::int32_t xs[N], ys[N];
        alignas(64) std::uint32_t code[N];
    };
    Batch batches[2];
    int waiting = 0;
    // Structure of arrays back to PackedVertex records (six words: x, y, z,
    // 1 / w, r | g << 16, b | code << 16), N at once. Colours are in [0, 1]:
    // rounding them to unorm16 in int32 lanes cannot overflow.
    static_assert(offsetof(PackedVertex, y) == 4 && offsetof(PackedVertex, colour) == 16 &&
                  offsetof(PackedVertex, code) == 22);
    const auto store = [&](const Batch& b) {
        using simd::I;
        const F k = F::set1(65535.0f);
        const I low16 = I::set1(0xffff);
        const I r = simd::round_to_int(F::load(b.rs) * k), g = simd::round_to_int(F::load(b.gs) * k);
        const I bl = simd::round_to_int(F::load(b.bs) * k);
        const I code = I::load(reinterpret_cast<const std::int32_t*>(b.code));
        const F rows[6] = {simd::as_float(I::load(b.xs)),
                           simd::as_float(I::load(b.ys)),
                           F::load(b.zs),
                           F::load(b.iws),
                           simd::as_float((r & low16) | g.shl<16>()),
                           simd::as_float((bl & low16) | code.shl<16>())};
        simd::store_records6(rows, out.v.data() + b.base);
    };
    const auto light_waiting = [&] {
        lanes::V3 c[2];
        if (waiting == 2) {
            const lanes::V3 ps[2] = {batches[0].p, batches[1].p}, ns[2] = {batches[0].n, batches[1].n};
            lanes::illuminate<2>(u, ps, ns, c);
        } else if (waiting == 1) {
            c[0] = lanes::illuminate(u, batches[0].p, batches[0].n);
        }
        for (int j = 0; j < waiting; ++j) {
            c[j].x.store(batches[j].rs), c[j].y.store(batches[j].gs), c[j].z.store(batches[j].bs);
            store(batches[j]);
        }
        waiting = 0;
    };
    simd::I codes_seen = simd::I::set1(0);
    for (std::size_t base = begin; base < end; base += N) {
        const std::size_t n = std::min<std::size_t>(N, end - base);
        Batch& b = batches[waiting];
        b.base = base;
        float *zs = b.zs, *iws = b.iws, *rs = b.rs, *gs = b.gs, *bs = b.bs;
        std::int32_t *xs = b.xs, *ys = b.ys;
        std::uint32_t* code = b.code;
        if constexpr (clip_input) {  // the last vertex pads a short batch
            for (std::size_t i = 0; i < std::size_t(N); ++i) {
                const ClipVertex& v = clip[base + std::min(i, n - 1)];
                cx[i] = v.position.x, cy[i] = v.position.y, cz[i] = v.position.z, cw[i] = v.position.w;
                ur[i] = v.colour.r, ug[i] = v.colour.g, ub[i] = v.colour.b;
            }
        } else {
            // Structure of arrays from the mesh's arrays of structures; the last
            // vertex pads a short batch.
            const auto load = [&](const std::vector<glm::vec3>& a, float* x, float* y, float* z) {
                if (n == std::size_t(N)) {
                    F vx, vy, vz;
                    simd::load_vec3(&a[base].x, vx, vy, vz);
                    vx.store(x), vy.store(y), vz.store(z);
                    return;
                }
                for (std::size_t i = 0; i < std::size_t(N); ++i) {
                    const glm::vec3 p = a[base + std::min(i, n - 1)];
                    x[i] = p.x, y[i] = p.y, z[i] = p.z;
                }
            };
            load(mesh->positions, px, py, pz);
            if (u.lighting) {
                if (mesh->normals.empty())
                    for (std::size_t i = 0; i < std::size_t(N); ++i) nx[i] = ny[i] = nz[i] = 0.0f;
                else
                    load(mesh->normals, nx, ny, nz);
            } else {
                for (std::size_t i = 0; i < std::size_t(N); ++i) {
                    const glm::vec3 c = mesh->colours.empty() ? fallback : mesh->colours[base + std::min(i, n - 1)];
                    ur[i] = c.x, ug[i] = c.y, ub[i] = c.z;
                }
            }
            // The clip position, exactly as transform_point: exact products in double.
            SCANRAST_UNROLL
            for (int h = 0; h < N; h += DW) {
                const D x = D::load_float(px + h), y = D::load_float(py + h), z = D::load_float(pz + h);
                float* dst[4] = {cx, cy, cz, cw};
                SCANRAST_UNROLL
                for (int r = 0; r < 4; ++r) {
                    const glm::mat4& m = u.mvp;
                    const D v =
                        ((D::set1(m[0][r]) * x + D::set1(m[1][r]) * y) + D::set1(m[2][r]) * z) + D::set1(m[3][r]);
                    v.store_float(dst[r] + h);
                }
            }
        }
        project_lanes(cx, cy, cz, cw, u, zs, iws, xs, ys, code);
        codes_seen = codes_seen | simd::I::load(reinterpret_cast<const std::int32_t*>(code));
        // Colour.
        if (!clip_input && u.lighting) {
            const lanes::V3 p = lanes::transform(u.model_view, {F::load(px), F::load(py), F::load(pz)});
            const lanes::V3 nrm =
                lanes::unit_or_zero(lanes::transform(u.normal, {F::load(nx), F::load(ny), F::load(nz)}));
            if (u.per_pixel) {
                static_assert(sizeof(EyeVertex) == 24);
                const F rows[6] = {p.x, p.y, p.z, nrm.x, nrm.y, nrm.z};
                simd::store_records6(rows, out.eye.data() + base);         // eye is padded to whole batches
                for (int i = 0; i < N; ++i) rs[i] = gs[i] = bs[i] = 0.0f;  // lit per fragment
            } else {
                b.p = p, b.n = nrm;
                if (++waiting == 2) light_waiting();
                continue;  // stored once lit
            }
        } else {
            simd::clamp01(F::load(ur)).store(rs);
            simd::clamp01(F::load(ug)).store(gs);
            simd::clamp01(F::load(ub)).store(bs);
        }
        store(b);
    }
    light_waiting();
    alignas(64) std::int32_t seen[N];
    codes_seen.store(seen);
    std::uint32_t any = 0;
    for (const std::int32_t c : seen) any |= std::uint32_t(c);
    return any;
}

// Vertices [begin, end) of `mesh` through the whole stage (see vertex_stage_lanes).
inline std::uint32_t fast_vertex_stage(const Mesh& mesh, const VertexUniforms& u, std::size_t begin, std::size_t end,
                                       VertexArrays& out) {
    return vertex_stage_lanes<false>(&mesh, nullptr, u, begin, end, out);
}

// Clip-space vertices [begin, end) of `clip`: divide, snapping and outcodes only.
inline std::uint32_t fast_clip_vertex_stage(const ClipVertex* clip, const VertexUniforms& u, std::size_t begin,
                                            std::size_t end, VertexArrays& out) {
    return vertex_stage_lanes<true>(nullptr, clip, u, begin, end, out);
}

// The vertex stage of draw d for its vertices [begin, end), into d.vertices.
inline std::uint32_t vertex_stage(FastDraw& d, std::size_t begin, std::size_t end) {
    if (d.program) return d.program->vertex_stage(d, begin, end);  // a user program's (fast/pass/program.hpp)
    // By the mesh: clip-space input of no vertices has a null `clip`.
    return d.mesh ? fast_vertex_stage(*d.mesh, d.uniforms, begin, end, d.vertices)
                  : fast_clip_vertex_stage(d.clip, d.uniforms, begin, end, d.vertices);
}

}  // namespace scanrast::fast::SCANRAST_PASS_NS
