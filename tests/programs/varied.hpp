// A test program (compiled per pass by <scanrast/program_passes.hpp>: no
// include guard): one varying of each qualifier, alpha from the uniforms,
// discard where the smooth varying passes a threshold.
struct Varied {
    using Uniforms = VariedUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::noperspective,
                                                       scanrast::Qualifier::flat};
    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 3>& out) {
        transform_point(u.mvp, in.position, out.position);
        out.varying[0] = in.texcoord[0];
        out.varying[1] = in.texcoord[0];  // the same value, interpolated the other way
        out.varying[2] = in.colour[0];
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 3>& in, scanrast::FragmentOut<L>& out) {
        using F = typename L::F;
        out.colour[0] = in.varying[0];
        out.colour[1] = in.varying[1];
        out.colour[2] = in.varying[2];
        out.colour[3] = F::set1(u.alpha);
        out.discard = in.varying[0] > F::set1(u.discard_above);
    }
};
