// The textured program of example 17, compiled once per SIMD pass by
// <scanrast/program_passes.hpp>: no include guard, no #include (the example
// defines TexturedUniforms before it).
//
// Vertex: the mesh's texture coordinates as two smooth (perspective-correct)
// varyings. Fragment: GLSL's texture(), the texture through the uniforms'
// sampler, its level of detail from the exact derivatives of the two
// varyings (GL's rho), unlit.
struct Textured {
    using Uniforms = TexturedUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::smooth};

    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 2>& out) {
        transform_point(u.mvp, in.position, out.position);
        out.varying[0] = in.texcoord[0];
        out.varying[1] = in.texcoord[1];
    }

    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 2>& in, scanrast::FragmentOut<L>& out) {
        sample(*u.texture, u.sampler, in, 0, out.colour);
    }
};
