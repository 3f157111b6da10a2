// Per-pixel Phong shading as a program: the eye-space position and normal
// interpolated perspective-correct, the normal renormalised, and the
// lighting equations (both models, every light type) evaluated per
// fragment. Alpha is the material's diffuse alpha. Pipeline::texture and
// alpha_cutoff as in gouraud.hpp. No include guard, no #include: compiled
// once per pass.

struct Phong {
    using Uniforms = scanrast::detail::PhongUniforms;
    // Position, normal, then the texture coordinates (flat without a texture).
    static constexpr scanrast::Qualifier varyings[] = {
        scanrast::Qualifier::smooth, scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
        scanrast::Qualifier::smooth, scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
        scanrast::Qualifier::smooth, scanrast::Qualifier::smooth};
    static constexpr bool flat_per_draw = true;
    // Without the alpha test nothing is discarded: hidden fragments need no shading.
    static bool visibility_first(const Uniforms& u) { return !(u.lit->alpha_cutoff > 0.0f); }

    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 8>& out) {
        const scanrast::fast::VertexUniforms& v = *u.lit;
        transform_point(v.mvp, in.position, out.position);
        const typename L::V3 p = transform_point3(v.model_view, in.position);
        const typename L::V3 n = normalize(transform_vector(v.normal, in.normal));
        out.varying[0] = p.x, out.varying[1] = p.y, out.varying[2] = p.z;
        out.varying[3] = n.x, out.varying[4] = n.y, out.varying[5] = n.z;
        out.varying[6] = in.texcoord[0], out.varying[7] = in.texcoord[1];
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 8>& in, scanrast::FragmentOut<L>& out) {
        using F = typename L::F;
        const scanrast::fast::VertexUniforms& v = *u.lit;
        const typename L::V3 p{in.varying[0], in.varying[1], in.varying[2]};
        // Shorter than unit between differing vertex normals: renormalised.
        const typename L::V3 n = normalize(typename L::V3{in.varying[3], in.varying[4], in.varying[5]});
        const typename L::V3 c = illuminate(v, p, n);
        out.colour[0] = c.x, out.colour[1] = c.y, out.colour[2] = c.z;
        out.colour[3] = F::set1(v.material.alpha);
        modulate_and_test(v, in, Uniforms::texcoord_varying, out);
    }
};
