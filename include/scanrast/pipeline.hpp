#pragma once
// The pipeline state and draw(): one straight line through the stages.
//
//   Mesh + Pipeline -> vertex stage -> assembly (indices checked) -> cull & clip
//   -> setup -> raster -> framebuffer
//
// Everything that can make a draw impossible (a bad mesh, matrix, light,
// material or viewport) is checked first and reported as scanrast::error
// before any pixel changes. Per triangle, a NaN or infinite vertex, zero
// area, a position wholly outside the view volume (all behind the eye, say)
// drop that triangle, and each case is counted in the returned Stats.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/glm.hpp>

#include "clip.hpp"
#include "detail/numeric.hpp"
#include "framebuffer.hpp"
#include "light.hpp"
#include "lighting.hpp"
#include "material.hpp"
#include "mesh.hpp"
#include "raster.hpp"
#include "setup.hpp"
#include "shading.hpp"
#include "vertex.hpp"

namespace scanrast {

// Which implementation of the stages draws: the readable scalar reference
// (one triangle, one pixel at a time) or the fast path (SIMD lanes and
// threads, renderer.hpp) with the same coverage. The fast path draws into
// RGBA8 framebuffers (flat, Gouraud or per-pixel Phong shading); float
// framebuffers are drawn by the reference whatever is asked.
enum class Path { reference, fast };

struct Options {
    Path path = Path::fast;
    int threads = 1;  // fast path: threads in all; 0 = one per hardware thread
    CullMode cull = CullMode::back;
    FrontFace front_face = FrontFace::ccw;
    bool depth_test = true;
    DepthFunc depth_func = DepthFunc::less;
    bool depth_write = true;
    Shading shading = Shading::gouraud;  // flat takes the last vertex's colour (GL's provoking vertex)
    Interpolation interpolation = Interpolation::perspective;
    std::optional<Viewport> viewport;  // default: the whole framebuffer

    RasterState raster_state() const noexcept {
        return {depth_test, depth_func, depth_write, shading, interpolation};
    }
};

// What one draw did. triangles_in = dropped_non_finite + outside + culled +
// degenerate + rasterized; `clipped` counts those that needed clipping.
struct Stats {
    std::uint64_t triangles_in = 0;
    std::uint64_t dropped_non_finite = 0;  // a NaN or infinite clip-space coordinate
    std::uint64_t outside = 0;             // wholly outside the view volume (behind the eye, ...)
    std::uint64_t clipped = 0;
    std::uint64_t culled = 0;      // facing
    std::uint64_t degenerate = 0;  // zero area after snapping
    std::uint64_t rasterized = 0;
    std::uint64_t fragments_shaded = 0;  // covered pixels
    std::uint64_t fragments_passed = 0;  // of those, passing the depth test

