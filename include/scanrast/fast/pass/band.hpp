// The fast path's band stage in one pass: the triangles one chunk binned
// to one band, drawn into the band's rows in submission order. Runs of
// tiny triangles go to the group rasterizer (AVX-512), tiny ones alone to
// rasterize_tiny, the rest through the band rasterizer; folded clipped
// polygons as the reference draws them.
// No include guard: compiled once per pass (see fast/foreach_pass.hpp).
#if !defined(SCANRAST_PASS_WIDTH)
#error "fast/pass/ headers are compiled through fast/foreach_pass.hpp"
#endif

namespace scanrast::fast::SCANRAST_PASS_NS {
// The triangles of chunk `ch` binned to band `band`, into `bt` (the band's
// rows within the draw's scissor), in submission order.
inline void draw_band(const TriChunk& ch, std::size_t band, const BandTarget& bt, ShadeCounts& counts) {
    const FastDraw& draw = *ch.draw;
    const VertexUniforms* lit = draw.uniforms.per_pixel ? &draw.uniforms : nullptr;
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
        if (group_rasterizer && !lit && (bin[i] & record_tiny)) {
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
                        ++group.n;
                    }
            }
            if (group.n >= min_group) {
                for (int j = group.n; j < group_size; ++j) {
                    for (int k = 0; k < 3; ++k) group.index[k][j] = group.index[k][0];
                    group.slot[j] = group.slot[0], group.part[j] = 0;
                }
                rasterize_group(mesh_vertices, group, draw.raster, bt, counts);
                i += n - 1;
                continue;
            }
        }
        const TriRecord rec = binned(ch, indices, bin[i]);
        const std::uint32_t kind = rec.flags & 3u;
        if (kind == record_folded) {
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
                const float a[6] = {e.px, e.py, e.pz, e.nx, e.ny, e.nz};
                SCANRAST_UNROLL
                for (int q = 0; q < 6; ++q) t.eye[q][k] = a[q];
            }
        }
        const ShadeCounts n = rasterize_band(t, draw.raster, provoking, bt, lit);
        counts.fragments += n.fragments;
        counts.passed += n.passed;
    }
}

}  // namespace scanrast::fast::SCANRAST_PASS_NS
