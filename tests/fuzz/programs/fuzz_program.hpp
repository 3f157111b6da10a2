// The differential fuzz target's program (compiled per pass by
// <scanrast/program_passes.hpp>: no include guard, no #include): a varying
// of each qualifier, discard on a pattern both paths compute exactly (the
// pixel centre's x, and the triangle's index), alpha from the uniforms;
// visibility first where it does not discard.
struct FuzzProgram {
    using Uniforms = FuzzProgramUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::noperspective,
                                                       scanrast::Qualifier::flat};
    // Without the discard pattern its unblended draws are drawn visibility first.
    static bool visibility_first(const Uniforms& u) { return !u.discard; }
    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 3>& out) {
        transform_point(u.mvp, in.position, out.position);
        for (int c = 0; c < 3; ++c) out.varying[c] = in.colour[c];
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 3>& in, scanrast::FragmentOut<L>& out) {
        using F = typename L::F;
        for (int c = 0; c < 3; ++c) out.colour[c] = in.varying[c];
        out.colour[3] = F::set1(u.alpha);
        // (x + 0.5) / 4 is exact: every fourth pair of columns, on both paths alike.
        const typename L::M columns = fract(in.x * F::set1(0.25f)) < F::set1(0.5f);
        out.discard = u.discard && in.primitive % 2 == 1 ? columns : (columns & ~columns);
    }
};
