// Flat shading as a program: Gouraud's vertex function (programs/gouraud.hpp),
// each triangle in its provoking (last) vertex's colour. No include guard,
// no #include: compiled once per pass, after Gouraud.

struct Flat {
    using Uniforms = scanrast::detail::FlatUniforms;
    static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::flat, scanrast::Qualifier::flat,
                                                       scanrast::Qualifier::flat};
    template <class L>
    static void vertex(const Uniforms& u, const scanrast::VertexIn<L>& in, scanrast::VertexOut<L, 3>& out) {
        Gouraud::vertex(u, in, out);
    }
    template <class L>
    static void fragment(const Uniforms& u, const scanrast::FragmentIn<L, 3>& in, scanrast::FragmentOut<L>& out) {
        Gouraud::fragment(u, in, out);
    }
};
