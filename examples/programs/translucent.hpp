// The lit, translucent program of example 16, compiled once per SIMD pass
// by <scanrast/program_passes.hpp>: no include guard, no #include (the
// example defines TranslucentUniforms before it).
//
// Per pixel, Lambert's diffuse term and Blinn's specular term of one
// directional light: c = ka Ia + kd Id max(n.l, 0) + ks Is max(n.h, 0)^s,
// h = (l + v) / |l + v|, the specular term 0 where n.l <= 0, clamped to
// [0, 1]; the alpha is the uniforms'. What becomes of it is Options::blend.
struct Translucent {
    using Uniforms = TranslucentUniforms;
    static constexpr scanrast::Qualifier varyings[] = {
        scanrast::Qualifier::smooth, scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,   // world position
        scanrast::Qualifier::smooth, scanrast::Qualifier::smooth, scanrast::Qualifier::smooth};  // world normal

    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 6>& out) {
        transform_point(u.mvp, in.position, out.position);
        const typename L::V3 p = transform_point3(u.model, in.position);
        const typename L::V3 n = transform_vector(u.normal_matrix, in.normal);
        out.varying[0] = p.x, out.varying[1] = p.y, out.varying[2] = p.z;
        out.varying[3] = n.x, out.varying[4] = n.y, out.varying[5] = n.z;
    }

    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 6>& in, scanrast::FragmentOut<L>& out) {
        using F = typename L::F;
        using V3 = typename L::V3;
        const F zero = F::set1(0.0f);
        const V3 p{in.varying[0], in.varying[1], in.varying[2]};
        const V3 n = normalize(V3{in.varying[3], in.varying[4], in.varying[5]});  // interpolation shortens it
        const V3 l{F::set1(u.light.x), F::set1(u.light.y), F::set1(u.light.z)};
        const V3 v = normalize(V3{F::set1(u.eye.x), F::set1(u.eye.y), F::set1(u.eye.z)} - p);
        const V3 h = normalize(l + v);
        const F ln = dot(n, l);
        const F diffuse = max(ln, zero);
        const F specular = select(ln > zero, pow(max(dot(n, h), zero), F::set1(u.shininess)), zero);
        for (int c = 0; c < 3; ++c)
            out.colour[c] = clamp01(F::set1(u.ka[c] * u.intensity[c]) + F::set1(u.kd[c] * u.intensity[c]) * diffuse +
                                    F::set1(u.ks[c] * u.intensity[c]) * specular);
        out.colour[3] = F::set1(u.alpha);
    }
};
