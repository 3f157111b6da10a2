// A test program (no include guard, see varied.hpp): the mesh's texture
// coordinates, scaled, as two smooth varyings, and the texture sampled
// there with their exact derivatives (GLSL's texture()).
struct Textured {
    using Uniforms = TexturedUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::smooth};
    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 2>& out) {
        transform_point(u.mvp, in.position, out.position);
        out.varying[0] = in.texcoord[0] * L::F::set1(u.scale);
        out.varying[1] = in.texcoord[1] * L::F::set1(u.scale);
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 2>& in, scanrast::FragmentOut<L>& out) {
        sample(*u.texture, u.sampler, in, 0, out.colour);
    }
};
