// The fast path's group rasterizer, for AVX-512 with conflict detection:
// consecutive tiny triangles of a band (boxes of at most 8 x 8 pixels)
// drawn 16 lanes at a time. Setup and coverage take one lane per
// 4 x 4 part of a box; the covered pixels are then listed lane by lane (so
// triangle by triangle, in submission order) and shaded 16 fragments per
// vector, whatever triangle each comes from. A dense mesh's triangles cover a pixel or two each, so
// this fills the lanes that one triangle at a time leaves empty.
//
// Every value is computed as rasterize_tiny computes it (the same edge
// values, barycentrics and planes), so the image is the same bit for bit.
// Fragments of one vector that hit the same pixel (overlapping triangles)
// are written in rounds, an earlier one before a later one, so each pixel
// sees its fragments in submission order.

// No include guard: compiled once per pass (see fast/foreach_pass.hpp).
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
// Unoptimised, GCC's AVX-512 gathers and scatters are macros that cast masks
// to signed types, which -Wsign-conversion reports in the consumer's build.
#pragma GCC diagnostic ignored "-Wsign-conversion"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS {

#if SCANRAST_PASS_AVX512
inline constexpr bool group_rasterizer = true;
#else
inline constexpr bool group_rasterizer = false;
#endif
inline constexpr int group_size = 16;
// Fewer consecutive tiny triangles than this take rasterize_tiny one by one.
inline constexpr int min_group = 4;

// The lanes of a group: the vertex indices (counter-clockwise) and
// provoking slot of each lane's triangle, and which 4 x 4 part of its box
// the lane takes (bit 0: the right half, bit 1: the upper half); lanes
// n..15 repeat lane 0.
struct TriangleGroup {
    alignas(64) std::uint32_t index[3][group_size];
    alignas(64) std::uint32_t slot[group_size];
    alignas(64) std::uint32_t part[group_size];
    alignas(64) std::uint32_t record[group_size];  // which of the group's triangles (0, 1, ...) the lane's is
    int n = 0;
};

