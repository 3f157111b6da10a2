#pragma once
// User programs: a vertex function and a fragment function written once, as
// templates over the lane type L, and run by both paths: by the reference
// one vertex and one pixel at a time (L of width 1), by the fast path in
// the widest SIMD pass this CPU runs (16, 8 or 4 lanes) and on threads.
//
// A program is a struct in a header of its own, with no include guard:
//
//   struct Toon {                                   // toon_program.hpp
//       using Uniforms = ToonUniforms;              // what draw() takes, defined once elsewhere
//       static constexpr scanrast::Qualifier varyings[] = {scanrast::Qualifier::smooth, ...};
//       template <class L> static void vertex(const Uniforms&, const scanrast::VertexIn<L>&,
//                                             scanrast::VertexOut<L, N>&);
//       template <class L> static void fragment(const Uniforms&, const scanrast::FragmentIn<L, N>&,
//                                               scanrast::FragmentOut<L>&);
//   };
//
// and one source file of the program compiles it for every pass:
//
//   #define SCANRAST_PROGRAM Toon
//   #define SCANRAST_PROGRAM_FILE "toon_program.hpp"
//   #include <scanrast/program_passes.hpp>
//
// after which scanrast::draw(framebuffer, mesh, uniforms, options) draws it.
// A program that also declares `static constexpr bool shading_from_options
// = true;` has every varying flat when Options::shading is Shading::flat
// (as programs/gouraud.hpp, which draws both flat and Gouraud shading).
// A program that declares `static bool visibility_first(const Uniforms&)`
// promises that where it returns true its fragment function discards
// nothing and computes its colour from its input and uniforms alone (it
// writes nothing elsewhere): the fast path then draws such a draw, where
// it does not blend, visibility first. Every fragment is depth tested (and
// its depth written) in submission order, and the fragment function runs
// only for each pixel's last passing fragment, the one an unblended draw
// leaves: hidden fragments cost no shading. The image is the same.
// The header is compiled once per pass because a compiler gives a function
// the instruction set it is defined with: a template defined in an ordinary
// header and instantiated with AVX2 lanes could not inline the AVX2 lane
// operations (docs/programs.md). No flags, pragmas or attributes are asked
// of the user.
//
// Inside the functions, L::F is float lanes, L::M a lane mask, L::V3 three
// float lanes; lane functions (min, max, fmadd, sqrt, rsqrt, rcp, pow,
// select, clamp01, floor, dot, cross, normalize, length, reflect, mix,
// transform_point, transform_vector) are found by argument-dependent lookup.

#include <array>
#include <cstddef>
#include <cstdint>

#include "detail/config.hpp"
#if SCANRAST_CXX20

