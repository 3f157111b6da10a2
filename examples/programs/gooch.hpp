// The Gooch shading program of example 15 (Gooch, Gooch, Shirley and Cohen,
// "A Non-Photorealistic Lighting Model for Automatic Technical
// Illustration", 1998), compiled once per SIMD pass: no include guard, no
// #include (the example defines GoochUniforms before it, and the toon
// program, whose vertex function and outline this one uses).
//
// Tone instead of brightness: k_cool = k_blue + alpha k_d and
// k_warm = k_yellow + beta k_d, blended by t = (1 + l.n) / 2, warm toward
// the light and cool away from it, so that the side turned away keeps its
// shape instead of going black. The same outline as the toon program.
struct Gooch {
    using Uniforms = GoochUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
                                                       scanrast::Qualifier::smooth, scanrast::Qualifier::smooth};

    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 4>& out) {
        Toon::vertex(u, in, out);  // the normal and n.v, as the toon program's
    }

    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 4>& in, scanrast::FragmentOut<L>& out) {
        using F = typename L::F;
        const typename L::V3 n = normalize(typename L::V3{in.varying[0], in.varying[1], in.varying[2]});
        const typename L::V3 l{F::set1(u.light.x), F::set1(u.light.y), F::set1(u.light.z)};
        const F t = (F::set1(1.0f) + dot(n, l)) * F::set1(0.5f);  // 1 facing the light, 0 facing away

        const typename L::M edge = Toon::outline(u, in);  // where n.v / fwidth(n.v) < outline_width

        for (int c = 0; c < 3; ++c) {
            const float cool = u.blue[c] + u.alpha * u.kd[c], warm = u.yellow[c] + u.beta * u.kd[c];
            out.colour[c] = select(edge, F::set1(u.ink[c]), mix(F::set1(cool), F::set1(warm), t));
        }
        out.colour[3] = F::set1(1.0f);
    }
};
