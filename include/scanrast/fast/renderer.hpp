#pragma once
// The fast path: the same stages as the reference, over SIMD lanes and
// threads, for RGBA8 framebuffers.
//
//   draw(mesh, pipeline)  queues a draw (checked at once, as draw() checks)
//   clear(colour, depth)  queues a clear
//   flush(framebuffer)    runs them all, in the order they were queued:
//     1. geometry, one task per small draw or per chunk of triangles of a
//        large one: the vertex stage in batches of simd::width vertices for
//        the vertices the task's triangles index (each vertex chunk lit once,
//        by the first task to reach it), then, while those are in cache,
//        assembly, cull & clip, the facing test and binning into bands of rows
//     2. per band (one thread each, any order): the queue in order, each
//        clear of the band's rows and every triangle of every chunk of
//        each draw, in submission order
//
// Each pixel is written by one band, in submission order, from values that
// do not depend on the thread that computed them: the image is the same bit
// for bit for any thread count. Coverage is the reference's, pixel for
// pixel; colour agrees within 1/255 and depth within 1e-6.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

#include "../detail/config.hpp"
#if SCANRAST_CXX20
#include "../detail/numeric.hpp"
#include "../framebuffer.hpp"
#include "../mesh.hpp"
#include "../state.hpp"
#include "bin.hpp"
#include "dispatch.hpp"
#include "../program.hpp"
#include "threads.hpp"

namespace scanrast {

class Renderer;
namespace fast {
// A thread count as Options::threads and Renderer take it: 0 is one per
// hardware thread; a negative count is an error.
inline int thread_count(int threads) {
    if (threads < 0)
        throw error("thread count " + std::to_string(threads) + " is negative (0 means one per hardware thread)");
    return threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()));
}
Stats draw_clip(Framebuffer& fb, std::span<const ClipVertex> vertices, std::span<const std::uint32_t> indices,
                bool triangle_list, const Options& o);

// What the built-in lighting reads of a pipeline (the viewport and clip
// volume are the framebuffer's, set at flush).
inline void vertex_uniforms(const Pipeline& p, VertexUniforms& u) {
    const VertexTransform t({p.model, p.view, p.projection});
    u.mvp = t.model_view_projection;
    u.model_view = t.model_view;
    u.normal = t.normal;
    u.lighting = p.lighting;
    u.per_pixel = p.lighting && p.options.shading == Shading::phong;
    u.model = p.lighting_model;
    u.material = p.material;
    u.global_ambient = p.global_ambient;
    u.lights = eye_space_lights(p);
    u.lights_prepared = prepare_lights(u.material, u.lights);
    u.texture = p.texture;
    u.sampler = p.sampler;
    u.alpha_cutoff = p.alpha_cutoff;
}
}  // namespace fast

namespace detail {
// A textured draw needs texture coordinates (both paths check it first).
inline void check_texture_coordinates(const Mesh& mesh, const Pipeline& p) {
    if (p.texture != nullptr && mesh.texcoords.empty() && !mesh.positions.empty())
        throw error("Pipeline::texture is set but the mesh has no texture coordinates (Mesh::texcoords)");
}
}  // namespace detail

// Where the last flush() spent its time (wall clock, milliseconds): the
// vertex stage and binning (one stage, see above), and the bands.
struct FlushTimings {
    double geometry_ms = 0, raster_ms = 0;
};

// Reusable state of the fast path: worker threads and scratch memory, kept
// from frame to frame, and the SIMD width it draws with. The thread count
// and the width are fixed at construction, and every
// draw must agree with it: draw() throws scanrast::error for a Pipeline
// whose options.threads is not threads() (0 meaning one per hardware
// thread) or whose options.path is Path::reference, rather than draw in a
// way the options did not ask for.
class Renderer {
public:
    // `threads` in all (the caller's included); 0 means one per hardware
    // thread. `simd_width` 16, 8, 4 or 1, or 0 for scanrast::simd_width()'s.
    // Throws scanrast::error for a negative count or a width this program
    // or CPU cannot run.
    explicit Renderer(int threads = 1, int simd_width = 0)
        : kernels_(simd_width == 0 ? &fast::active_kernels() : &fast::kernels_for(simd_width)),
          pool_(fast::thread_count(threads)) {}

