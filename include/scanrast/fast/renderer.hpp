#pragma once
// The fast path: the same stages as the reference, over SIMD lanes and
// threads, for RGBA8 framebuffers.
//
//   draw(mesh, pipeline)  queues a draw (checked at once, as draw() checks)
//   clear(colour, depth)  queues a clear
//   flush(framebuffer)    runs them all:
//     1. geometry, one task per small draw or per chunk of triangles of a
//        large one: the vertex stage in batches of simd::width vertices for
//        the vertices the task's triangles index (each vertex chunk lit once,
//        by the first task to reach it), then, while those are in cache,
//        assembly, cull & clip, the facing test and binning into bands of rows
//     2. per band (one thread each, any order): the clear, then every
//        triangle of every chunk in submission order
//
// Each pixel is written by one band, in submission order, from values that
// do not depend on the thread that computed them: the image is the same bit
// for bit for any thread count. Coverage is the reference's, pixel for
// pixel; colour agrees within 1/255 and depth within 1e-6.

#include <algorithm>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

#include "../detail/config.hpp"
#include "../detail/numeric.hpp"
#include "../framebuffer.hpp"
#include "../mesh.hpp"
#include "../state.hpp"
#include "band.hpp"
#include "bin.hpp"
#include "threads.hpp"

namespace scanrast {

// Where the last flush() spent its time (wall clock, milliseconds): the
// vertex stage and binning (one stage, see above), and the bands.
struct FlushTimings {
    double geometry_ms = 0, raster_ms = 0;
};

// Reusable state of the fast path: worker threads and scratch memory, kept
// from frame to frame.
class Renderer {
public:
    // `threads` in all (the caller's included); 0 means one per hardware thread.
    explicit Renderer(int threads = 1)
        : pool_(threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()))) {}

    int threads() const noexcept { return pool_.size(); }
    const FlushTimings& last_timings() const noexcept { return timings_; }

    // Queues a clear of the whole framebuffer (done band by band in flush).
    void clear(glm::vec4 colour, float depth = 1.0f) {
        if (!draws_used_) {
            clear_colour_ = colour;
            clear_depth_ = depth;
        } else {
            pending_clear_after_draws_ = true;  // a clear after draws: flush order matters
            clear_colour_ = colour;
            clear_depth_ = depth;
        }
        has_clear_ = true;
    }

    // Queues a draw; checks it as draw() does (throws scanrast::error before
    // anything changes). `mesh` must stay alive until flush().
    void draw(const Mesh& mesh, const Pipeline& p) {
        validate_structure(mesh, p.lighting);  // the index values are checked by binning, with index_error
        validate(p);
        if (pending_clear_after_draws_) throw error("Renderer: clear() after draw() needs a flush() in between");
        if (draws_used_ == draws_.size()) draws_.push_back(std::make_unique<fast::FastDraw>());
        fast::FastDraw& d = *draws_[draws_used_++];
        d.mesh = &mesh;
        const VertexTransform t({p.model, p.view, p.projection});
        d.uniforms.mvp = t.model_view_projection;
        d.uniforms.model_view = t.model_view;
        d.uniforms.normal = t.normal;
        d.uniforms.lighting = p.lighting;
        d.uniforms.per_pixel = p.lighting && p.options.shading == Shading::phong;
        d.uniforms.model = p.lighting_model;
        d.uniforms.material = p.material;
        d.uniforms.global_ambient = p.global_ambient;
        d.uniforms.lights = eye_space_lights(p);
        d.uniforms.lights_prepared = fast::prepare_lights(d.uniforms.material, d.uniforms.lights);
        d.raster = p.options.raster_state();
        if (d.raster.shading == Shading::phong) d.raster.shading = Shading::gouraud;  // unlit: as draw() does
        d.cull = p.options.cull;
        d.front_face = p.options.front_face;
        viewports_.resize(draws_used_);
        viewports_[draws_used_ - 1] = p.options.viewport;
    }

    // Runs the queued clear and draws into fb and empties the queue.
    Stats flush(Framebuffer& fb) {
        const int width = fb.width(), height = fb.height();
        const int bands = (height + fast::band_rows - 1) / fast::band_rows;
        // Viewports depend on the framebuffer: check them all before any work.
        for (std::size_t i = 0; i < draws_used_; ++i) {
            fast::FastDraw& d = *draws_[i];
            const Viewport v = viewports_[i].value_or(Viewport{0, 0, width, height});
            try {
                validate(v);
            } catch (...) {
                draws_used_ = 0;  // the queue is dropped with the error, as after any failed flush
                has_clear_ = pending_clear_after_draws_ = false;
                throw;
            }
            d.uniforms.viewport = v;
            d.uniforms.volume = clip_volume(v.x, v.y, v.width, v.height);
            d.vertices.resize(fast::padded(d.mesh->positions.size()), d.uniforms.per_pixel);
        }
        // The triangle chunks (binning tasks) of every draw.
        std::size_t nchunks = 0;
        for (std::size_t i = 0; i < draws_used_; ++i)
            nchunks += (draws_[i]->mesh->triangle_count() + fast::triangle_chunk - 1) / fast::triangle_chunk;
        if (chunks_.size() < nchunks) chunks_.resize(nchunks);
        chunk_scissor_.resize(nchunks);
        std::vector<std::size_t> first_chunk(draws_used_ + 1, 0);
        for (std::size_t i = 0, c = 0; i < draws_used_; ++i) {
            first_chunk[i] = c;
            const PixelRect scissor = detail::scissor_of(draws_[i]->uniforms.viewport, width, height);
            const std::size_t n = draws_[i]->mesh->triangle_count();
            for (std::size_t b = 0; b < n; b += fast::triangle_chunk, ++c) {
                fast::TriChunk& ch = chunks_[c];
                ch.draw = draws_[i].get();
                ch.begin = b;
                ch.end = std::min(n, b + fast::triangle_chunk);
                ch.records.clear();
                ch.bins.resize(std::size_t(bands));
                for (auto& bin : ch.bins) bin.clear();
                ch.pool.v.clear();
                ch.pool.eye.clear();
                ch.folds.clear();
                ch.stats = {};
                ch.bad_index = SIZE_MAX;
                chunk_scissor_[c] = scissor;
            }
        }
        first_chunk[draws_used_] = nchunks;
        const auto t0 = std::chrono::steady_clock::now();
        // 1. Vertex stage and binning, one task per small draw (lit, then
        // binned while its vertices are in this core's cache) or per triangle
        // chunk of a large draw: the chunk lights the vertex chunks its
        // indices reach that no task has lit yet, then bins its triangles
        // from the cache. A vertex chunk is lit by one task, whichever claims
        // it first; the others wait for it.
        struct GeometryTask {
            std::size_t draw, chunk;  // chunk: SIZE_MAX for a small draw's task
        };
        std::vector<GeometryTask> tasks;
        for (std::size_t i = 0; i < draws_used_; ++i) {
            fast::FastDraw& d = *draws_[i];
            const std::size_t n = d.mesh->positions.size();
            if (n <= fast::small_draw_vertices) {
                tasks.push_back({i, SIZE_MAX});
                continue;
            }
            d.lit.reset(n);
            for (std::size_t c = first_chunk[i]; c < first_chunk[i + 1]; ++c) tasks.push_back({i, c});
        }
        pool_.parallel_for(tasks.size(), [&](std::size_t k) {
            const GeometryTask& task = tasks[k];
            fast::FastDraw& d = *draws_[task.draw];
            if (task.chunk == SIZE_MAX) {
                const std::uint32_t code = fast::fast_vertex_stage(*d.mesh, d.uniforms, 0, d.mesh->positions.size(), d.vertices);
                for (std::size_t c = first_chunk[task.draw]; c < first_chunk[task.draw + 1]; ++c)
                    fast::bin_chunk(chunks_[c], chunk_scissor_[c], bands, code);
                return;
            }
            fast::TriChunk& ch = chunks_[task.chunk];
            const std::uint32_t code = fast::light_indexed(d, ch.begin, ch.end);
            fast::bin_chunk(ch, chunk_scissor_[task.chunk], bands, code);
        });
        for (std::size_t c = 0; c < nchunks; ++c)
            if (chunks_[c].bad_index != SIZE_MAX) {
                const Mesh& m = *chunks_[c].draw->mesh;
                draws_used_ = 0;
                has_clear_ = pending_clear_after_draws_ = false;
                throw index_error(m.indices[chunks_[c].bad_index], chunks_[c].bad_index, m.positions.size());
            }
        const auto t1 = std::chrono::steady_clock::now();
        // 2. Bands.
        std::vector<fast::ShadeCounts> band_counts(static_cast<std::size_t>(bands));
        std::uint32_t* colour = reinterpret_cast<std::uint32_t*>(fb.colour_pixels().data());
        float* depth = fb.depth_values().data();
        Rgba8 clear_px = to_rgba8(clear_colour_);
        std::uint32_t clear_value;
        std::memcpy(&clear_value, &clear_px, 4);
        pool_.parallel_for(std::size_t(bands), [&](std::size_t b) {
            // Counted here and stored once: neighbouring bands' counts share a
            // cache line, and threads updating them per triangle would fight over it.
            fast::ShadeCounts counts;
            const int y0 = int(b) * fast::band_rows, y1 = std::min(height, y0 + fast::band_rows);
            if (has_clear_) {
                // Window rows [y0, y1) are memory rows from that of y1 - 1 to that of y0.
                const std::size_t from = std::size_t(memory_row(height, y1 - 1)) * std::size_t(width);
                const std::size_t to = std::size_t(memory_row(height, y0) + 1) * std::size_t(width);
                std::uint32_t depth_bits;
                std::memcpy(&depth_bits, &clear_depth_, 4);
                detail::fill_words(colour + from, clear_value, to - from);
                detail::fill_words(depth + from, depth_bits, to - from);
            }
            for (std::size_t c = 0; c < nchunks; ++c) {
                const PixelRect clip = intersect(chunk_scissor_[c], {0, y0, width, y1});
                fast::draw_band(chunks_[c], b, {colour, depth, width, height, clip}, counts);
            }
            band_counts[b] = counts;
        });
        const auto t2 = std::chrono::steady_clock::now();
        const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
        timings_ = {ms(t1 - t0), ms(t2 - t1)};
        Stats total;
        for (std::size_t c = 0; c < nchunks; ++c) total += chunks_[c].stats;
        for (const fast::ShadeCounts& n : band_counts) {
            total.fragments_shaded += n.fragments;
            total.fragments_passed += n.passed;
        }
        draws_used_ = 0;
        has_clear_ = pending_clear_after_draws_ = false;
        return total;
    }

private:
    fast::ThreadPool pool_;
    std::vector<std::unique_ptr<fast::FastDraw>> draws_;
    std::vector<std::optional<Viewport>> viewports_;
    std::size_t draws_used_ = 0;
    std::vector<fast::TriChunk> chunks_;
    std::vector<PixelRect> chunk_scissor_;
    bool has_clear_ = false, pending_clear_after_draws_ = false;
    glm::vec4 clear_colour_{0.0f, 0.0f, 0.0f, 1.0f};
    float clear_depth_ = 1.0f;
    FlushTimings timings_;
};

namespace fast {
// One draw on the fast path, as draw() runs it.
inline Stats draw(Framebuffer& fb, const Mesh& mesh, const Pipeline& p) {
    Renderer r(p.options.threads);
    r.draw(mesh, p);
    return r.flush(fb);
}
}  // namespace fast

}  // namespace scanrast