#if SCANRAST_PASS_AVX512
// Intrinsics used directly: GCC 12's warnings about their self-initialised
// undefined vectors are off here as in simd.hpp (bug 105593).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// Lit per pixel (Lit, `deferred` and `eye` set): the passing fragments'
// triangles are recorded in `deferred` (as record_lanes does), with their
// planes (deferred_triangle), instead of a colour stored.
template <DepthFunc Func, bool Lit>
inline void rasterize_group(const PackedVertex* vertices, const TriangleGroup& group, const RasterState& s,
                            const BandTarget& bt, ShadeCounts& counts, DeferredPixels* deferred, const EyeVertex* eye) {
    using simd::F;
    using simd::I;
    using simd::M;
    const auto* words = reinterpret_cast<const std::int32_t*>(vertices);  // PackedVertex: 6 words
    // The vertices, a triangle per lane.
    I x[3], y[3];
    F z[3], q[3], r[3], g[3], b[3];
    for (int k = 0; k < 3; ++k) {
        const I index = I::load(reinterpret_cast<const std::int32_t*>(group.index[k]));
        const I key = (index + index.shl<1>()).shl<1>();
        I zi, qi, rg, bc;
        simd::gather_pair(words, key, x[k], y[k]);
        simd::gather_pair(words + 2, key, zi, qi);
        simd::gather_pair(words + 4, key, rg, bc);
        z[k] = simd::as_float(zi), q[k] = simd::as_float(qi);
        const I low16 = I::set1(0xffff);
        const F scale = F::set1(unorm16_scale);  // as from_unorm16
        r[k] = simd::to_float(rg & low16) * scale, g[k] = simd::to_float(rg.shr<16>() & low16) * scale;
        b[k] = simd::to_float(bc & low16) * scale;
    }
    // The lane's part of the box (4 x 4 pixels from the box's first pixel,
    // plus 4 to the right and / or up), clipped to this band.
    const I px1 = I::set1(1), four = I::set1(4);
    const I part = I::load(reinterpret_cast<const std::int32_t*>(group.part));
    const I part_x = (part & px1).shl<2>(), part_y = (part & I::set1(2)).shl<1>();
    const PixelBounds<I> box = pixel_bounds(x[0], y[0], x[1], y[1], x[2], y[2]);
    const I bx = box.x0 + part_x, by = box.y0 + part_y;
    const I x0 = simd::max(bx, I::set1(bt.clip.x0)), y0 = simd::max(by, I::set1(bt.clip.y0));
    const I x1 = simd::min(simd::min(box.x1, bx + four), I::set1(bt.clip.x1));
    const I y1 = simd::min(simd::min(box.y1, by + four), I::set1(bt.clip.y1));
    const I w = x1 - x0, h = y1 - y0;
    const M active = M::first(group.n) & (w >= px1) & (h >= px1);
    // The edge functions at the first pixel of each lane's part, and which
    // of its pixels the triangle covers.
    const LaneEdges edges = lane_edges(x, y, x0.shl<subpixel_bits>(), y0.shl<subpixel_bits>());
    alignas(64) std::int32_t mask_of[group_size];
    tile_coverage(edges, w, h, active).store(mask_of);
    // The fragments in submission order: lane t's pixels p as t << 4 | p.
    alignas(64) std::int32_t list[group_size * 16 + group_size];
    int count = 0;
    const __m512i ramp = I::ramp().v;
    for (int t = 0; t < group.n; ++t) {
        const auto m = __mmask16(mask_of[t]);
        _mm512_storeu_si512(list + count,
                            _mm512_maskz_compress_epi32(m, _mm512_or_si512(ramp, _mm512_set1_epi32(t << 4))));
        count += std::popcount(unsigned(m));
    }
    if (count == 0) return;
    counts.fragments += unsigned(count);
    // Per triangle, the planes as rasterize_tiny sets them up.
    const I area = signed_area2(x[0], y[0], x[1], y[1], x[2], y[2]);
    const __m512d ones = _mm512_set1_pd(1.0);
    const F inv_area{_mm512_insertf32x8(
        _mm512_castps256_ps512(
            _mm512_cvtpd_ps(_mm512_div_pd(ones, _mm512_cvtepi32_pd(_mm512_castsi512_si256(area.v))))),
        _mm512_cvtpd_ps(_mm512_div_pd(ones, _mm512_cvtepi32_pd(_mm512_extracti64x4_epi64(area.v, 1)))), 1)};
    const bool flat = !Lit && s.shading == Shading::flat, perspective = s.interpolation == Interpolation::perspective;
    const ColourPlanes<F> planes = colour_planes(z, q, r, g, b, perspective);
    // Lit: each triangle with a covered pixel gets its planes and an id
    // (id_of, per lane), in submission order; the rows its lanes cover are
    // touched.
    alignas(64) std::int32_t id_of[group_size] = {};
    if constexpr (Lit) {
        alignas(64) std::int32_t lx0[group_size], lx1[group_size], ly0[group_size], ly1[group_size];
        x0.store(lx0), x1.store(lx1), y0.store(ly0), y1.store(ly1);
        bool covered[group_size] = {};
        for (int t = 0; t < group.n; ++t)
            if (mask_of[t]) covered[group.record[t]] = true;
        std::int32_t id = -1;
        for (int t = 0; t < group.n; ++t) {
            if ((t == 0 || group.record[t] != group.record[t - 1]) && covered[group.record[t]]) {
                FastTriangle ft;
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t j = group.index[k][t];
                    const PackedVertex& pv = vertices[j];
                    const EyeVertex& ev = eye[j];
                    ft.x[k] = pv.x, ft.y[k] = pv.y, ft.inv_w[k] = pv.inv_w;
                    float* v = ft.eye[k];
                    v[0] = 1.0f, v[1] = ev.px, v[2] = ev.py, v[3] = ev.pz, v[4] = ev.nx, v[5] = ev.ny, v[6] = ev.nz;
                    v[7] = 0.0f;
                }
                const EdgeSetup setup = edge_setup(ft.x, ft.y, bt.clip);
                id = record_deferred(ft, setup.e, setup.area, s, deferred);
            }
            id_of[t] = id;
            if (mask_of[t])
                for (int py = ly0[t]; py < ly1[t]; ++py) deferred->touch(py - bt.clip.y0, lx0[t], lx1[t]);
        }
    }
    F flat_rgb[3];
    if (flat) {
        const I slot = I::load(reinterpret_cast<const std::int32_t*>(group.slot));
        const M second = (slot >= px1) & ~(slot >= I::set1(2)), third = slot >= I::set1(2);
        const auto pick = [&](const F(&v)[3]) { return simd::select(third, v[2], simd::select(second, v[1], v[0])); };
        flat_rgb[0] = pick(r), flat_rgb[1] = pick(g), flat_rgb[2] = pick(b);
    }
    // The fragments, 16 at a time.
    std::uint64_t passed = 0;
    for (int f = 0; f < count; f += group_size) {
        const M valid = M::first(count - f);
        const __m512i fv = _mm512_loadu_si512(list + f);
        const __m512i t = _mm512_srli_epi32(fv, 4);
        const I lx{_mm512_and_si512(fv, _mm512_set1_epi32(3))},
            ly{_mm512_and_si512(_mm512_srli_epi32(fv, 2), _mm512_set1_epi32(3))};
        const auto of_i = [&](I v) { return I{_mm512_permutexvar_epi32(t, v.v)}; };
        const auto of_f = [&](F v) { return F{_mm512_permutexvar_ps(t, v.v)}; };
        const I e1 = of_i(edges.at[1]) + of_i(edges.step_x[1]) * lx + of_i(edges.step_y[1]) * ly;
        const I e2 = of_i(edges.at[2]) + of_i(edges.step_x[2]) * lx + of_i(edges.step_y[2]) * ly;
        const F ia = of_f(inv_area), l1 = simd::to_float(e1) * ia, l2 = simd::to_float(e2) * ia;
        const auto at_lanes = [&](const Plane<F>& p) {  // each fragment's triangle's plane
            return plane_at({of_f(p.base), of_f(p.d1), of_f(p.d2)}, l1, l2);
        };
        const F zf = simd::clamp01(at_lanes(planes.z));
        F rf = F::set1(0.0f), gf = rf, bf = rf;
        if (Lit) {
        } else if (flat) {
            rf = of_f(flat_rgb[0]), gf = of_f(flat_rgb[1]), bf = of_f(flat_rgb[2]);
        } else if (perspective) {
            const F inv_q = simd::rcp(at_lanes(planes.q));
            rf = at_lanes(planes.r) * inv_q, gf = at_lanes(planes.g) * inv_q, bf = at_lanes(planes.b) * inv_q;
        } else {
            rf = at_lanes(planes.r), gf = at_lanes(planes.g), bf = at_lanes(planes.b);
        }
        const I rgba = Lit ? I::set1(0) : rgba8_lanes(rf, gf, bf);
        // Pixel addresses (a framebuffer has at most 2^28 pixels).
        const I at = memory_row(I::set1(bt.height), of_i(y0) + ly) * I::set1(bt.width) + of_i(x0) + lx;
        // Lit: the fragments' triangle ids and where they go in the band's id rows.
        I ids = I::set1(0), id_at = I::set1(0);
        if constexpr (Lit) {
            ids = of_i(I::load(id_of));
            id_at = (of_i(y0) + ly - I::set1(bt.clip.y0)) * I::set1(std::int32_t(deferred->stride)) +
                    I::set1(DeferredPixels::max_lanes) + of_i(x0) + lx;
        }
        // Lanes with an earlier lane at the same pixel wait for it: rounds.
        const __m512i conflicts = _mm512_maskz_conflict_epi32(valid.m, at.v);
        for (auto remaining = valid.m; remaining != 0;) {
            const __mmask16 blocked = _mm512_mask_test_epi32_mask(remaining, conflicts, _mm512_set1_epi32(remaining));
            const auto ready = __mmask16(remaining & ~blocked);
            M pass{ready};
            if (s.depth_test) {
                const F stored{_mm512_mask_i32gather_ps(_mm512_setzero_ps(), ready, at.v, bt.depth, 4)};
                pass = pass & depth_pass<Func>(zf, stored, s.depth_func);
                if (s.depth_write) _mm512_mask_i32scatter_ps(bt.depth, pass.m, at.v, zf.v, 4);
            }
            if constexpr (Lit)
                _mm512_mask_i32scatter_epi32(deferred->id.data(), pass.m, id_at.v, ids.v, 4);
            else
                _mm512_mask_i32scatter_epi32(bt.colour, pass.m, at.v, rgba.v, 4);
            passed += unsigned(std::popcount(pass.bits()));
            remaining = __mmask16(remaining & ~ready);
        }
    }
    counts.passed += passed;
}

// rasterize_group for the state's depth function; lit per pixel where
// `deferred` is not null (`eye`: the draw's eye-space vertices).
inline void rasterize_group(const PackedVertex* vertices, const TriangleGroup& group, const RasterState& s,
                            const BandTarget& bt, ShadeCounts& counts, DeferredPixels* deferred = nullptr,
                            const EyeVertex* eye = nullptr) {
    with_depth_func(s, [&](auto func) {
        if (deferred)
            rasterize_group<decltype(func)::value, true>(vertices, group, s, bt, counts, deferred, eye);
        else
            rasterize_group<decltype(func)::value, false>(vertices, group, s, bt, counts, nullptr, nullptr);
    });
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#else
inline void rasterize_group(const PackedVertex*, const TriangleGroup&, const RasterState&, const BandTarget&,
                            ShadeCounts&, DeferredPixels* = nullptr, const EyeVertex* = nullptr) {
}  // never called: group_rasterizer is false
#endif

}  // namespace scanrast::fast::SCANRAST_PASS_NS

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
