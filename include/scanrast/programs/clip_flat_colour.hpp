// The flat-shaded twin of ClipColour (programs/clip_colour.hpp): each
// triangle in its provoking (last) vertex's colour. No include guard, no
// #include: compiled once per pass, after ClipColour.

struct ClipFlatColour {
    using Uniforms = scanrast::detail::ClipFlatColourUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::flat, scanrast::Qualifier::flat,
                                                       scanrast::Qualifier::flat, scanrast::Qualifier::flat};
    template <class L>
    static void vertex(const Uniforms&, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 4>& out) {
        ClipColour::vertex(scanrast::detail::ClipColourUniforms{}, in, out);
    }
    template <class L>
    static void fragment(const Uniforms&, const scanrast::FragmentIn<L, 4>& in, scanrast::FragmentOut<L>& out) {
        for (int c = 0; c < 4; ++c) out.colour[c] = in.varying[c];
    }
};