    Stats& operator+=(const Stats& o) noexcept {
        triangles_in += o.triangles_in;
        dropped_non_finite += o.dropped_non_finite;
        outside += o.outside;
        clipped += o.clipped;
        culled += o.culled;
        degenerate += o.degenerate;
        rasterized += o.rasterized;
        fragments_shaded += o.fragments_shaded;
        fragments_passed += o.fragments_passed;
        return *this;
    }
};

// The state of a draw of a lit mesh. Lights are given in world space (as
// OpenGL takes them with the view matrix loaded) and moved to eye space once.
struct Pipeline {
    glm::mat4 model{1.0f};
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    std::vector<Light> lights;
    Material material{};
    LightingModel lighting_model = LightingModel::opengl;
    glm::vec3 global_ambient{0.2f, 0.2f, 0.2f};
    bool lighting = true;  // off: the mesh's vertex colours, or the material's diffuse colour
    Options options{};
};

namespace detail {

inline Viewport viewport_of(const Options& o, int width, int height) {
    const Viewport v = o.viewport.value_or(Viewport{0, 0, width, height});
    validate(v);
    return v;
}

inline PixelRect scissor_of(const Viewport& v, int width, int height) noexcept {
    return intersect({v.x, v.y, v.x + v.width, v.y + v.height}, {0, 0, width, height});
}

// Everything the per-triangle stages need, fixed for one draw.
struct TriangleContext {
    Viewport viewport;
    PixelRect scissor;
    ClipVolume volume;
    CullMode cull;
    FrontFace front_face;
    RasterState raster;
};

inline TriangleContext triangle_context(const Options& o, int width, int height) {
    TriangleContext c;
    c.viewport = viewport_of(o, width, height);
    c.scissor = scissor_of(c.viewport, width, height);
    c.volume = clip_volume(c.viewport.x, c.viewport.y, c.viewport.width, c.viewport.height);
    c.cull = o.cull;
    c.front_face = o.front_face;
    c.raster = o.raster_state();
    return c;
}

inline bool finite_position(const ClipVertex& v) noexcept { return all_finite(v.position); }

// One assembled triangle through cull & clip, setup and raster.
template <class Colour, class Shader>
void draw_triangle(BasicFramebuffer<Colour>& fb, const TriangleContext& ctx, ClipVertex a, ClipVertex b, ClipVertex c,
                   Shader& shade, Stats& stats) {
    ++stats.triangles_in;
    if (!finite_position(a) || !finite_position(b) || !finite_position(c)) {
        ++stats.dropped_non_finite;
        return;
    }
    if (ctx.raster.shading == Shading::flat) a.colour = b.colour = c.colour;  // the provoking vertex: the last
    const std::uint32_t oa = outcode(ctx.volume, a.position), ob = outcode(ctx.volume, b.position),
                        oc = outcode(ctx.volume, c.position);
    if ((oa & ob & oc) != 0) {
        ++stats.outside;
        return;
    }
    const auto rasterize_piece = [&](const SetupInput& p0, const SetupInput& p1, const SetupInput& p2) {
        TriangleSetup t;
        const SetupStatus s = setup_triangle(p0, p1, p2, ctx.viewport, ctx.scissor, ctx.cull, ctx.front_face, t);
        if (s == SetupStatus::visible) {
            const FragmentCounts n = rasterize(t, fb, ctx.raster, shade);
            stats.fragments_shaded += n.fragments;
            stats.fragments_passed += n.passed;
        }
        return s;
    };
    const std::uint32_t crossing = (oa | ob | oc) & clip_planes_mask;
    if (crossing == 0) {
        const SetupStatus s = rasterize_piece({perspective_divide(a.position), &a}, {perspective_divide(b.position), &b},
                                              {perspective_divide(c.position), &c});
        ++(s == SetupStatus::visible ? stats.rasterized : s == SetupStatus::culled ? stats.culled : stats.degenerate);
        return;
    }
    ++stats.clipped;
    const ClipPolygon poly = clip_triangle(ctx.volume, a, b, c, crossing);
    if (poly.count < 3) {
        ++stats.outside;
        return;
    }
    const SnappedPolygon sp = snap_polygon(poly, ctx.viewport);
    const Fan& fan = sp.fan;
    if (fan.folded) {
        FoldedPolygon folded;
        const SetupStatus s = setup_folded(sp.in.data(), sp.x, sp.y, poly.count, fan, ctx.viewport, ctx.scissor,
                                           ctx.cull, ctx.front_face, folded);
        if (s == SetupStatus::visible) {
            FragmentCounts n;
            for_each_folded_pixel(folded, folded.bounds, [&](const TriangleSetup& t, int px, int py) {
                shade_pixel(t, ctx.raster, shade, px, py, fb.depth(px, py), fb.colour(px, py), n);
            });
            stats.fragments_shaded += n.fragments;
            stats.fragments_passed += n.passed;
        }
        ++(s == SetupStatus::visible ? stats.rasterized : s == SetupStatus::culled ? stats.culled : stats.degenerate);
        return;
    }
    bool any_visible = false, any_culled = false;
    for (int k = 1; k + 1 < poly.count; ++k) {  // the polygon as a fan
        if (!(fan.keep & (1u << (k - 1)))) continue;
        const auto at = [&](int i) { return sp.in[std::size_t((fan.apex + i) % poly.count)]; };
        const SetupStatus s = rasterize_piece(at(0), at(k), at(k + 1));
        any_visible |= s == SetupStatus::visible;
        any_culled |= s == SetupStatus::culled;
    }
    ++(any_visible ? stats.rasterized : any_culled ? stats.culled : stats.degenerate);
}

inline void validate_indices(std::span<const std::uint32_t> indices, std::size_t vertex_count) {
    if (indices.size() % 3 != 0)
        throw error("index count " + std::to_string(indices.size()) + " is not a multiple of 3");
    for (std::size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= vertex_count)
            throw error("index " + std::to_string(indices[i]) + " at position " + std::to_string(i) +
                        " is out of range (vertex count " + std::to_string(vertex_count) + ")");
}

template <class Colour, class Shader>
Stats draw_assembled(BasicFramebuffer<Colour>& fb, const TriangleContext& ctx, std::span<const ClipVertex> vertices,
                     std::span<const std::uint32_t> indices, Shader& shade) {
    Stats stats;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3)
        draw_triangle(fb, ctx, vertices[indices[i]], vertices[indices[i + 1]], vertices[indices[i + 2]], shade, stats);
    return stats;
}

}  // namespace detail

