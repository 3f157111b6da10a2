#pragma once
// The reference pipeline: one triangle and one pixel at a time, written to
// read like the lecture, and the definition of the right answer.
//
//   Mesh + Pipeline -> vertex stage -> assembly (indices checked) -> cull & clip
//   -> setup -> raster -> framebuffer
//
// draw() in pipeline.hpp runs this, or the fast path (fast/renderer.hpp) with
// the same coverage.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "clip.hpp"
#include "detail/config.hpp"
#if SCANRAST_CXX20
#include "framebuffer.hpp"
#include "mesh.hpp"
#include "raster.hpp"
#include "setup.hpp"
#include "shading.hpp"
#include "state.hpp"
#include "vertex.hpp"

namespace scanrast::detail {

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
// `fb` is a validated view: the owned framebuffers' views, or the caller's.
template <class Shader>
void draw_triangle(const FramebufferView& fb, const TriangleContext& ctx, ClipVertex a, ClipVertex b, ClipVertex c,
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
        const SetupStatus s =
            rasterize_piece({perspective_divide(a.position), &a}, {perspective_divide(b.position), &b},
                            {perspective_divide(c.position), &c});
        count_setup(stats, s);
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
                shade_pixel(t, ctx.raster, shade, px, py, fb, n);
            });
            stats.fragments_shaded += n.fragments;
            stats.fragments_passed += n.passed;
        }
        count_setup(stats, s);
        return;
    }
    const auto fan_piece = [&](int i0, int i1, int i2) {  // the polygon as a fan
        return rasterize_piece(sp.in[std::size_t(i0)], sp.in[std::size_t(i1)], sp.in[std::size_t(i2)]);
    };
    count_setup(stats, draw_fan(fan, poly.count, fan_piece));
}

template <class Shader>
Stats draw_assembled(const FramebufferView& fb, const TriangleContext& ctx, std::span<const ClipVertex> vertices,
                     std::span<const std::uint32_t> indices, Shader& shade) {
    Stats stats;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3)
        draw_triangle(fb, ctx, vertices[indices[i]], vertices[indices[i + 1]], vertices[indices[i + 2]], shade, stats);
    return stats;
}

// A lit mesh through the whole reference pipeline.
inline Stats draw_reference(const FramebufferView& fb, const Mesh& mesh, const Pipeline& p) {
    validate(mesh, p.lighting);
    validate(p);
    const TriangleContext ctx = triangle_context(p.options, fb.width(), fb.height());
    const std::vector<Light> lights = eye_space_lights(p);
    const VertexShading shading{p.lighting, &p.material, {lights, p.global_ambient, p.lighting_model}};
    std::vector<ClipVertex> vertices;
    vertex_stage(mesh, {p.model, p.view, p.projection}, shading, vertices);
    if (p.lighting && p.options.shading == Shading::phong) {  // lighting per fragment, same lights and material
        PhongShader shade{shading.environment, &p.material};
        return draw_assembled(fb, ctx, std::span<const ClipVertex>(vertices), mesh.indices, shade);
    }
    InterpolatedColour shade;
    return draw_assembled(fb, ctx, std::span<const ClipVertex>(vertices), mesh.indices, shade);
}

}  // namespace scanrast::detail
#endif  // SCANRAST_CXX20
