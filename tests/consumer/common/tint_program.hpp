// The consumer's own program (compiled per SIMD pass by
// <scanrast/program_passes.hpp>: no include guard, no #include): colour
// from the normal, and the lower half of the picture discarded.
struct Tint {
    using Uniforms = TintUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
                                                       scanrast::Qualifier::smooth};
    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 3>& out) {
        transform_point(u.mvp, in.position, out.position);
        out.varying[0] = in.normal.x;
        out.varying[1] = in.normal.y;
        out.varying[2] = in.normal.z;
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 3>& in, scanrast::FragmentOut<L>& out) {
        using F = typename L::F;
        for (int c = 0; c < 3; ++c) out.colour[c] = abs(in.varying[c]);
        out.colour[3] = F::set1(1.0f);
        out.discard = in.y < F::set1(u.cut);
    }
};
