// The smallest program (compiled per pass by <scanrast/program_passes.hpp>:
// no include guard, no #include): the clip position, and one colour for
// every fragment. Its fill rate is the program rasterizer's own cost.
struct Constant {
    using Uniforms = ConstantUniforms;
    static constexpr std::array<scanrast::Qualifier, 0> varyings{};
    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 0>& out) {
        transform_point(u.mvp, in.position, out.position);
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 0>&, scanrast::FragmentOut<L>& out) {
        for (int c = 0; c < 4; ++c) out.colour[c] = L::F::set1(u.colour[c]);
    }
};
