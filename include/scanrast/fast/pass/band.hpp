// The fast path's band stage in one pass: the triangles one chunk binned
// to one band, drawn into the band's rows in submission order. Runs of
// tiny triangles go to the group rasterizer (AVX-512), tiny ones alone to
// rasterize_tiny, the rest through the band rasterizer; folded clipped
// polygons as the reference draws them. Lit per pixel, visibility first:
// the rasterizers record each pixel's last passing fragment
// (DeferredPixels), then shade_deferred lights each pixel once.
// No include guard: compiled once per pass (see fast/foreach_pass.hpp).
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS {
// Per-pixel Phong, second half: lights the pixels `d` holds (record_lanes)
// and empties it, in two steps per run of vectors of a row. First each
// vector's eye-space position and normal (perspective-correct: the
// numerators over q), each triangle its pixels show giving its lanes. Then
// the normal made unit and the lighting equations of lighting.hpp,
// `lit_together` vectors per call (illuminate<K>: their dependency chains,
// hundreds of cycles deep, overlap). Lanes of no pixel take the values of
// the vector's first triangle: a pixel's colour depends on the image only,
// never on what the thread drew before.
inline constexpr std::size_t lit_together = 4;

inline void shade_deferred(DeferredPixels& d, const VertexUniforms& u, const BandTarget& bt, bool perspective) {
    using simd::F;
    using simd::M;
    constexpr int N = simd::width;
    constexpr std::size_t K = lit_together, groups = 8;  // a run: up to groups x K vectors
    lanes::V3 pos[groups][K], nrm[groups][K];
    std::uint32_t* colour_at[groups * K];
    M pixels_at[groups * K];
    bool whole_at[groups * K];
    std::size_t n = 0;
    const auto light = [&] {
        for (std::size_t j = n; j % K != 0; ++j)  // a short group repeats its first vector
            pos[j / K][j % K] = pos[j / K][0], nrm[j / K][j % K] = nrm[j / K][0];
        for (std::size_t g = 0; g * K < n; ++g) {
            lanes::V3 c[K];
            lanes::unit_or_zero(nrm[g]);
            lanes::illuminate<K>(u, pos[g], nrm[g], c);
            for (std::size_t j = 0; j < K && g * K + j < n; ++j)
                store_lanes(colour_at[g * K + j], rgba8_lanes(c[j].x, c[j].y, c[j].z), pixels_at[g * K + j],
                            whole_at[g * K + j]);
        }
        n = 0;
    };
    F num[DeferredTriangle::planes];  // each vector's first triangle sets every lane
    for (F& v : num) v = F::set1(0.0f);
    visit_deferred(
        d, bt,
        [&](int py, int x, std::int32_t t, M mine, bool first) {
            const DeferredTriangle& tri = d.triangles[std::size_t(t)];
            const F dx = F::ramp() + F::set1(float(x - tri.x)), dy = F::set1(float(py - tri.y));
            SCANRAST_UNROLL
            for (int k = 0; k < DeferredTriangle::planes; ++k) {
                const F a =
                    simd::fmadd(dy, F::set1(tri.step_y[k]), simd::fmadd(dx, F::set1(tri.step_x[k]), F::set1(tri.at[k])));
                num[k] = first ? a : simd::select(mine, a, num[k]);
            }
        },
        [&](int py, int x, M pixels) {
            std::uint32_t* colour = bt.colour + std::size_t(memory_row(bt.height, py)) * std::size_t(bt.width);
            const F inv_q = perspective ? simd::rcp(num[0]) : F::set1(1.0f);
            pos[n / K][n % K] = {num[1] * inv_q, num[2] * inv_q, num[3] * inv_q};
            nrm[n / K][n % K] = {num[4] * inv_q, num[5] * inv_q, num[6] * inv_q};
            colour_at[n] = colour + x, pixels_at[n] = pixels, whole_at[n] = blend_whole_vectors && x + N <= bt.width;
            if (++n == groups * K) light();
        });
    if (n) light();
    d.triangles.clear();
}

// The triangles of chunk `ch` binned to band `band`, into `bt` (the band's
// rows within the draw's scissor), in submission order.
inline void draw_band(const TriChunk& ch, std::size_t band, const BandTarget& bt, ShadeCounts& counts) {
    const FastDraw& draw = *ch.draw;
    const bool lit = draw.uniforms.per_pixel, perspective = draw.raster.interpolation == Interpolation::perspective;
    DeferredPixels* deferred = nullptr;
    if (lit) {
        deferred = &thread_deferred_pixels();
        deferred->prepare(bt.clip.y1 - bt.clip.y0, bt.width);
    }
    // In locals: the pixel stores below could otherwise be taken to change them.
    const std::uint32_t* bin = ch.bins[band].data();
    const std::size_t bin_size = ch.bins[band].size();
    const PackedVertex* mesh_vertices = draw.vertices.v.data();
    const std::uint32_t* indices = draw.indices;
    for (std::size_t i = 0; i < bin_size; ++i) {
        // The vertices of a triangle a few ahead are fetched while this one is drawn:
        // the band reads them in an order the hardware cannot guess.
        if (i + prefetch_distance < bin_size) {
            const std::uint32_t ahead = bin[i + prefetch_distance];
            if ((ahead & 3u) == record_mesh) {
                const std::uint32_t* v = indices + 3 * (ch.begin + (ahead >> 8));
                for (int k = 0; k < 3; ++k) prefetch(mesh_vertices + v[k]);
            }
        }
        if (group_rasterizer && (bin[i] & record_tiny)) {
            // A run of tiny triangles: drawn 16 lanes at a time, a lane per
            // 4 x 4 part of a box.
            TriangleGroup group;
            std::size_t n = 0;
            for (; i + n < bin_size; ++n) {
                const std::uint32_t e = bin[i + n];
                if (!(e & record_tiny)) break;
                const int columns = e & record_wide ? 2 : 1;
                const int rows = e & record_tall ? 2 : 1;
                if (group.n + columns * rows > group_size) break;
                const TriRecord r = binned(ch, indices, e);
                for (int py = 0; py < rows; ++py)
                    for (int px = 0; px < columns; ++px) {
                        for (int k = 0; k < 3; ++k) group.index[k][group.n] = r.v[k];
                        group.slot[group.n] = r.flags >> 2 & 3u;
                        group.part[group.n] = std::uint32_t(px | py << 1);
                        group.record[group.n] = std::uint32_t(n);
                        ++group.n;
                    }
            }
            if (group.n >= min_group) {
                for (int j = group.n; j < group_size; ++j) {
                    for (int k = 0; k < 3; ++k) group.index[k][j] = group.index[k][0];
                    group.slot[j] = group.slot[0], group.part[j] = 0, group.record[j] = 0;
                }
                rasterize_group(mesh_vertices, group, draw.raster, bt, counts, deferred,
                                lit ? draw.vertices.eye.data() : nullptr);
                i += n - 1;
                continue;
            }
        }
        const TriRecord rec = binned(ch, indices, bin[i]);
        const std::uint32_t kind = rec.flags & 3u;
        if (kind == record_folded) {
            if (deferred) shade_deferred(*deferred, draw.uniforms, bt, perspective);  // drawn before it, lit before it
            rasterize_folded(ch.folds[rec.v[0]], draw, bt, counts);
            continue;
        }
        const VertexArrays& s = kind == record_pool ? ch.pool : draw.vertices;
        float provoking[3];
        colour_of(s.v[rec.v[rec.flags >> 2 & 3u]], provoking);
        if (!lit && rasterize_tiny(s.v[rec.v[0]], s.v[rec.v[1]], s.v[rec.v[2]], draw.raster, provoking, bt, counts))
            continue;
        FastTriangle t;
        SCANRAST_UNROLL
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t j = rec.v[k];
            const PackedVertex& pv = s.v[j];
            t.x[k] = pv.x, t.y[k] = pv.y, t.z[k] = pv.z, t.inv_w[k] = pv.inv_w;
            t.r[k] = from_unorm16(pv.colour[0]), t.g[k] = from_unorm16(pv.colour[1]),
            t.b[k] = from_unorm16(pv.colour[2]);
            if (lit) {
                const EyeVertex& e = s.eye[j];
                float* v = t.eye[k];
                v[0] = 1.0f, v[1] = e.px, v[2] = e.py, v[3] = e.pz, v[4] = e.nx, v[5] = e.ny, v[6] = e.nz, v[7] = 0.0f;
            }
        }
        const ShadeCounts n = rasterize_band(t, draw.raster, provoking, bt, deferred);
        counts.fragments += n.fragments;
        counts.passed += n.passed;
    }
    if (deferred) shade_deferred(*deferred, draw.uniforms, bt, perspective);
}

}  // namespace scanrast::fast::SCANRAST_PASS_NS
