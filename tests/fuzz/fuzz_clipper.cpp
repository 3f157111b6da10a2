// Fuzz target: the clipper alone (scanrast::clip_triangle), on finite
// clip-space vertices of any magnitude, and a viewport anywhere.
//
// Checks, for the triangles (a, b, c) and (b, a, d), which share the edge
// a-b, each clipped against the planes its vertices' outcodes name (as
// draw() does): 0 or 3 .. max_clip_vertices vertices; every vertex finite,
// with w >= min_clip_w, inside every plane of the clip volume within a
// relative 1e-6 of its own size, so that its window position is within the
// guard band (plus the one pixel setup allows for rounding); input vertices
// kept exactly, the float copy of every position its double rounded; and
// the vertices on the shared edge identical, bit for bit, from both sides
// (where the two are clipped against the same planes, or the planes only
// one of them is clipped against are clear of the edge).

#include "fuzz_common.hpp"

namespace {

using scanrast::ClipPolygon;
using scanrast::ClipVertex;

double max_abs(const glm::dvec4& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), std::abs(p.w)}); }

void check_polygon(const scanrast::ClipVolume& vol, const scanrast::Viewport& vp, const ClipVertex (&in)[3],
                   const ClipPolygon& poly, const char* which) {
    const std::string name = which;
    fuzz::check(poly.count == 0 || (poly.count >= 3 && poly.count <= scanrast::max_clip_vertices),
                "polygon vertex count", name + ": " + std::to_string(poly.count));
    for (int k = 0; k < poly.count; ++k) {
        const std::size_t i = std::size_t(k);
        const glm::dvec4 p = poly.positions[i];
        const std::string at = name + " vertex " + std::to_string(k) + " " + fuzz::str(p);
        fuzz::check(scanrast::detail::all_finite(p), "a clipped vertex is not finite", at);
        fuzz::check(p.w >= scanrast::min_clip_w, "a clipped vertex has w < min_clip_w", at);
        fuzz::check(poly.vertices[i].position == glm::vec4(p), "the float position is not the double rounded", at);
        const int s = poly.source[i];
        fuzz::check(s >= -1 && s <= 2, "source", at);
        if (s >= 0)
            fuzz::check(p == glm::dvec4(in[s].position) && poly.vertices[i].position == in[s].position,
                        "an input vertex was not kept exactly", at);
        for (int j = 0; j < scanrast::clip_plane_count; ++j) {
            const scanrast::ClipPlane& plane = vol.planes[std::size_t(j)];
            const double n = std::abs(plane.normal.x) + std::abs(plane.normal.y) + std::abs(plane.normal.z) +
                             std::abs(plane.normal.w);
            const double d = plane.distance(p) / (n * max_abs(p));
            fuzz::check(
                d >= -1e-6, "a clipped vertex is outside a plane",
                at + ": plane " + std::to_string(j) + ", relative distance " + fuzz::str(glm::dvec4(d, 0, 0, 0)));
        }
        // Setup's snap: the window position within the guard band, plus one pixel.
        const scanrast::NdcVertex ndc =
            s >= 0 ? scanrast::perspective_divide(poly.vertices[i].position) : scanrast::perspective_divide(p);
        const double wx = (double(ndc.ndc.x) + 1.0) * 0.5 * vp.width + vp.x;
        const double wy = (double(ndc.ndc.y) + 1.0) * 0.5 * vp.height + vp.y;
        const double limit = scanrast::guard_band_extent + 1.0;
        fuzz::check(std::abs(wx) <= limit && std::abs(wy) <= limit, "a clipped vertex is beyond the guard band",
                    at + " window " + std::to_string(wx) + ", " + std::to_string(wy));
    }
}