// Draws indexed triangles whose vertices are already in clip space (the
// vertex stage's output, or any other). Throws scanrast::error for a bad
// index list or viewport, before any pixel changes.
template <class Colour, class Shader = InterpolatedColour>
Stats draw_indexed(BasicFramebuffer<Colour>& fb, std::span<const ClipVertex> vertices,
                   std::span<const std::uint32_t> indices, const Options& options = {}, Shader shade = {}) {
    detail::validate_indices(indices, vertices.size());
    const detail::TriangleContext ctx = detail::triangle_context(options, fb.width(), fb.height());
    return detail::draw_assembled(fb, ctx, vertices, indices, shade);
}

// Draws a triangle list of clip-space vertices (every three one triangle).
template <class Colour, class Shader = InterpolatedColour>
Stats draw_triangles(BasicFramebuffer<Colour>& fb, std::span<const ClipVertex> vertices, const Options& options = {},
                     Shader shade = {}) {
    if (vertices.size() % 3 != 0)
        throw error("vertex count " + std::to_string(vertices.size()) + " is not a multiple of 3");
    const detail::TriangleContext ctx = detail::triangle_context(options, fb.width(), fb.height());
    Stats stats;
    for (std::size_t i = 0; i < vertices.size(); i += 3)
        detail::draw_triangle(fb, ctx, vertices[i], vertices[i + 1], vertices[i + 2], shade, stats);
    return stats;
}

// Throws scanrast::error for anything in the pipeline state that cannot be drawn.
inline void validate(const Pipeline& p) {
    detail::require_finite(p.model, "model matrix");
    detail::require_finite(p.view, "view matrix");
    detail::require_finite(p.projection, "projection matrix");
    if (!detail::all_finite(p.global_ambient)) throw error("global ambient is not finite");
    validate(p.material);
    for (std::size_t i = 0; i < p.lights.size(); ++i) validate(p.lights[i], "light " + std::to_string(i));
}

// The lights of a pipeline in eye space.
inline std::vector<Light> eye_space_lights(const Pipeline& p) {
    std::vector<Light> eye;
    eye.reserve(p.lights.size());
    for (const Light& l : p.lights) eye.push_back(to_eye_space(l, p.view));
    return eye;
}

// Draws a lit mesh: the whole pipeline. Returns what happened to the triangles.
namespace detail {
// The fast path's draw (renderer.hpp, included at the end of this header).
inline Stats draw_fast(Framebuffer& fb, const Mesh& mesh, const Pipeline& p);
inline bool fast_path_draws(const Options& o) noexcept { return o.path == Path::fast; }
}  // namespace detail

template <class Colour>
Stats draw(BasicFramebuffer<Colour>& fb, const Mesh& mesh, const Pipeline& p) {
    if constexpr (std::is_same_v<Colour, Rgba8>)
        if (detail::fast_path_draws(p.options)) return detail::draw_fast(fb, mesh, p);
    validate(mesh, p.lighting);
    validate(p);
    const detail::TriangleContext ctx = detail::triangle_context(p.options, fb.width(), fb.height());
    const std::vector<Light> lights = eye_space_lights(p);
    const VertexShading shading{p.lighting, &p.material, {lights, p.global_ambient, p.lighting_model}};
    std::vector<ClipVertex> vertices;
    vertex_stage(mesh, {p.model, p.view, p.projection}, shading, vertices);
    if (p.lighting && p.options.shading == Shading::phong) {  // lighting per fragment, same lights and material
        PhongShader shade{shading.environment, &p.material};
        return detail::draw_assembled(fb, ctx, std::span<const ClipVertex>(vertices), mesh.indices, shade);
    }
    InterpolatedColour shade;
    return detail::draw_assembled(fb, ctx, std::span<const ClipVertex>(vertices), mesh.indices, shade);
}

}  // namespace scanrast

#include "renderer.hpp"  // the fast path, which builds on everything above