    int threads() const noexcept { return pool_.size(); }
    int simd_width() const noexcept { return kernels_->width; }
    const char* simd_name() const noexcept { return kernels_->name; }
    const fast::Kernels& kernels() const noexcept { return *kernels_; }
    const FlushTimings& last_timings() const noexcept { return timings_; }

    // Queues a clear of the whole framebuffer. Clears and draws run in the
    // order they were queued (each band runs the queue in order).
    void clear(glm::vec4 colour, float depth = 1.0f) {
        Rgba8 px = to_rgba8(colour);
        Op op{true, 0, 0, depth, colour};
        std::memcpy(&op.colour, &px, 4);
        if (!ops_.empty() && ops_.back().clear)
            ops_.back() = op;  // it overwrites every pixel the one before wrote
        else
            ops_.push_back(op);
    }

    // Queues a draw; checks it as draw() does (throws scanrast::error before
    // anything changes). `mesh` must stay alive until flush().
    void draw(const Mesh& mesh, const Pipeline& p) {
        validate_structure(mesh, p.lighting);  // the index values are checked by binning, with index_error
        validate(p);
        detail::check_texture_coordinates(mesh, p);
        check_options(p.options, true);  // blending and masks: through the lighting programs
        fast::FastDraw& d = next_draw();
        d.mesh = &mesh;
        d.clip = nullptr;
        d.program = nullptr;
        d.indices = mesh.indices.data();
        d.index_count = mesh.indices.size();
        d.vertex_count = mesh.positions.size();
        fast::vertex_uniforms(p, d.uniforms);
        queue_draw(d, p.options);
        const Options& o = p.options;
        if (o.blend != BlendMode::none || !o.colour_mask.all() || (p.lighting && p.material.alpha != 1.0f) ||
            p.needs_program())
            use_lit_program(d);
    }
    // A temporary mesh would be gone before flush() reads it.
    void draw(Mesh&&, const Pipeline&) = delete;

    // Queues a draw of `mesh` with a user program (program.hpp), given its
    // uniforms; both must stay alive until flush(). Blending and colour
    // masks as Options says; any framebuffer format.
    template <class Uniforms> void draw(const Mesh& mesh, const Uniforms& uniforms, const Options& o) {
        const detail::ProgramKernels* k = detail::ProgramTable<Uniforms>::for_width(simd_width());
        if (k == nullptr) throw error("this program is not compiled for SIMD width " + std::to_string(simd_width()));
        draw_program(mesh, &uniforms, *k, o);
    }
    template <class Uniforms> void draw(Mesh&&, const Uniforms&, const Options&) = delete;

    // The same with a program's table of this Renderer's width.
    void draw_program(const Mesh& mesh, const void* uniforms, const detail::ProgramKernels& k, const Options& o) {
        validate_structure(mesh, false);
        check_options(o, true);
        if (k.width != simd_width())
            throw error("program compiled for SIMD width " + std::to_string(k.width) +
                        " drawn by a Renderer of width " + std::to_string(simd_width()));
        fast::FastDraw& d = next_draw();
        d.mesh = &mesh;
        d.clip = nullptr;
        d.indices = mesh.indices.data();
        d.index_count = mesh.indices.size();
        d.vertex_count = mesh.positions.size();
        d.uniforms.lighting = false;
        d.uniforms.per_pixel = false;
        d.uniforms.lights.clear();
        d.uniforms.lights_prepared.clear();
        d.uniforms.texture = nullptr;
        d.program = &k;
        d.program_uniforms = uniforms;
        d.program_flat = detail::flat_varyings(k, o.shading == Shading::flat);
        queue_draw(d, o);
    }

