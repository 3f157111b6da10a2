// A test program (no include guard, see varied.hpp) that writes what a
// fragment sees into an RGBA32F target: the smooth varying u, its exact
// derivatives, and the primitive index plus 1000 where front facing. Its
// varying is flat where Options::shading is flat (shading_from_options); it
// counts the fragments it shades where the uniforms give it a counter.
struct Probe {
    using Uniforms = ProbeUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth};
    static constexpr bool shading_from_options = true;
    // Where the uniforms ask: it discards nothing, and its colour is its
    // input's (the count of fragments shaded is for the test to read).
    static bool visibility_first(const Uniforms& u) { return u.visibility_first; }
    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 1>& out) {
        transform_point(u.mvp, in.position, out.position);
        out.varying[0] = in.texcoord[0];
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 1>& in, scanrast::FragmentOut<L>& out) {
        using F = typename L::F;
        out.colour[0] = in.varying[0];
        out.colour[1] = ddx(in, 0);
        out.colour[2] = ddy(in, 0);
        out.colour[3] = F::set1(float(in.primitive) + (in.front_facing ? 1000.0f : 0.0f));
        if (u.shaded) *u.shaded += std::uint64_t(std::popcount(in.active.bits()));
    }
};