// The polygon's vertices on input edge e, as a sorted list.
std::vector<glm::dvec4> on_edge(const ClipPolygon& poly, int e) {
    std::vector<glm::dvec4> v;
    for (int k = 0; k < poly.count; ++k)
        if (poly.on_edge[std::size_t(k)] & (1u << e)) v.push_back(poly.positions[std::size_t(k)]);
    std::sort(v.begin(), v.end(), [](const glm::dvec4& a, const glm::dvec4& b) {
        for (int c = 0; c < 4; ++c)
            if (a[c] != b[c]) return a[c] < b[c];
        return false;
    });
    return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Input in(data, size);
    const int m = scanrast::max_framebuffer_size;
    const std::uint8_t shape = in.byte();
    scanrast::Viewport vp{0, 0, 64, 48};
    if (shape & 1u) vp = {in.below(2 * m + 1) - m, in.below(2 * m + 1) - m, 1 + in.below(m), 1 + in.below(m)};
    const scanrast::ClipVolume vol = scanrast::clip_volume(vp.x, vp.y, vp.width, vp.height);

    ClipVertex v[4];
    for (ClipVertex& x : v) {
        const std::uint8_t kind = in.byte() % 4;
        for (int c = 0; c < 4; ++c)
            x.position[c] = kind == 0   ? in.raw_finite()
                            : kind == 1 ? in.nice(-3.0f, 3.0f)
                                        : in.scaled(kind == 2 ? 20 : 127);
        x.colour = glm::vec4(in.nice(0, 1), in.nice(0, 1), in.nice(0, 1), 1.0f);
    }
    const ClipVertex t1[3] = {v[0], v[1], v[2]};
    const ClipVertex t2[3] = {v[1], v[0], v[3]};
    const auto mask = [&](const ClipVertex(&t)[3]) {
        return (scanrast::outcode(vol, t[0].position) | scanrast::outcode(vol, t[1].position) |
                scanrast::outcode(vol, t[2].position)) &
               scanrast::clip_planes_mask;
    };
    const bool all_planes = (shape & 2u) != 0;
    const std::uint32_t m1 = all_planes ? scanrast::clip_planes_mask : mask(t1);
    const std::uint32_t m2 = all_planes ? scanrast::clip_planes_mask : mask(t2);
    const ClipPolygon p1 = scanrast::clip_triangle(vol, t1[0], t1[1], t1[2], m1);
    const ClipPolygon p2 = scanrast::clip_triangle(vol, t2[0], t2[1], t2[2], m2);
    check_polygon(vol, vp, t1, p1, "(a, b, c)");
    check_polygon(vol, vp, t2, p2, "(b, a, d)");
    // A plane only one triangle clips against has a and b inside it (else
    // both would), so it cannot cut the shared edge: unless the edge lies on
    // it (then the other triangle is wholly outside it and covers nothing),
    // or within rounding of it (a vertex made on the edge by an earlier plane
    // may fall either side). Those cases are not compared.
    bool comparable = true;
    for (int i = 0; i < scanrast::clip_plane_count; ++i) {
        if (!((m1 ^ m2) & (1u << i))) continue;
        const scanrast::ClipPlane& plane = vol.planes[std::size_t(i)];
        for (const ClipVertex* x : {&v[0], &v[1]}) {
            const glm::dvec4 q(x->position);
            if (!(plane.distance(q) > 1e-6 * max_abs(q))) comparable = false;
        }
    }
    if (comparable && p1.count >= 3 && p2.count >= 3) {
        // Edge a-b is edge 0 of both (from vertex 0 to vertex 1).
        const std::vector<glm::dvec4> e1 = on_edge(p1, 0), e2 = on_edge(p2, 0);
        std::string detail = "(a, b, c):";
        for (const glm::dvec4& p : e1) detail += " " + fuzz::str(p);
        detail += "; (b, a, d):";
        for (const glm::dvec4& p : e2) detail += " " + fuzz::str(p);
        fuzz::check(e1 == e2, "the shared edge clips differently from its two sides", detail);
    }
    return 0;
}