    // Runs the queued clears and draws into fb, in queue order, and empties the queue.
    Stats flush(Framebuffer& fb) { return flush(fb.view()); }
    // The same into a view (validated first): any format and row stride,
    // with or without depth. The built-in lighting draws RGBA8 views whose
    // rows have no gap only (as Framebuffer's); scanrast::error otherwise.
    Stats flush(const FramebufferView& fb) {
        struct Drop {  // the queue is emptied however flush() ends, an error included
            Renderer& r;
            ~Drop() {
                r.draws_used_ = 0;
                r.ops_.clear();
            }
        } drop{*this};
        validate(fb);
        const int width = fb.width(), height = fb.height();
        const int bands = (height + fast::band_rows - 1) / fast::band_rows;
        const std::ptrdiff_t tight = std::ptrdiff_t(width) * 4;
        const bool owned_like = fb.colour.format == PixelFormat::rgba8 && fb.colour.stride_bytes == tight &&
                                fb.has_depth() && fb.depth.stride_bytes == tight &&
                                reinterpret_cast<std::uintptr_t>(fb.colour.data) % 4 == 0 &&
                                reinterpret_cast<std::uintptr_t>(fb.depth.data) % 4 == 0;
        for (std::size_t i = 0; i < draws_used_; ++i)
            if (!draws_[i]->program && draws_[i]->mesh && !owned_like) use_lit_program(*draws_[i]);
        for (std::size_t i = 0; i < draws_used_; ++i)
            if (!draws_[i]->program && !owned_like)
                throw error("Path::fast draws the built-in lighting into RGBA8 framebuffers with depth and rows of " +
                            std::string("no gap only (this target: ") + format_name(fb.colour.format) +
                            "); draw it with a program or on Path::reference");
        // Viewports depend on the framebuffer: check them all before any work.
        for (std::size_t i = 0; i < draws_used_; ++i) {
            fast::FastDraw& d = *draws_[i];
            const Viewport v = viewports_[i].value_or(Viewport{0, 0, width, height});
            validate(v);
            d.uniforms.viewport = v;
            d.uniforms.volume = clip_volume(v.x, v.y, v.width, v.height);
            d.vertices.resize(fast::padded(d.vertex_count), d.uniforms.per_pixel,
                              d.program ? d.program->varying_count : -1);
        }
        // The triangle chunks (binning tasks) of every draw.
        std::size_t nchunks = 0;
        for (std::size_t i = 0; i < draws_used_; ++i)
            nchunks += (draws_[i]->triangle_count() + fast::triangle_chunk - 1) / fast::triangle_chunk;
        if (chunks_.size() < nchunks) chunks_.resize(nchunks);
        chunk_scissor_.resize(nchunks);
        std::vector<std::size_t> first_chunk(draws_used_ + 1, 0);
        for (std::size_t i = 0, c = 0; i < draws_used_; ++i) {
            first_chunk[i] = c;
            const PixelRect scissor = detail::scissor_of(draws_[i]->uniforms.viewport, width, height);
            const std::size_t n = draws_[i]->triangle_count();
            for (std::size_t b = 0; b < n; b += fast::triangle_chunk, ++c) {
                fast::TriChunk& ch = chunks_[c];
                ch.draw = draws_[i].get();
                ch.begin = b;
                ch.end = std::min(n, b + fast::triangle_chunk);
                ch.records.clear();
                ch.bins.resize(std::size_t(bands));
                for (auto& bin : ch.bins) bin.clear();
                ch.pool.clear();
                ch.pool.varying_count = draws_[i]->vertices.varying_count;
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
            const std::size_t n = d.vertex_count;
            if (n <= fast::small_draw_vertices) {
                tasks.push_back({i, SIZE_MAX});
                continue;
            }
            d.lit.reset(n);
            for (std::size_t c = first_chunk[i]; c < first_chunk[i + 1]; ++c) tasks.push_back({i, c});
        }
        const fast::Kernels& k = *kernels_;
        pool_.parallel_for(tasks.size(), [&](std::size_t t) {
            const GeometryTask& task = tasks[t];
            fast::FastDraw& d = *draws_[task.draw];
            if (task.chunk == SIZE_MAX) {
                const std::uint32_t code = k.vertex_stage(d, 0, d.vertex_count);
                for (std::size_t c = first_chunk[task.draw]; c < first_chunk[task.draw + 1]; ++c)
                    k.bin_chunk(chunks_[c], chunk_scissor_[c], bands, code);
                return;
            }
            fast::TriChunk& ch = chunks_[task.chunk];
            const std::uint32_t code = k.light_indexed(d, ch.begin, ch.end);
            k.bin_chunk(ch, chunk_scissor_[task.chunk], bands, code);
        });
        for (std::size_t c = 0; c < nchunks; ++c)
            if (chunks_[c].bad_index != SIZE_MAX) {
                const fast::FastDraw& d = *chunks_[c].draw;
                throw index_error(d.indices[chunks_[c].bad_index], chunks_[c].bad_index, d.vertex_count);
            }
        const auto t1 = std::chrono::steady_clock::now();
        // 2. Bands: each runs the queue in order, clears and its bins of each draw's chunks.
        std::vector<fast::ShadeCounts> band_counts(static_cast<std::size_t>(bands));
        auto* colour = static_cast<std::byte*>(fb.colour.data);
        auto* depth = static_cast<std::byte*>(fb.depth.data);
        const fast::BandTarget whole{
            owned_like ? reinterpret_cast<std::uint32_t*>(colour) : nullptr,
            owned_like ? reinterpret_cast<float*>(depth) : nullptr,
            width,
            height,
            {0, 0, width, height},
            colour,
            fb.colour.stride_bytes,
            fb.colour.format,
            reinterpret_cast<std::uintptr_t>(colour) % 4 == 0 && fb.colour.stride_bytes % 4 == 0,
            fb.has_depth() ? depth : nullptr,
            fb.depth.stride_bytes,
            reinterpret_cast<std::uintptr_t>(depth) % 4 == 0 && fb.depth.stride_bytes % 4 == 0};
        pool_.parallel_for(std::size_t(bands), [&](std::size_t b) {
            // Counted here and stored once: neighbouring bands' counts share a
            // cache line, and threads updating them per triangle would fight over it.
            fast::ShadeCounts counts;
            const int y0 = int(b) * fast::band_rows, y1 = std::min(height, y0 + fast::band_rows);
            for (const Op& op : ops_) {
                if (op.clear) {
                    clear_rows(fb, owned_like, y0, y1, op);
                    continue;
                }
                for (std::size_t c = first_chunk[op.draw]; c < first_chunk[op.draw + 1]; ++c) {
                    fast::BandTarget bt = whole;
                    bt.clip = intersect(chunk_scissor_[c], {0, y0, width, y1});
                    const fast::FastDraw& d = *chunks_[c].draw;
                    if (d.program)
                        d.program->draw_band(chunks_[c], b, bt, counts);
                    else
                        k.draw_band(chunks_[c], b, bt, counts);
                }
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
        return total;
    }

private:
    friend Stats fast::draw_clip(Framebuffer&, std::span<const ClipVertex>, std::span<const std::uint32_t>, bool,
                                 const Options&);

    // A queued clear (colour as its RGBA8 word) or draw (its index in draws_).
    struct Op {
        bool clear;
        std::size_t draw;
        std::uint32_t colour;
        float depth;
        glm::vec4 colour_f{0.0f};
    };

    // Window rows [y0, y1) of fb cleared as `op` says (memory rows from
    // that of y1 - 1 to that of y0).
    static void clear_rows(const FramebufferView& fb, bool owned_like, int y0, int y1, const Op& op) {
        const int width = fb.width(), height = fb.height();
        const int first = memory_row(height, y1 - 1), last = memory_row(height, y0);
        if (owned_like) {
            const std::size_t from = std::size_t(first) * std::size_t(width),
                              to = std::size_t(last + 1) * std::size_t(width);
            std::uint32_t depth_bits;
            std::memcpy(&depth_bits, &op.depth, 4);
            detail::fill_words(static_cast<std::uint32_t*>(fb.colour.data) + from, op.colour, to - from);
            detail::fill_words(static_cast<float*>(fb.depth.data) + from, depth_bits, to - from);
            return;
        }
        ColourView rows = fb.colour;
        rows.data = static_cast<std::byte*>(fb.colour.data) + std::ptrdiff_t(first) * fb.colour.stride_bytes;
        rows.height = last + 1 - first;
        rows.clear(op.colour_f);
        if (!fb.has_depth()) return;
        DepthView depth_rows = fb.depth;
        depth_rows.data = static_cast<std::byte*>(fb.depth.data) + std::ptrdiff_t(first) * fb.depth.stride_bytes;
        depth_rows.height = last + 1 - first;
        depth_rows.clear(op.depth);
    }

    void check_options(const Options& o, bool program = false) const {
        if (!program) detail::require_fast_path(o);  // blending and colour masks: state.hpp
        if (o.path == Path::reference)
            throw error(
                "Renderer draws on Path::fast only, but Options::path is Path::reference "
                "(draw it with scanrast::draw)");
        if (o.threads < 0 || fast::thread_count(o.threads) != threads())
            throw error("Options::threads is " + std::to_string(o.threads) + " but this Renderer has " +
                        std::to_string(threads()) +
                        " threads (fixed when it was made; 0 means one per hardware thread)");
    }
    // A queued draw of the built-in lighting, to be drawn through its
    // programs (programs/gouraud.hpp, flat shading included, and phong.hpp):
    // for blending, masks, alpha and targets other than an owned RGBA8
    // framebuffer.
    void use_lit_program(fast::FastDraw& d) const {
        const int w = simd_width();
        const detail::GouraudUniforms u{&d.uniforms, !d.mesh->colours.empty()};
        const detail::ProgramKernels* k = nullptr;
        if (d.uniforms.per_pixel) {
            static_cast<detail::GouraudUniforms&>(d.phong_uniforms) = u;
            d.program_uniforms = &d.phong_uniforms;
            k = detail::ProgramTable<detail::PhongUniforms>::for_width(w);
        } else {
            d.gouraud_uniforms = u;
            d.program_uniforms = &d.gouraud_uniforms;
            k = detail::ProgramTable<detail::GouraudUniforms>::for_width(w);
        }
        d.program = k;
        d.program_flat = detail::flat_varyings(*k, d.raster.shading == Shading::flat) |
                         detail::unused_texcoords(d.uniforms);
    }

    // The slot of the next draw; it is queued (draws_used_ counts it) by queue_draw only.
    fast::FastDraw& next_draw() {
        if (draws_used_ == draws_.size()) draws_.push_back(std::make_unique<fast::FastDraw>());
        return *draws_[draws_used_];
    }
    void queue_draw(fast::FastDraw& d, const Options& o) {
        d.raster = o.raster_state();
        if (d.raster.shading == Shading::phong && !d.uniforms.per_pixel)
            d.raster.shading = Shading::gouraud;  // unlit or clip-space input: as draw() does
        d.cull = o.cull;
        d.front_face = o.front_face;
        viewports_.resize(draws_used_ + 1);
        viewports_[draws_used_] = o.viewport;
        ops_.push_back({false, draws_used_, 0, 0.0f, glm::vec4(0.0f)});
        ++draws_used_;
    }
    // Clip-space input (draw_indexed, draw_triangles): the default shader,
    // RGBA8. A triangle list has the indices 0, 1, ..., n - 1.
    void draw_clip(std::span<const ClipVertex> vertices, std::span<const std::uint32_t> indices, bool triangle_list,
                   const Options& o) {
        check_options(o);
        fast::FastDraw& d = next_draw();
        d.mesh = nullptr;
        d.program = nullptr;
        d.clip = vertices.data();
        d.vertex_count = vertices.size();
        if (triangle_list) {
            d.own_indices.resize(vertices.size());
            for (std::size_t i = 0; i < vertices.size(); ++i) d.own_indices[i] = std::uint32_t(i);
            indices = d.own_indices;
        }
        d.indices = indices.data();
        d.index_count = indices.size();
        d.uniforms.lighting = false;
        d.uniforms.per_pixel = false;
        d.uniforms.lights.clear();
        d.uniforms.lights_prepared.clear();
        queue_draw(d, o);
    }

    const fast::Kernels* kernels_;
    fast::ThreadPool pool_;
    std::vector<std::unique_ptr<fast::FastDraw>> draws_;
    std::vector<std::optional<Viewport>> viewports_;
    std::size_t draws_used_ = 0;
    std::vector<Op> ops_;
    std::vector<fast::TriChunk> chunks_;
    std::vector<PixelRect> chunk_scissor_;
    FlushTimings timings_;
};

namespace detail {
// Clip-space vertices as a mesh for the programs that draw them (ClipColour,
// RawTextured): the clip position as attribute 0 (and its xyz as the
// position), the colour and its alpha; a triangle list's indices 0 .. n - 1.
inline Mesh clip_space_mesh(std::span<const ClipVertex> vertices, std::span<const std::uint32_t> indices,
                            bool triangle_list) {
    if (vertices.size() > UINT32_MAX)
        throw error("vertex count " + std::to_string(vertices.size()) + " is over 2^32 - 1");
    Mesh m;
    m.positions.resize(vertices.size());
    m.colours.resize(vertices.size());
    m.alphas.resize(vertices.size());
    m.attributes.push_back({4, std::vector<float>(4 * vertices.size())});
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        const ClipVertex& v = vertices[i];
        m.positions[i] = glm::vec3(v.position);
        m.colours[i] = glm::vec3(v.colour);
        m.alphas[i] = v.colour.a;
        for (int c = 0; c < 4; ++c) m.attributes[0].values[4 * i + std::size_t(c)] = v.position[c];
    }
    if (triangle_list) {
        m.indices.resize(vertices.size());
        for (std::size_t i = 0; i < vertices.size(); ++i) m.indices[i] = std::uint32_t(i);
    } else {
        m.indices.assign(indices.begin(), indices.end());
    }
    return m;
}
}  // namespace detail

namespace fast {
// The Renderer that draw() and draw_clip() use on the calling thread: one
// per thread (never shared, so no locking and no order between threads),
// made again when a draw asks for another thread count or the SIMD width
// has been changed (set_simd_width). Its workers sleep
// between draws and, with its scratch memory (as much as the largest draw
// needed), live until the calling thread exits.
inline Renderer& thread_renderer(int threads) {
    thread_local std::unique_ptr<Renderer> cached;
    const int n = thread_count(threads);
    const Kernels& k = active_kernels();
    if (!cached || cached->threads() != n || &cached->kernels() != &k) {
        cached.reset();  // its workers end before the new ones start
        cached = std::make_unique<Renderer>(n, k.width);
    }
    return *cached;
}

// One draw on the fast path, as draw() runs it.
inline Stats draw(const FramebufferView& fb, const Mesh& mesh, const Pipeline& p) {
    Renderer& r = thread_renderer(p.options.threads);
    r.draw(mesh, p);
    return r.flush(fb);
}
inline Stats draw(Framebuffer& fb, const Mesh& mesh, const Pipeline& p) { return draw(fb.view(), mesh, p); }

// Clip-space vertices on the fast path, as draw_indexed() and
// draw_triangles() (triangle_list: every three vertices one triangle) run
// them; the caller has checked the indices (or the vertex count). Colours must be in
// [0, 1] with alpha 1: the fast path stores vertex colours clamped, where
// the reference interpolates them as given.
// Whether the built-in rasterizer takes these vertex colours: each channel
// in [0, 1] (NaN is not), alpha exactly 1.
inline bool colours_built_in(std::span<const ClipVertex> vertices) noexcept {
    const auto unit = [](float c) { return c >= 0.0f && c <= 1.0f; };
    for (const ClipVertex& v : vertices)
        if (!(unit(v.colour.r) && unit(v.colour.g) && unit(v.colour.b) && v.colour.a == 1.0f)) return false;
    return true;
}
inline Stats draw_clip(Framebuffer& fb, std::span<const ClipVertex> vertices, std::span<const std::uint32_t> indices,
                       bool triangle_list, const Options& o) {
    if (!colours_built_in(vertices))
        throw error(
                "Path::fast takes vertex colours in [0, 1] with alpha 1; set Options::path to "
                "Path::reference for others");
    if (vertices.size() > UINT32_MAX)
        throw error("vertex count " + std::to_string(vertices.size()) + " is over 2^32 - 1");
    Renderer& r = thread_renderer(o.threads);
    r.draw_clip(vertices, indices, triangle_list, o);
    return r.flush(fb);
}

// Clip-space vertices on the fast path through the ClipColour programs
// (programs/clip_colour.hpp): any target, blending, colour masks, colours
// as given (as the reference takes them). The vertices become a mesh whose
// attribute 0 is the clip position.
inline Stats draw_clip_program(const FramebufferView& fb, std::span<const ClipVertex> vertices,
                               std::span<const std::uint32_t> indices, bool triangle_list, const Options& o) {
    const Mesh m = detail::clip_space_mesh(vertices, indices, triangle_list);
    Renderer& r = thread_renderer(o.threads);
    static constexpr detail::ClipColourUniforms uniforms{};  // flat shading from o, as Gouraud
    r.draw_program(m, &uniforms, *detail::ProgramTable<detail::ClipColourUniforms>::for_width(r.simd_width()), o);
    return r.flush(fb);
}
}  // namespace fast

}  // namespace scanrast
#endif  // SCANRAST_CXX20
