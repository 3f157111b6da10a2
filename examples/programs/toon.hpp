// The toon (cel) shading program of example 15, compiled once per SIMD pass
// by <scanrast/program_passes.hpp>: no include guard, no #include (the
// example defines ToonUniforms before it).
//
// Vertex: the world normal, and the facing term n.v (n the unit normal, v
// the unit direction to the eye) as a varying of its own, so that the
// fragment function can take its screen-space derivatives.
// Fragment: Lambert's max(n.l, 0) quantised to `bands` flat tones, and the
// outline where n.v, extrapolated linearly, reaches 0 within
// `outline_width` pixels (outline(), which the Gooch program uses too).
struct Toon {
    using Uniforms = ToonUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
                                                       scanrast::Qualifier::smooth, scanrast::Qualifier::smooth};

    template <class L>
    static void vertex(const OutlinedUniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 4>& out) {
        using F = typename L::F;
        transform_point(u.mvp, in.position, out.position);
        const typename L::V3 p = transform_point3(u.model, in.position);
        const typename L::V3 n = normalize(transform_vector(u.normal_matrix, in.normal));
        const typename L::V3 eye{F::set1(u.eye.x), F::set1(u.eye.y), F::set1(u.eye.z)};
        out.varying[0] = n.x;
        out.varying[1] = n.y;
        out.varying[2] = n.z;
        out.varying[3] = dot(n, normalize(eye - p));  // n.v: 1 facing the eye, 0 on the contour
    }

    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 4>& in, scanrast::FragmentOut<L>& out) {
        using F = typename L::F;
        const typename L::V3 n = normalize(typename L::V3{in.varying[0], in.varying[1], in.varying[2]});
        const typename L::V3 l{F::set1(u.light.x), F::set1(u.light.y), F::set1(u.light.z)};

        // Cel bands: shade = (floor(N max(n.l, 0)) + 1) / N, the top band capped at 1.
        const F bands = F::set1(float(u.bands));
        const F level = min(floor(max(dot(n, l), F::set1(0.0f)) * bands), bands - F::set1(1.0f));
        const F shade = (level + F::set1(1.0f)) / bands;

        const typename L::M edge = outline(u, in);
        for (int c = 0; c < 3; ++c) out.colour[c] = select(edge, F::set1(u.ink[c]), F::set1(u.base[c]) * shade);
        out.colour[3] = F::set1(1.0f);
    }

    // The contour is where n.v = 0. Its first-order distance in pixels is
    // n.v / fwidth(n.v), fwidth = |ddx| + |ddy| (GLSL's): n.v changes fast
    // per pixel only where the surface turns away, so the band below
    // outline_width is an outline of about constant width on screen (on a
    // smooth silhouette n.v grows as the square root of the distance, so the
    // estimate is twice the distance: width 5, about 3 pixels). ddx and ddy
    // are exact, from the varying's interpolation plane.
    template <class L>
    static typename L::M outline(const OutlinedUniforms& u, const scanrast::FragmentIn<L, 4>& in) {
        using F = typename L::F;
        const F facing = in.varying[3];
        const F fwidth = max(abs(ddx(in, 3)) + abs(ddy(in, 3)), F::set1(1e-12f));
        return facing < F::set1(u.outline_width) * fwidth;
    }
};
