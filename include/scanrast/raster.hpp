#pragma once
// Scanline rasterization: for every row the exact span of covered pixels
// from the integer edge functions, then the span loop: barycentric
// coordinates -> depth test -> colour -> blend and write (blend.hpp).
//
// Barycentric coordinates come from the same exact edge functions that
// decide coverage: lambda_i = E_i(p) / (E_0 + E_1 + E_2) at the pixel centre.
// Colour is interpolated perspective-correctly by default (lambda_i / w_i,
// renormalised), or linearly in screen space as an option; window depth is
// always linear in screen space.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>

#include <glm/glm.hpp>

#include "blend.hpp"
#include "detail/numeric.hpp"
#include "framebuffer.hpp"
#include "setup.hpp"

namespace scanrast {

enum class DepthFunc { never, less, equal, lequal, greater, notequal, gequal, always };
// How colour varies across a triangle:
//   flat     one colour per triangle: every vertex carries the provoking
//            vertex's lit colour;
//   gouraud  lighting per vertex (the lecture's model), the colours
//            interpolated;
//   phong    per-pixel Phong shading: the eye-space normal and position are
//            interpolated, and a fragment shader (scanrast/shading.hpp)
//            renormalises the normal and evaluates the lighting per fragment.
//            rasterize() itself only interpolates; draw() supplies the shader.
enum class Shading { flat, gouraud, phong };
enum class Interpolation { perspective, screen_linear };

struct RasterState {
    bool depth_test = true;
    DepthFunc depth_func = DepthFunc::less;
    bool depth_write = true;
    Shading shading = Shading::gouraud;  // flat: every vertex carries the provoking vertex's colour
    Interpolation interpolation = Interpolation::perspective;
    BlendMode blend = BlendMode::none;  // blend.hpp: what is computed, per format
    ColourMask colour_mask{};           // the channels written; the others keep their stored value
};

// Does a fragment at depth `incoming` pass against the stored depth?
inline bool depth_passes(DepthFunc f, float incoming, float stored) noexcept {
    switch (f) {
        case DepthFunc::never: return false;
        case DepthFunc::less: return incoming < stored;
        case DepthFunc::equal: return incoming == stored;
        case DepthFunc::lequal: return incoming <= stored;
        case DepthFunc::greater: return incoming > stored;
        case DepthFunc::notequal: return incoming != stored;
        case DepthFunc::gequal: return incoming >= stored;
        case DepthFunc::always: return true;
    }
    return false;
}

// A run of covered pixels [x0, x1) on window row y.
struct Span {
    int y = 0, x0 = 0, x1 = 0;
};

// The covered pixels of row py, solved exactly from the three edge
// inequalities a px + (b py + c + bias) >= 0; false if none.
inline bool row_span(const TriangleSetup& t, int py, Span& span) noexcept {
    std::int64_t lo = t.bounds.x0, hi = std::int64_t(t.bounds.x1) - 1;
    for (const EdgeFunction& e : t.edges) {
        const std::int64_t k = e.b * py + e.c + e.bias;
        if (e.a > 0)
            lo = std::max(lo, detail::ceil_div(-k, e.a));
        else if (e.a < 0)
            hi = std::min(hi, detail::floor_div(k, -e.a));
        else if (k < 0)
            return false;
    }
    if (lo > hi) return false;
    span = {py, int(lo), int(hi) + 1};
    return true;
}

// Calls f(span) for every non-empty span of the triangle, bottom row first.
template <class F> void for_each_span(const TriangleSetup& t, F&& f) {
    Span s;
    for (int py = t.bounds.y0; py < t.bounds.y1; ++py)
        if (row_span(t, py, s)) f(s);
}

// The screen-space barycentric coordinates at the centre of pixel (px, py).
inline std::array<double, 3> barycentrics(const TriangleSetup& t, int px, int py) noexcept {
    const double area = double(t.area);
    return {double(t.edges[0](px, py)) / area, double(t.edges[1](px, py)) / area, double(t.edges[2](px, py)) / area};
}

// Attribute weights: the barycentrics themselves (screen-linear) or
// perspective-correct, lambda_i / w_i divided by the sum of lambda_j / w_j.
inline std::array<double, 3> attribute_weights(const TriangleSetup& t, const std::array<double, 3>& l,
                                               Interpolation mode) noexcept {
    if (mode == Interpolation::screen_linear) return l;
    const double q0 = l[0] * t.inv_w[0], q1 = l[1] * t.inv_w[1], q2 = l[2] * t.inv_w[2];
    const double s = q0 + q1 + q2;
    return {q0 / s, q1 / s, q2 / s};
}

// Everything a fragment shader sees.
struct Fragment {
    int x = 0, y = 0;                 // window pixel
    float depth = 0.0f;               // window depth
    std::array<double, 3> weights{};  // attribute weights of the three vertices
    glm::vec4 colour{0.0f};           // interpolated colour
    glm::vec3 eye_position{0.0f};     // interpolated eye-space position
    glm::vec3 eye_normal{0.0f};       // interpolated eye-space normal (not renormalised)
};

template <class V> V interpolate(const std::array<double, 3>& w, const V& a, const V& b, const V& c) noexcept {
    using D = glm::vec<V::length(), double>;
    return V(w[0] * D(a) + w[1] * D(b) + w[2] * D(c));
}

struct FragmentCounts {
    std::uint64_t fragments = 0;  // covered pixels
    std::uint64_t passed = 0;     // of those, passing the depth test
};

// The colour a fragment gets when no other shader is given: its
// interpolated (Gouraud) colour.
struct InterpolatedColour {
    glm::vec4 operator()(const Fragment& f) const noexcept { return f.colour; }
};

namespace detail {
// One covered pixel (px, py) of triangle t up to its colour: interpolation,
// the depth test against *stored (none where stored is null, no depth
// buffer) and its depth write, and the shader. False if the depth test fails.
template <class Shader>
bool shade_fragment(const TriangleSetup& t, const RasterState& state, Shader&& shade, int px, int py, float* stored,
                    glm::vec4& colour, FragmentCounts& counts) {
    const auto& v = t.vertices;
    Fragment f;
    f.x = px;
    f.y = py;
    const std::array<double, 3> l = barycentrics(t, px, py);
    f.depth = std::clamp(float(l[0] * t.depth[0] + l[1] * t.depth[1] + l[2] * t.depth[2]), 0.0f, 1.0f);
    ++counts.fragments;
    const bool test = state.depth_test && stored != nullptr;
    if (test && !depth_passes(state.depth_func, f.depth, *stored)) return false;
    f.weights = attribute_weights(t, l, state.interpolation);
    if constexpr (requires { shade.program_fragment(t, f, l, colour); }) {
        // A user program (program.hpp): it may discard the fragment, and a
        // discarded fragment writes no depth either.
        if (!shade.program_fragment(t, f, l, colour)) return false;
    } else {
        f.colour = state.shading == Shading::flat ? v[0].colour
                                                  : interpolate(f.weights, v[0].colour, v[1].colour, v[2].colour);
        f.eye_position = interpolate(f.weights, v[0].eye_position, v[1].eye_position, v[2].eye_position);
        f.eye_normal = interpolate(f.weights, v[0].eye_normal, v[1].eye_normal, v[2].eye_normal);
        colour = shade(f);
    }
    ++counts.passed;
    if (test && state.depth_write) *stored = f.depth;
    return true;
}
}  // namespace detail

// One covered pixel (px, py) of triangle t: interpolation, the depth test
// against `stored`, and the shaded colour blended and written into `colour`
// (blend.hpp).
template <class Colour, class Shader>
void shade_pixel(const TriangleSetup& t, const RasterState& state, Shader&& shade, int px, int py, float& stored,
                 Colour& colour, FragmentCounts& counts) {
    glm::vec4 c;
    if (detail::shade_fragment(t, state, shade, px, py, &stored, c, counts))
        write_fragment(colour, c, state.blend, state.colour_mask);
}

// The same for pixel (px, py) of a target (no depth test without a depth buffer).
template <class Shader>
void shade_pixel(const TriangleSetup& t, const RasterState& state, Shader&& shade, int px, int py,
                 const FramebufferView& target, FragmentCounts& counts) {
    float depth = 0.0f;
    float* stored = nullptr;
    if (target.has_depth()) {
        depth = target.depth.read(px, py);
        stored = &depth;
    }
    glm::vec4 c;
    if (!detail::shade_fragment(t, state, shade, px, py, stored, c, counts)) return;
    if (stored != nullptr && state.depth_test && state.depth_write) target.depth.write(px, py, depth);
    write_fragment(target.colour, px, py, c, state.blend, state.colour_mask);
}

// Rasterizes one set-up triangle into a target (validate() it first).
// `shade(fragment)` gives the colour of each fragment that passes the depth
// test.
template <class Shader = InterpolatedColour>
FragmentCounts rasterize(const TriangleSetup& t, const FramebufferView& target, const RasterState& state,
                         Shader&& shade = {}) {
    FragmentCounts counts;
    for_each_span(t, [&](const Span& s) {
        for (int px = s.x0; px < s.x1; ++px) shade_pixel(t, state, shade, px, s.y, target, counts);
    });
    return counts;
}

template <class Colour, class Shader = InterpolatedColour>
FragmentCounts rasterize(const TriangleSetup& t, BasicFramebuffer<Colour>& fb, const RasterState& state,
                         Shader&& shade = {}) {
    return rasterize(t, fb.view(), state, std::forward<Shader>(shade));
}

// A clipped polygon that snapping folded over itself (see fan_pieces): its
// fan pieces, each set up counter-clockwise, with +1 where the piece turns
// as the whole polygon does and -1 where it turns against it. The sum of
// these over the pieces containing a pixel centre is the snapped polygon's
// winding number there; the polygon covers the centres where it is 1, each
// once, drawn with the attributes of the first piece (+1) containing it.
// Every edge test is a piece's own, with its fill rule, so the polygon's
// outer edges meet its neighbours' as any triangle's do.
struct FoldedPolygon {
    std::array<TriangleSetup, max_clip_vertices - 2> pieces;
    std::array<int, max_clip_vertices - 2> winding{};
    int count = 0;
    PixelRect bounds;  // the union of the pieces' bounds
};

// Sets up a folded polygon from its vertices in order; culled (and nothing
// set up) if the whole polygon faces the culled way.
inline SetupStatus setup_folded(const SetupInput* in, const std::int64_t* x, const std::int64_t* y, int n,
                                const Fan& fan, const Viewport& viewport, const PixelRect& scissor, CullMode cull,
                                FrontFace front, FoldedPolygon& out) noexcept {
    out.count = 0;
    out.bounds = {0, 0, 0, 0};
    if (!cull_keeps(cull, front, fan.winding > 0, fan.winding < 0)) return SetupStatus::culled;
    for (int i = 1; i + 1 < n; ++i) {
        const int a = fan.apex, b = (fan.apex + i) % n, c = (fan.apex + i + 1) % n;
        const std::int64_t area = signed_area2(x[a], y[a], x[b], y[b], x[c], y[c]);
        TriangleSetup& t = out.pieces[std::size_t(out.count)];
        if (area == 0 ||
            setup_triangle(in[a], in[b], in[c], viewport, scissor, CullMode::none, front, t) != SetupStatus::visible)
            continue;
        out.winding[std::size_t(out.count)] = (area > 0) == (fan.winding > 0) ? 1 : -1;
        out.bounds = out.count == 0
                         ? t.bounds
                         : PixelRect{std::min(out.bounds.x0, t.bounds.x0), std::min(out.bounds.y0, t.bounds.y0),
                                     std::max(out.bounds.x1, t.bounds.x1), std::max(out.bounds.y1, t.bounds.y1)};
        ++out.count;
    }
    return out.count > 0 ? SetupStatus::visible : SetupStatus::degenerate;
}

// Calls visit(piece, px, py) once for every pixel of `clip` the folded polygon covers.
template <class Visit> void for_each_folded_pixel(const FoldedPolygon& f, const PixelRect& clip, Visit&& visit) {
    const auto inside = [](const TriangleSetup& t, int px, int py) {
        return t.edges[0].inside(px, py) && t.edges[1].inside(px, py) && t.edges[2].inside(px, py);
    };
    for (int j = 0; j < f.count; ++j) {
        if (f.winding[std::size_t(j)] < 0) continue;
        const TriangleSetup& t = f.pieces[std::size_t(j)];
        Span s;
        for (int py = std::max(t.bounds.y0, clip.y0); py < std::min(t.bounds.y1, clip.y1); ++py) {
            if (!row_span(t, py, s)) continue;
            for (int px = std::max(s.x0, clip.x0); px < std::min(s.x1, clip.x1); ++px) {
                int sum = 0;
                bool earlier = false;
                for (int k = 0; k < f.count; ++k)
                    if (inside(f.pieces[std::size_t(k)], px, py)) {
                        sum += f.winding[std::size_t(k)];
                        earlier = earlier || (k < j && f.winding[std::size_t(k)] > 0);
                    }
                if (sum == 1 && !earlier) visit(t, px, py);
            }
        }
    }
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
