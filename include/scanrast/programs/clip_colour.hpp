// Programs (program.hpp) for clip-space input with a colour per vertex, as
// draw_indexed() and draw_triangles() take it: the position is the vertex's
// clip position (attribute 0, as given), the colour its RGBA, interpolated
// (ClipColour), or the provoking (last) vertex's colour where Options::shading
// is flat (shading_from_options, program.hpp). The fast path
// draws clip-space input through them where its built-in rasterizer does
// not go: blending, colour masks, BGRA8, views, colours outside [0, 1].
// No include guard, no #include: compiled once per pass by
// program_passes.hpp (from fast/dispatch.hpp).

struct ClipColour {
    using Uniforms = scanrast::detail::ClipColourUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
                                                       scanrast::Qualifier::smooth, scanrast::Qualifier::smooth};
    static constexpr bool shading_from_options = true;
    template <class L>
    static void vertex(const Uniforms&, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 4>& out) {
        for (int c = 0; c < 4; ++c) {
            out.position[c] = in.attribute[0][c];
            out.varying[c] = in.colour[c];
        }
    }
    template <class L>
    static void fragment(const Uniforms&, const scanrast::FragmentIn<L, 4>& in, scanrast::FragmentOut<L>& out) {
        for (int c = 0; c < 4; ++c) out.colour[c] = in.varying[c];
    }
};
