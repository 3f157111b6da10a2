// The built-in lighting as a program (program.hpp): the lighting equations
// per vertex (Gouraud shading), in eye space, both models and every light
// type, as the fast path's vertex stage evaluates them (lanes::illuminate),
// the colour interpolated perspective-correct (flat shading where
// Options::shading says so: shading_from_options, program.hpp); unlit meshes in their vertex
// colours or the material's diffuse colour. Alpha is the material's diffuse
// alpha. With Pipeline::texture, GL_MODULATE: the colour times the texel at
// the interpolated texture coordinates; with Pipeline::alpha_cutoff, the
// alpha test. The fast path draws the built-in lighting through it where its
// own rasterizer does not go (textures, blending, colour masks, alpha, BGRA8,
// RGBA32F and views). Copy it to start a program of your own.
// No include guard, no #include: compiled once per pass.

struct Gouraud {
    using Uniforms = scanrast::detail::GouraudUniforms;
    // The colour, then the texture coordinates (Uniforms::texcoord_varying),
    // which a draw without a texture leaves flat: flat_per_draw.
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
                                                       scanrast::Qualifier::smooth, scanrast::Qualifier::smooth,
                                                       scanrast::Qualifier::smooth};
    static constexpr bool shading_from_options = true;
    static constexpr bool flat_per_draw = true;
    // Without the alpha test nothing is discarded: hidden fragments need no shading.
    static bool visibility_first(const Uniforms& u) { return !(u.lit->alpha_cutoff > 0.0f); }

    // The lit (or unlit) colour of a vertex (its alpha is the same for every
    // vertex: a uniform, not a varying).
    template <class L>
    static void vertex(const scanrast::detail::GouraudUniforms& u, const scanrast::VertexIn<L>& in,
                       scanrast::VertexOut<L, 5>& out) {
        const scanrast::fast::VertexUniforms& v = *u.lit;
        transform_point(v.mvp, in.position, out.position);  // bit for bit the reference's
        typename L::V3 c;
        if (v.lighting) {
            const typename L::V3 p = transform_point3(v.model_view, in.position);
            const typename L::V3 n = normalize(transform_vector(v.normal, in.normal));
            c = illuminate(v, p, n);  // emission + global ambient + the lights (lighting.hpp's equations)
        } else {
            c = u.mesh_colours ? typename L::V3{in.colour[0], in.colour[1], in.colour[2]} : splat3(v.material.diffuse);
            c = {clamp01(c.x), clamp01(c.y), clamp01(c.z)};
        }
        out.varying[0] = c.x, out.varying[1] = c.y, out.varying[2] = c.z;
        out.varying[3] = in.texcoord[0], out.varying[4] = in.texcoord[1];
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 5>& in, scanrast::FragmentOut<L>& out) {
        const scanrast::fast::VertexUniforms& v = *u.lit;
        for (int c = 0; c < 3; ++c) out.colour[c] = in.varying[c];
        out.colour[3] = L::F::set1(v.lighting ? v.material.alpha : 1.0f);
        modulate_and_test(v, in, Uniforms::texcoord_varying, out);
    }
};
