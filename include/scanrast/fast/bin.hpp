#pragma once
// The fast path's geometry stage, its parts that need no lanes (the lanes'
// are in fast/pass/bin.hpp): the vertex stage for the vertex chunks a
// task's triangles reach (each lit once, by the first task to claim it),
// then, while those vertices are in cache, assembly (indices checked), cull
// & clip, the facing test and binning into bands of rows. A band's bin is a
// list of 32-bit entries in submission order, which fast/pass/band.hpp draws.

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "../clip.hpp"
#include "../detail/config.hpp"
#if SCANRAST_CXX20
#include "../mesh.hpp"
#include "../program.hpp"
#include "../setup.hpp"
#include "../state.hpp"
#include "raster.hpp"
#include "threads.hpp"
#include "vertex.hpp"

namespace scanrast::fast {

inline constexpr int band_shift = 5;
inline constexpr int band_rows = 1 << band_shift;    // rows of one band: its colour and depth stay in L2
inline constexpr std::size_t vertex_chunk = 1024;    // vertices a task lights at once (a multiple of every simd width)
inline constexpr std::size_t triangle_chunk = 8192;  // triangles per binning task
inline constexpr std::size_t small_draw_vertices = 16384;  // a draw lit and binned by one task

// Which vertex chunks of a large draw are lit: 0 not yet, 1 being lit by
// some task, 2 lit, its outcodes' or in `code`.
struct LitChunks {
    std::unique_ptr<std::atomic<std::uint32_t>[]> state;
    std::unique_ptr<std::uint32_t[]> code;
    std::size_t capacity = 0;
    void reset(std::size_t vertices) {
        const std::size_t n = (vertices + vertex_chunk - 1) / vertex_chunk;
        if (n > capacity) {
            state = std::make_unique<std::atomic<std::uint32_t>[]>(n);
            code = std::make_unique<std::uint32_t[]>(n);
            capacity = n;
        }
        for (std::size_t i = 0; i < n; ++i) state[i].store(0, std::memory_order_relaxed);
    }
};

// One queued draw: a lit mesh, or clip-space vertices (draw_indexed and
// draw_triangles) that skip the transform and lighting. Either way the
// triangles are `indices` into `vertex_count` vertices.
struct FastDraw {
    const Mesh* mesh = nullptr;        // lit mesh input, or null
    const ClipVertex* clip = nullptr;  // clip-space input, or null
    const std::uint32_t* indices = nullptr;
    std::size_t index_count = 0, vertex_count = 0;
    std::vector<std::uint32_t> own_indices;  // draw_triangles' 0, 1, ..., n - 1
    VertexUniforms uniforms;
    RasterState raster;
    CullMode cull = CullMode::back;
    FrontFace front_face = FrontFace::ccw;
    VertexArrays vertices;
    LitChunks lit;  // a large draw's vertex chunks
    // A user program (program.hpp): its entry points in the Renderer's
    // pass, the uniforms it was given, its flat varyings as bits.
    const detail::ProgramKernels* program = nullptr;
    const void* program_uniforms = nullptr;
    std::uint32_t program_flat = 0;
    // The built-in lighting drawn as a program (programs/gouraud.hpp, ...): their uniforms.
    detail::GouraudUniforms gouraud_uniforms;
    detail::PhongUniforms phong_uniforms;

