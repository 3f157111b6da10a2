#pragma once
// draw(): one straight line through the stages, on the path Options::path
// picks (the reference, reference.hpp, or the fast path, fast/renderer.hpp).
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
#include <span>
#include <string>
#include <type_traits>

#include "detail/config.hpp"
#if SCANRAST_CXX20
#include "fast/renderer.hpp"
#include "framebuffer.hpp"
#include "mesh.hpp"
#include "reference.hpp"
#include "state.hpp"

namespace scanrast {

namespace detail {
// Clip-space input on the path the options pick: the fast path takes the
// default shader only (its fragment stage is built in); the reference any.
// Owned float framebuffers go to the reference whatever the path (as
// before views existed). On the fast path, RGBA8 targets with no blending or
// mask and colours in [0, 1] with alpha 1 take the built-in rasterizer
// (fast::draw_clip); every other target and state the ClipColour programs
// (fast::draw_clip_program).
enum class ClipRoute { reference, fast, fast_program };
template <class Colour, class Shader>
ClipRoute clip_route(const Options& o, std::span<const ClipVertex> vertices, bool owned) {
    if (o.path != Path::fast) return ClipRoute::reference;
    if constexpr (!std::is_same_v<Shader, InterpolatedColour>)
        throw error("a custom shader runs on Path::reference only (set Options::path)");
    if constexpr (std::is_same_v<Colour, glm::vec4>)
        if (owned) return ClipRoute::reference;
    if (!owned || !std::is_same_v<Colour, Rgba8> || o.blend != BlendMode::none || !o.colour_mask.all())
        return ClipRoute::fast_program;
    return fast::colours_built_in(vertices) ? ClipRoute::fast : ClipRoute::fast_program;
}

}  // namespace detail

// Draws indexed triangles whose vertices are already in clip space (the
// vertex stage's output, or any other). Throws scanrast::error for a bad
// index list or viewport, before any pixel changes. Path::fast (the
// default) draws RGBA8 framebuffers with Options::threads threads; it takes
// vertex colours in [0, 1] with alpha 1, the default shader, no blending and
// every channel written, and throws scanrast::error for others, and for a
// BGRA8 framebuffer (Path::reference takes all of them). Float framebuffers
// are drawn by the reference whatever Options::path asks.
template <class Colour, class Shader = InterpolatedColour>
Stats draw_indexed(BasicFramebuffer<Colour>& fb, std::span<const ClipVertex> vertices,
                   std::span<const std::uint32_t> indices, const Options& options = {}, Shader shade = {}) {
    validate_indices(indices, vertices.size());
    switch (detail::clip_route<Colour, Shader>(options, vertices, true)) {
        case detail::ClipRoute::fast:
            if constexpr (std::is_same_v<Colour, Rgba8>) return fast::draw_clip(fb, vertices, indices, false, options);
            break;
        case detail::ClipRoute::fast_program:
            return fast::draw_clip_program(fb.view(), vertices, indices, false, options);
        case detail::ClipRoute::reference: break;
    }
    const detail::TriangleContext ctx = detail::triangle_context(options, fb.width(), fb.height());
    return detail::draw_assembled(fb.view(), ctx, vertices, indices, shade);
}

// The same into a view over the caller's memory, on Path::reference (a
// view on Path::fast is refused with scanrast::error, as is a bad view:
// validate(FramebufferView)).
template <class Shader = InterpolatedColour>
Stats draw_indexed(const FramebufferView& fb, std::span<const ClipVertex> vertices,
                   std::span<const std::uint32_t> indices, const Options& options = {}, Shader shade = {}) {
    validate(fb);
    validate_indices(indices, vertices.size());
    if (detail::clip_route<Rgba8, Shader>(options, vertices, false) == detail::ClipRoute::fast_program)
        return fast::draw_clip_program(fb, vertices, indices, false, options);
    const detail::TriangleContext ctx = detail::triangle_context(options, fb.width(), fb.height());
    return detail::draw_assembled(fb, ctx, vertices, indices, shade);
}

namespace detail {
template <class Shader>
Stats draw_triangle_list(const FramebufferView& fb, std::span<const ClipVertex> vertices, const Options& options,
                         Shader& shade) {
    const TriangleContext ctx = triangle_context(options, fb.width(), fb.height());
    Stats stats;
    for (std::size_t i = 0; i < vertices.size(); i += 3)
        draw_triangle(fb, ctx, vertices[i], vertices[i + 1], vertices[i + 2], shade, stats);
    return stats;
}
inline void check_triangle_list(std::span<const ClipVertex> vertices) {
    if (vertices.size() % 3 != 0)
        throw error("vertex count " + std::to_string(vertices.size()) + " is not a multiple of 3");
}
}  // namespace detail

// Draws a triangle list of clip-space vertices (every three one triangle),
// on the path Options::path picks, as draw_indexed does.
template <class Colour, class Shader = InterpolatedColour>
Stats draw_triangles(BasicFramebuffer<Colour>& fb, std::span<const ClipVertex> vertices, const Options& options = {},
                     Shader shade = {}) {
    detail::check_triangle_list(vertices);
    switch (detail::clip_route<Colour, Shader>(options, vertices, true)) {
        case detail::ClipRoute::fast:
            if constexpr (std::is_same_v<Colour, Rgba8>) return fast::draw_clip(fb, vertices, {}, true, options);
            break;
        case detail::ClipRoute::fast_program: return fast::draw_clip_program(fb.view(), vertices, {}, true, options);
        case detail::ClipRoute::reference: break;
    }
    return detail::draw_triangle_list(fb.view(), vertices, options, shade);
}

template <class Shader = InterpolatedColour>
Stats draw_triangles(const FramebufferView& fb, std::span<const ClipVertex> vertices, const Options& options = {},
                     Shader shade = {}) {
    validate(fb);
    detail::check_triangle_list(vertices);
    if (detail::clip_route<Rgba8, Shader>(options, vertices, false) == detail::ClipRoute::fast_program)
        return fast::draw_clip_program(fb, vertices, {}, true, options);
    return detail::draw_triangle_list(fb, vertices, options, shade);
}

namespace detail {
// A lit mesh on the reference path: the lecture's stages (reference.hpp),
// or, with a texture or an alpha test, the built-in lighting's programs
// (programs/gouraud.hpp, phong.hpp) one vertex and one pixel at a time, as
// the fast path draws them in lanes.
inline Stats draw_lit_reference(const FramebufferView& fb, const Mesh& mesh, const Pipeline& p) {
    if (!p.needs_program()) return draw_reference(fb, mesh, p);
    validate(mesh, p.lighting);
    validate(p);
    check_texture_coordinates(mesh, p);
    fast::VertexUniforms v;
    fast::vertex_uniforms(p, v);
    const std::uint32_t unused = unused_texcoords(v);
    const GouraudUniforms u{&v, !mesh.colours.empty()};
    if (v.per_pixel) {
        PhongUniforms phong;
        static_cast<GouraudUniforms&>(phong) = u;
        return draw_program_reference(fb, mesh, &phong, ProgramTable<PhongUniforms>::reference(), p.options, unused);
    }
    Options o = p.options;
    if (o.shading == Shading::phong) o.shading = Shading::gouraud;  // unlit: as the fast path
    return draw_program_reference(fb, mesh, &u, ProgramTable<GouraudUniforms>::reference(), o, unused);
}
}  // namespace detail

// Draws a lit mesh: the whole pipeline. Returns what happened to the
// triangles. Path::fast (the default) runs with Options::threads threads on
// workers kept from call to call (fast::thread_renderer: one Renderer per
// calling thread, its workers live until that thread exits): its own
// rasterizers for owned RGBA8 framebuffers with no blending, no colour mask
// and a material alpha of 1, the built-in lighting's programs
// (programs/gouraud.hpp, flat.hpp, phong.hpp) for every other state and
// for BGRA8 framebuffers. Float framebuffers are drawn by the reference
// whatever Options::path asks (as before the programs).
template <class Colour> Stats draw(BasicFramebuffer<Colour>& fb, const Mesh& mesh, const Pipeline& p) {
    if constexpr (!std::is_same_v<Colour, glm::vec4>)
        if (p.options.path == Path::fast) return fast::draw(fb.view(), mesh, p);
    return detail::draw_lit_reference(fb.view(), mesh, p);
}

// A lit mesh into a view over the caller's memory (checked first), on the
// path Options::path picks; the fast path draws views through the built-in
// lighting's programs.
inline Stats draw(const FramebufferView& fb, const Mesh& mesh, const Pipeline& p) {
    validate(fb);
    if (p.options.path == Path::fast) return fast::draw(fb, mesh, p);
    return detail::draw_lit_reference(fb, mesh, p);
}

// Draws `mesh` with a user program (program.hpp) given its uniforms, into
// any framebuffer or view, on the path Options::path picks: the reference
// one vertex and one pixel at a time, or the fast path in the SIMD pass
// scanrast::simd_width() names, on Options::threads threads, with the same
// coverage. Options::blend, colour_mask, depth test and write, cull,
// front_face, interpolation and viewport apply; Options::shading does not
// (the program decides). Throws scanrast::error for a bad mesh, view or
// option, before any pixel changes. `uniforms` is the program's Uniforms
// type, compiled by <scanrast/program_passes.hpp> in this translation unit.
template <class Uniforms>
Stats draw(const FramebufferView& fb, const Mesh& mesh, const Uniforms& uniforms, const Options& o) {
    using Table = detail::ProgramTable<Uniforms>;  // incomplete: the program is not compiled here
    validate(fb);
    if (o.path == Path::reference) {
        if (o.threads < 0) fast::thread_count(o.threads);  // the same error on both paths
        return detail::draw_program_reference(fb, mesh, &uniforms, Table::reference(), o);
    }
    Renderer& r = fast::thread_renderer(o.threads);
    const detail::ProgramKernels* k = Table::for_width(r.simd_width());
    if (k == nullptr) throw error("this program is not compiled for SIMD width " + std::to_string(r.simd_width()));
    r.draw_program(mesh, &uniforms, *k, o);
    return r.flush(fb);
}
template <class Colour, class Uniforms>
Stats draw(BasicFramebuffer<Colour>& fb, const Mesh& mesh, const Uniforms& uniforms, const Options& o) {
    return draw(fb.view(), mesh, uniforms, o);
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
