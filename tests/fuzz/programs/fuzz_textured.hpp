// The differential fuzz target's textured program (compiled per pass by
// <scanrast/program_passes.hpp>: no include guard, no #include): the mesh's
// texture coordinates, as given, sampled with their exact derivatives.
struct FuzzTextured {
    using Uniforms = FuzzTexturedUniforms;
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
