// The llvmpipe reference program's textured raw mode as a program
// (program.hpp): the clip position as given (attribute 0), the vertex colour
// clamped to [0, 1] (the fixed-function vertex colour clamp) and the texture
// coordinates interpolated perspective-correct, and GL_MODULATE: the
// fragment is the colour times the texel, all four channels. Drawn by
// render_raw (io/raw.hpp). No include guard, no #include: compiled once per
// pass by program_passes.hpp.

struct RawTextured {
    using Uniforms = scanrast::detail::RawTexturedUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
                                                       scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
                                                       scanrast::Qualifier::smooth, scanrast::Qualifier::smooth};
    template <class L>
    static void vertex(const Uniforms&, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 6>& out) {
        for (int c = 0; c < 4; ++c) {
            out.position[c] = in.attribute[0][c];
            out.varying[c] = clamp01(in.colour[c]);
        }
        out.varying[4] = in.texcoord[0];
        out.varying[5] = in.texcoord[1];
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 6>& in, scanrast::FragmentOut<L>& out) {
        typename L::F texel[4];
        sample(*u.texture, u.sampler, in, 4, texel);
        for (int c = 0; c < 4; ++c) out.colour[c] = in.varying[c] * texel[c];
    }
};
