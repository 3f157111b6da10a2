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

// A user program's fragment function as the reference runs it, one pixel
// at a time: the varyings interpolated in double as their qualifiers say
// (smooth with the perspective-correct weights, noperspective with the
// barycentrics, flat the provoking vertex's, which draw_program_reference
// copied to all three), and the exact derivatives of their planes.
struct ProgramShader {
    const ProgramKernels* kernels;
    const void* uniforms;
    bool perspective = true;
    std::uint32_t flat = 0;       // flat_varyings' mask
    std::uint32_t primitive = 0;  // the triangle being drawn

    bool program_fragment(const TriangleSetup& t, const Fragment& f, const std::array<double, 3>& l,
                          glm::vec4& colour) const {
        ReferenceFragment in;
        const auto& v = t.vertices;
        const double area = double(t.area);
        double lx[3], ly[3], q[3];
        for (std::size_t i = 0; i < 3; ++i) {
            lx[i] = double(t.edges[i].a) / area, ly[i] = double(t.edges[i].b) / area;
            q[i] = perspective ? double(t.inv_w[i]) : 1.0;
        }
        const double qsum = l[0] * q[0] + l[1] * q[1] + l[2] * q[2];
        Gradients& g = in.gradients;
        g.q_dx = perspective ? float(lx[0] * q[0] + lx[1] * q[1] + lx[2] * q[2]) : 0.0f;
        g.q_dy = perspective ? float(ly[0] * q[0] + ly[1] * q[1] + ly[2] * q[2]) : 0.0f;
        in.inv_q = perspective ? float(1.0 / qsum) : 1.0f;
        for (int k = 0; k < kernels->varying_count; ++k) {
            const std::size_t j = std::size_t(k);
            const double a[3] = {v[0].varyings[j], v[1].varyings[j], v[2].varyings[j]};
            const Qualifier qual = flat >> k & 1u ? Qualifier::flat : kernels->qualifiers[j];
            g.qualifier[j] = qual;
            switch (qual) {
                case Qualifier::flat:
                    in.varying[j] = v[0].varyings[j];
                    g.plane_dx[j] = g.plane_dy[j] = 0.0f;
                    break;
                case Qualifier::noperspective:
                    in.varying[j] = float(l[0] * a[0] + l[1] * a[1] + l[2] * a[2]);
                    g.plane_dx[j] = float(lx[0] * a[0] + lx[1] * a[1] + lx[2] * a[2]);
                    g.plane_dy[j] = float(ly[0] * a[0] + ly[1] * a[1] + ly[2] * a[2]);
                    break;
                case Qualifier::smooth:  // the plane of a q (q = 1/w, or 1 screen-linear), over q's plane
                    in.varying[j] = float(f.weights[0] * a[0] + f.weights[1] * a[1] + f.weights[2] * a[2]);
                    g.plane_dx[j] = float(lx[0] * q[0] * a[0] + lx[1] * q[1] * a[1] + lx[2] * q[2] * a[2]);
                    g.plane_dy[j] = float(ly[0] * q[0] * a[0] + ly[1] * q[1] * a[1] + ly[2] * q[2] * a[2]);
                    break;
            }
        }
        in.x = float(f.x) + 0.5f, in.y = float(f.y) + 0.5f, in.z = f.depth;
        in.front_facing = t.front_facing;
        in.primitive = primitive;
        float c[4];
        const bool keep = kernels->reference_fragment(uniforms, in, c);
        colour = {c[0], c[1], c[2], c[3]};
        return keep;
    }
    glm::vec4 operator()(const Fragment&) const noexcept { return glm::vec4(0.0f); }  // not used
};

// A mesh through the reference pipeline with a user program: its vertex
// function per vertex, then assembly, cull & clip, setup and raster as for
// the built-in lighting, its fragment function per pixel.
// `flat_extra`: more varyings drawn flat (the built-in lighting's unused
// texture coordinates, unused_texcoords).
inline Stats draw_program_reference(const FramebufferView& fb, const Mesh& mesh, const void* uniforms,
                                    const ProgramKernels& k, const Options& o, std::uint32_t flat_extra = 0) {
    validate(mesh, false);
    const TriangleContext ctx = triangle_context(o, fb.width(), fb.height());
    std::vector<ClipVertex> vertices(mesh.vertex_count());
    for (std::size_t i = 0; i < vertices.size(); ++i) k.reference_vertex(uniforms, mesh, i, vertices[i]);
    const std::uint32_t flat = flat_varyings(k, o.shading == Shading::flat) | flat_extra;
    ProgramShader shade{&k, uniforms, o.interpolation == Interpolation::perspective, flat};
    Stats stats;
    const auto& idx = mesh.indices;
    for (std::size_t i = 0; i + 2 < idx.size(); i += 3) {
        ClipVertex a = vertices[idx[i]], b = vertices[idx[i + 1]], c = vertices[idx[i + 2]];
        for (int q = 0; q < k.varying_count; ++q)  // the provoking vertex: the last, as for flat colour
            if (flat >> q & 1u)
                a.varyings[std::size_t(q)] = b.varyings[std::size_t(q)] = c.varyings[std::size_t(q)];
        shade.primitive = std::uint32_t(i / 3);
        draw_triangle(fb, ctx, a, b, c, shade, stats);
    }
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
