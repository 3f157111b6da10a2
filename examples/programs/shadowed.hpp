// The lit, shadowed program of example 18, compiled once per SIMD pass by
// <scanrast/program_passes.hpp>: no include guard, no #include (the example
// defines ShadowUniforms before it).
//
// Lambert's diffuse term of one point light and an ambient term,
// c = ka Ia + V kd Id max(n.l, 0), where V is the light's visibility from a
// shadow map: the fragment's depth seen from the light compared with the
// depth the light's depth pass stored there (Williams 1978). The map holds
// window depth; both sides are compared as the light's eye-space distance
// along its axis (the clip w), so that one bias in world units serves near
// and far. Percentage-closer filtering (Reeves, Salesin and Cook 1987)
// averages the comparisons of n x n neighbouring texels (the comparison
// first, then the average: averaging depths would not do).
struct Shadowed {
    using Uniforms = ShadowUniforms;
    static constexpr scanrast::Qualifier varyings[] = {
        scanrast::Qualifier::smooth, scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,  // world position
        scanrast::Qualifier::smooth, scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,  // world normal
        scanrast::Qualifier::smooth, scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,  // light clip x, y, z
        scanrast::Qualifier::smooth};                                                           // light clip w

    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 10>& out) {
        transform_point(u.mvp, in.position, out.position);
        const typename L::V3 p = transform_point3(u.model, in.position);
        const typename L::V3 n = transform_vector(u.normal_matrix, in.normal);
        out.varying[0] = p.x, out.varying[1] = p.y, out.varying[2] = p.z;
        out.varying[3] = n.x, out.varying[4] = n.y, out.varying[5] = n.z;
        // Light clip coordinates are linear in the vertex, so perspective-correct interpolation is exact.
        typename L::F light_clip[4];
        transform_point(u.light_mvp, in.position, light_clip);
        for (int c = 0; c < 4; ++c) out.varying[6 + c] = light_clip[c];
    }

    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 10>& in, scanrast::FragmentOut<L>& out) {
        using F = typename L::F;
        using V3 = typename L::V3;
        const F zero = F::set1(0.0f), one = F::set1(1.0f);
        const V3 p{in.varying[0], in.varying[1], in.varying[2]};
        const V3 n = normalize(V3{in.varying[3], in.varying[4], in.varying[5]});
        const V3 l =
            normalize(V3{F::set1(u.light_position.x), F::set1(u.light_position.y), F::set1(u.light_position.z)} - p);
        const F ln = dot(n, l);
        F visibility = one;
        if (u.taps > 0) {
            // Where the fragment falls in the map: the light's window coordinates (s, t) = ndc / 2 + 1/2,
            // and its distance along the light's axis, the clip w.
            const F w = in.varying[9], inv_w = one / w;
            const F s = in.varying[6] * inv_w * F::set1(0.5f) + F::set1(0.5f);
            const F t = in.varying[7] * inv_w * F::set1(0.5f) + F::set1(0.5f);
            // The bias: a constant, plus the receiver's depth change over the taps' reach (slope-scaled:
            // the plane tilted from the light by theta climbs tan(theta) per unit across it).
            const F cos_theta = max(ln, F::set1(0.05f));
            const F tan_theta = min(sqrt(max(one - cos_theta * cos_theta, zero)) / cos_theta, F::set1(10.0f));
            const float reach = 0.5f * float(u.taps - 1) + 1.0f;  // texels from the centre to the outer taps, and one
            const F bias = F::set1(u.bias) + F::set1(reach * u.texel_angle) * w * tan_theta;
            const float half = 0.5f * float(u.taps - 1), step = 1.0f / float(u.map_size);
            F lit = zero;
            for (int j = 0; j < u.taps; ++j)
                for (int i = 0; i < u.taps; ++i) {
                    F texel[4];  // nearest, magnified (zero derivatives): one texel of the map
                    sample_grad(*u.shadow_map, u.sampler, s + F::set1((float(i) - half) * step),
                                t + F::set1((float(j) - half) * step), zero, zero, zero, zero, texel);
                    // Window depth back to the light's eye-space distance: d = 2 f n / (f + n - z_ndc (f - n)).
                    const F z_ndc = texel[0] * F::set1(2.0f) - one;
                    const F stored = F::set1(2.0f * u.z_far * u.z_near) /
                                     (F::set1(u.z_far + u.z_near) - z_ndc * F::set1(u.z_far - u.z_near));
                    lit = lit + select(w - bias <= stored, one, zero);
                }
            visibility = lit * F::set1(1.0f / float(u.taps * u.taps));
        }
        const F diffuse = max(ln, zero) * visibility;
        for (int c = 0; c < 3; ++c) out.colour[c] = clamp01(F::set1(u.ambient[c]) + F::set1(u.diffuse[c]) * diffuse);
        out.colour[3] = one;
    }
};
