// A ready-made unlit textured program (program.hpp), for users to compile
// and to copy: the mesh's texture coordinates times Uniforms::scale as two
// smooth (perspective-correct) varyings; per fragment GLSL's texture(), the
// texture through the uniforms' sampler, its level of detail from the exact
// derivatives of the two varyings (GL's rho). Its uniforms are
// scanrast::TexturedUniforms (texture.hpp); without a texture (null) it
// draws opaque black, as GL samples an incomplete texture. Compile it once
// per program:
//
//   #define SCANRAST_PROGRAM Textured
//   #define SCANRAST_PROGRAM_FILE "scanrast/programs/textured.hpp"
//   #include <scanrast/program_passes.hpp>
//
// No include guard, no #include: compiled once per pass.

struct Textured {
    using Uniforms = scanrast::TexturedUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::smooth};
    // Nothing discarded, nothing written but the colour: hidden fragments need no sampling.
    static bool visibility_first(const Uniforms&) { return true; }

    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 2>& out) {
        transform_point(u.mvp, in.position, out.position);
        out.varying[0] = in.texcoord[0] * L::F::set1(u.scale);
        out.varying[1] = in.texcoord[1] * L::F::set1(u.scale);
    }

    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 2>& in, scanrast::FragmentOut<L>& out) {
        if (u.texture == nullptr) {  // as GL samples an incomplete texture: opaque black
            for (int c = 0; c < 4; ++c) out.colour[c] = L::F::set1(c == 3 ? 1.0f : 0.0f);
            return;
        }
        sample(*u.texture, u.sampler, in, 0, out.colour);
    }
};