namespace scanrast {

// How a varying is interpolated across a triangle (GLSL's qualifiers):
// smooth is perspective-correct, noperspective linear in window space, flat
// the provoking (last) vertex's value.
enum class Qualifier : std::uint8_t { smooth, noperspective, flat };

inline constexpr int max_varyings = 16;   // floats a vertex function may hand on
inline constexpr int max_attributes = 8;  // user attributes a mesh may carry

namespace detail {
// Array sizes for n varyings (one where a program has none).
constexpr std::size_t slots(int n) noexcept { return n > 0 ? std::size_t(n) : 1u; }

// Whether program P takes flat shading from Options (see above).
template <class P> constexpr bool shading_from_options = [] {
    if constexpr (requires { P::shading_from_options; })
        return bool(P::shading_from_options);
    else
        return false;
}();
// Whether P's draw with uniforms u may be drawn visibility first (above).
template <class P, class U> bool visibility_first(const U& u) {
    if constexpr (requires { P::visibility_first(u); })
        return bool(P::visibility_first(u));
    else
        return false;
}
// Whether a draw may make some of P's varyings flat beyond their
// qualifiers: Options' flat shading (above), or, for a program declaring
// `static constexpr bool flat_per_draw = true;` (the built-in lighting's,
// whose texture coordinates are unused without a texture), the draw's mask.
template <class P> constexpr bool flat_per_draw = [] {
    if constexpr (requires { P::flat_per_draw; })
        return shading_from_options<P> || bool(P::flat_per_draw);
    else
        return shading_from_options<P>;
}();
}  // namespace detail

// What the vertex function reads of one vertex per lane: the mesh's arrays
// (an array the mesh does not have reads as 0, colour as (1, 1, 1, 1),
// alpha 1 where the mesh has colours but no alphas), and attribute k
// component c (a component past the attribute's size reads 0, the fourth
// 1, as in OpenGL). `index` is the vertex's index in the mesh.
template <class L> struct VertexIn {
    typename L::V3 position, normal;
    typename L::F colour[4];
    typename L::F texcoord[2];
    typename L::F attribute[max_attributes][4];
    typename L::I index;
};

// What it writes: the clip-space position (x, y, z, w) and N varyings.
template <class L, int N> struct VertexOut {
    static_assert(N >= 0 && N <= max_varyings, "a program has 0 to 16 varyings");
    typename L::F position[4];
    typename L::F varying[detail::slots(N)];
};

// What the fragment function reads of the pixels of its lanes: the
// varyings interpolated as their qualifiers say, the window position of
// the pixel centre (x + 0.5, y + 0.5; y up) and depth, whether the
// triangle faces the viewer (Options::front_face), the triangle's index in
// the draw (clipped pieces keep their triangle's). ddx(in, k) and
// ddy(in, k) are the exact screen-space derivatives of varying k, from its
// interpolation planes (not differences of neighbouring pixels).
namespace detail {
// What ddx and ddy read of a triangle: per pixel in x and in y, the
// gradient of each varying's interpolation plane (its numerator over
// q = 1/w for smooth ones) and of q's, and each varying's qualifier as
// drawn (flat for all where Options make the draw flat).
struct Gradients {
    float plane_dx[max_varyings], plane_dy[max_varyings];
    float q_dx = 0.0f, q_dy = 0.0f;
    Qualifier qualifier[max_varyings];
};
}  // namespace detail

template <class L, int N> struct FragmentIn {
    typename L::F varying[detail::slots(N)];
    typename L::F x, y, z;
    bool front_facing = true;
    std::uint32_t primitive = 0;
    // For ddx and ddy: the triangle's gradients, and 1/q at each lane.
    const detail::Gradients* gradients = nullptr;
    typename L::F inv_q;
    // The lanes that are fragments (covered, past the depth test); the
    // others are helper lanes, whose results are dropped and which sample()
    // does not sample.
    typename L::M active;
};

// What it writes: RGBA (blended and stored as Options::blend and the
// framebuffer's format say; 8-bit formats clamp to [0, 1], RGBA32F stores
// it as it is) and, per lane, whether the fragment is discarded (no colour,
// no depth written). Both start as 0 and no lane discarded.
template <class L> struct FragmentOut {
    typename L::F colour[4];
    typename L::M discard;
};

struct Mesh;
struct ClipVertex;
namespace fast {
struct FastDraw;
struct TriChunk;
struct BandTarget;
struct ShadeCounts;
}  // namespace fast

namespace detail {
// One pixel of a triangle as the reference interpolated it (in double,
// then rounded to float), with what ddx and ddy need (see FragmentIn).
struct ReferenceFragment {
    float varying[max_varyings];
    Gradients gradients;
    float inv_q = 1.0f;
    float x = 0.0f, y = 0.0f, z = 0.0f;  // pixel centre, window depth
    bool front_facing = true;
    std::uint32_t primitive = 0;
};

// The entry points of one program in one SIMD pass (fast/pass/program.hpp):
// only width-independent types cross them.
struct ProgramKernels {
    int width = 0;
    int varying_count = 0;
    const Qualifier* qualifiers = nullptr;
    bool shading_from_options = false;  // Options::shading == flat makes every varying flat
    // Fast path: the vertex stage of a draw's vertices [begin, end) (the or
    // of their outcodes), and a chunk's triangles of one band.
    std::uint32_t (*vertex_stage)(fast::FastDraw& d, std::size_t begin, std::size_t end) = nullptr;
    void (*draw_band)(const fast::TriChunk& c, std::size_t band, const fast::BandTarget& bt,
                      fast::ShadeCounts& counts) = nullptr;
    // Reference: vertex i of the mesh, and one fragment (false: discarded).
    void (*reference_vertex)(const void* uniforms, const Mesh& mesh, std::size_t i, ClipVertex& out) = nullptr;
    bool (*reference_fragment)(const void* uniforms, const ReferenceFragment& in, float (&colour)[4]) = nullptr;
};

// The varyings drawn flat, bit k for varying k: those qualified flat, and
// all of a program that takes its shading from Options when it is flat.
inline std::uint32_t flat_varyings(const ProgramKernels& k, bool flat_shading) noexcept {
    std::uint32_t mask = 0;
    for (int i = 0; i < k.varying_count; ++i)
        if (k.qualifiers[i] == Qualifier::flat || (flat_shading && k.shading_from_options)) mask |= 1u << i;
    return mask;
}

// ProgramTable<Uniforms>::for_width(w): the program drawn with these
// uniforms in the pass of width w (16, 8, 4 or 1), or null; reference():
// the reference's. Defined by <scanrast/program_passes.hpp>; where it is
// incomplete, the program was not compiled in this translation unit (see
// the header comment).
template <class Uniforms> struct ProgramTable;

// The uniforms (none) of the program the fast path draws clip-space input
// with where its built-in rasterizer does not (programs/clip_colour.hpp).
struct ClipColourUniforms {};
}  // namespace detail

}  // namespace scanrast
#endif  // SCANRAST_CXX20