    std::size_t triangle_count() const noexcept { return index_count / 3; }
};

// One binned triangle: its vertices, counter-clockwise, in the draw's
// vertex arrays or the chunk's pool (or, for a folded polygon, the index of
// its FoldedPolygon in v[0]), and which of the three flat shading takes its
// colour from.
struct TriRecord {
    std::uint32_t v[3];
    std::uint32_t flags;  // kind | provoking slot << 2 | record_tiny, record_wide, record_tall (8 bits) | record_cw
    std::uint32_t primitive = 0;  // the triangle's index in the draw (records only)
};
inline constexpr std::uint32_t record_mesh = 0, record_pool = 1, record_folded = 2;
// A mesh triangle whose box is at most 8 x 8 pixels (the group rasterizer
// takes it), wider than 4, taller than 4 (it takes 2 or 4 lanes).
inline constexpr std::uint32_t record_tiny = 1u << 4, record_wide = 1u << 5, record_tall = 1u << 6;
// A record (not a bin entry's flags) of a triangle that was clockwise as
// submitted, for programs' front facing.
inline constexpr std::uint32_t record_cw = 1u << 8;

// A band's bin holds one 32-bit entry per triangle, at << 8 | flags (a
// TriRecord's). A mesh triangle needs no record: `at` is its place in the
// chunk, and the band reads its vertices from the mesh's indices, in the
// order its provoking slot tells (2: counter-clockwise as given, 1: the
// second and third swapped): 4 bytes per triangle and band instead of a
// 16-byte record and its index. Clipped triangles and folded polygons have a
// record: `at` is its index in `records`.
static_assert(triangle_chunk < (std::size_t(1) << 24));

// One band's entries of a chunk: a list that grows by whole lanes (a group
// of triangles' entries are compressed straight into it) and keeps its
// memory from frame to frame.
class EntryList {
public:
    std::size_t size() const noexcept { return n_; }
    const std::uint32_t* data() const noexcept { return buf_.data(); }
    void clear() noexcept { n_ = 0; }
    void push_back(std::uint32_t entry) {
        make_room(1);
        buf_[n_++] = entry;
    }
    // Room for k more entries at end(); grow(n) then keeps n of them
    // (the lanes' binning compresses a group's entries straight into it).
    std::uint32_t* end_with_room(std::size_t k) {
        make_room(k);
        return buf_.data() + n_;
    }
    void grow(std::size_t n) noexcept { n_ += n; }

private:
    void make_room(std::size_t k) {
        if (n_ + k > buf_.size()) buf_.resize(std::max(2 * buf_.size(), n_ + k + 256));
    }
    std::vector<std::uint32_t> buf_;
    std::size_t n_ = 0;
};

struct TriChunk {
    const FastDraw* draw = nullptr;
    std::size_t begin = 0, end = 0;    // triangles of draw
    std::vector<TriRecord> records;    // clipped and folded triangles
    std::vector<EntryList> bins;       // per band
    VertexArrays pool;                 // vertices made by clipping
    std::vector<FoldedPolygon> folds;  // clipped polygons snapping folded (records with no source)
    Stats stats;
    std::size_t bad_index = SIZE_MAX;  // position of the first index out of range, if any
};

inline void push_vertex(VertexArrays& a, std::int64_t x, std::int64_t y, float z, float inv_w, const ClipVertex& c,
                        bool per_pixel) {
    for (int k = 0; k < a.varying_count; ++k) a.varyings.push_back(c.varyings[std::size_t(k)]);
    a.v.push_back({std::int32_t(x),
                   std::int32_t(y),
                   z,
                   inv_w,
                   {to_unorm16(c.colour.r), to_unorm16(c.colour.g), to_unorm16(c.colour.b)},
                   0});
    if (per_pixel)
        a.eye.push_back(
            {c.eye_position.x, c.eye_position.y, c.eye_position.z, c.eye_normal.x, c.eye_normal.y, c.eye_normal.z});
}

// Adds an entry to the bins of the bands its pixel rows [box.y0, box.y1) meet.
inline void add_entry(TriChunk& c, std::uint32_t entry, const PixelRect& box, int bands) {
    // The box lies in the framebuffer: its rows are not negative.
    const int b0 = box.y0 >> band_shift, b1 = std::min(bands - 1, (box.y1 - 1) >> band_shift);
    for (int b = b0; b <= b1; ++b) c.bins[std::size_t(b)].push_back(entry);
}

inline void add_record(TriChunk& c, const TriRecord& rec, const PixelRect& box, int bands) {
    add_entry(c, std::uint32_t(c.records.size()) << 8 | (rec.flags & 0xffu), box,
              bands);  // record_cw stays in the record
    c.records.push_back(rec);
}

// The triangle of a bin entry.
inline TriRecord binned(const TriChunk& c, const std::uint32_t* indices, std::uint32_t entry) {
    const std::uint32_t flags = entry & 0xffu, at = entry >> 8;
    if ((flags & 3u) != record_mesh) return c.records[at];
    const std::uint32_t* i = indices + 3 * (c.begin + at);
    const bool ccw = (flags >> 2 & 3u) == 2;
    return {{i[0], ccw ? i[1] : i[2], ccw ? i[2] : i[1]}, flags};
}

// The pixel box (pixel_bounds) of a triangle of packed vertices.
inline PixelRect pixel_box(const PackedVertex& v0, const PackedVertex& v1, const PackedVertex& v2) noexcept {
    const PixelBounds<std::int32_t> b = pixel_bounds(v0.x, v0.y, v1.x, v1.y, v2.x, v2.y);
    return {b.x0, b.y0, b.x1, b.y1};
}

// Binning of a visible mesh triangle (its facing settled, ccw its winding,
// `at` its place in the chunk, its third vertex provoking) into the bands
// its pixel box meets.
inline void bin_mesh_triangle(TriChunk& c, const PixelRect& scissor, const PixelRect& pixels, std::size_t at, bool ccw,
                              int bands) {
    const PixelRect box = intersect(pixels, scissor);
    if (box.empty()) return;
    const int w = pixels.x1 - pixels.x0, h = pixels.y1 - pixels.y0;
    const std::uint32_t size =
        w > 8 || h > 8 ? 0u : record_tiny | (w > 4 ? record_wide : 0u) | (h > 4 ? record_tall : 0u);
    add_entry(c, std::uint32_t(at) << 8 | record_mesh | (ccw ? 2u : 1u) << 2 | size, box, bands);
}

// Facing, zero area and binning of one triangle of the chunk's pool, as setup_triangle decides them.
inline SetupStatus bin_triangle(TriChunk& c, const PixelRect& scissor, const VertexArrays& src, std::uint32_t i0,
                                std::uint32_t i1, std::uint32_t i2, std::uint32_t provoking, int bands,
                                std::uint32_t primitive) {
    const PackedVertex &v0 = src.v[i0], &v1 = src.v[i1], &v2 = src.v[i2];
    const std::int64_t area = signed_area2<std::int64_t>(v0.x, v0.y, v1.x, v1.y, v2.x, v2.y);
    if (area == 0) return SetupStatus::degenerate;
    const bool ccw = area > 0;
    if (!cull_keeps(c.draw->cull, c.draw->front_face, ccw, !ccw)) return SetupStatus::culled;
    const PixelRect box = intersect(pixel_box(v0, v1, v2), scissor);
    if (box.empty()) return SetupStatus::visible;
    const std::uint32_t v[3] = {i0, ccw ? i1 : i2, ccw ? i2 : i1};
    const std::uint32_t slot = provoking == v[0] ? 0u : provoking == v[1] ? 1u : 2u;
    add_record(c, {{v[0], v[1], v[2]}, record_pool | slot << 2 | (ccw ? 0u : record_cw), primitive}, box, bands);
    return SetupStatus::visible;
}

// A triangle that crosses a clip plane: the reference clipper, its polygon
// projected and snapped as setup does, the fan binned from the chunk's pool.
inline void clip_and_bin(TriChunk& c, const PixelRect& scissor, std::uint32_t i[3], std::uint32_t crossing, int bands,
                         std::uint32_t primitive) {
    const FastDraw& d = *c.draw;
    const VertexArrays& va = d.vertices;
    ClipVertex v[3];
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t j = i[k];
        // The position the vertex stage snapped, bit for bit.
        v[k].position = d.program ? va.clip[j]
                        : d.mesh  ? transform_point(d.uniforms.mvp, d.mesh->positions[j])
                                  : d.clip[j].position;
        const int nv = va.varying_count;
        for (int q = 0; q < nv; ++q)
            v[k].varyings[std::size_t(q)] = va.varyings[std::size_t(j) * std::size_t(nv) + std::size_t(q)];
        float rgb[3];
        colour_of(va.v[j], rgb);
        v[k].colour = {rgb[0], rgb[1], rgb[2], 1.0f};
        if (d.uniforms.per_pixel) {
            const EyeVertex& e = va.eye[j];
            v[k].eye_position = {e.px, e.py, e.pz};
            v[k].eye_normal = {e.nx, e.ny, e.nz};
        }
    }
    if (d.raster.shading == Shading::flat) v[0].colour = v[1].colour = v[2].colour;
    for (int q = 0; q < va.varying_count; ++q)  // flat varyings: the provoking vertex's, as flat colour
        if (d.program_flat & (1u << q))
            v[0].varyings[std::size_t(q)] = v[1].varyings[std::size_t(q)] = v[2].varyings[std::size_t(q)];
    const ClipPolygon poly = clip_triangle(d.uniforms.volume, v[0], v[1], v[2], crossing);
    if (poly.count < 3) {
        ++c.stats.outside;
        return;
    }
    const Viewport& vp = d.uniforms.viewport;
    const auto base = std::uint32_t(c.pool.v.size());
    const SnappedPolygon sp = snap_polygon(poly, vp);
    const Fan& fan = sp.fan;
    for (int k = 0; k < poly.count; ++k) {
        const std::size_t q = std::size_t(k);
        push_vertex(c.pool, sp.x[q], sp.y[q], window_depth(sp.in[q].ndc.ndc.z), sp.in[q].ndc.inv_w, poly.vertices[q],
                    d.uniforms.per_pixel);
    }
    if (fan.folded) {  // drawn by winding number, exactly as the reference does (draw_triangle)
        FoldedPolygon f;
        const SetupStatus s =
            setup_folded(sp.in.data(), sp.x, sp.y, poly.count, fan, vp, scissor, d.cull, d.front_face, f);
        if (s == SetupStatus::visible && !f.bounds.empty()) {
            add_record(
                c,
                {{std::uint32_t(c.folds.size()), 0, 0}, record_folded | (fan.winding > 0 ? 0u : record_cw), primitive},
                f.bounds, bands);
            c.folds.push_back(f);
        }
        count_setup(c.stats, s);
        return;
    }
    const auto bin_piece = [&](int i0, int i1, int i2) {
        const std::uint32_t apex = base + std::uint32_t(i0);  // also the provoking vertex
        return bin_triangle(c, scissor, c.pool, apex, base + std::uint32_t(i1), base + std::uint32_t(i2), apex, bands,
                            primitive);
    };
    count_setup(c.stats, draw_fan(fan, poly.count, bin_piece));
}

}  // namespace scanrast::fast
#endif  // SCANRAST_CXX20
