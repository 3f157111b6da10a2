// Fuzz target: "nice" floats (finite, bounded) through the whole pipeline,
// checking the coverage invariants on a tiled fan.
//
// The fan: a centre point inside the square [-R, R]^2 (NDC, R >= 1, so the
// square contains the viewport) joined to points on the square's boundary,
// in order around it, the four corners among them. Its triangles tile the
// square, so with every vertex in front of the eye and between the near and
// far planes each pixel of the viewport is covered exactly once, whatever
// each vertex's w and z (shared vertices are the same clip-space point in
// every triangle). R reaches 1e5, far beyond the guard band, so the shared
// edges are clipped too. In the other mode, z is anything in a bounded
// range (near- and far-plane clipping cut the fan): every pixel at most
// once. (With w of mixed sign the fan would not tile: a triangle with a
// vertex behind the eye covers what lies outside its projected corners.)
//
// The reference (draw_triangles, a fragment counter per pixel) and the fast
// path (draw(), see ClipMesh) must both show it, and cover alike.

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Input in(data, size);
    const fuzz::Target target = fuzz::read_target(in);
    scanrast::Options o = fuzz::read_options(in);
    o.viewport = target.viewport;
    o.cull = scanrast::CullMode::none;  // a fan of one winding; culling is not what is tested here
    o.depth_test = false;
    o.shading = scanrast::Shading::gouraud;
    o.path = scanrast::Path::reference;  // the reference's custom shader below; draw_fast picks the fast path itself
    const bool inside = !in.flag();      // every vertex inside the near and far planes, w > 0

    // The square: half size R, 1.0001 .. 1e5, log-uniform.
    const double R = std::pow(10.0, 0.0001 + 5.0 * double(in.u16()) / 65535.0);
    // Boundary points by their position along the perimeter (0 .. 4), with the corners.
    std::vector<double> s = {0.0, 1.0, 2.0, 3.0};
    const int extra = in.below(13);
    for (int i = 0; i < extra; ++i) s.push_back(4.0 * double(in.u16()) / 65536.0);
    std::sort(s.begin(), s.end());
    // Distinct points: two ring vertices at one NDC point (with different w)
    // would make a triangle seen edge-on (zero area), which clipping can
    // turn into a sliver over the pixel centres on its line (see
    // tests/robustness_test.cpp).
    s.erase(std::unique(s.begin(), s.end()), s.end());
    const auto boundary = [&](double t) {
        // Counter-clockwise from the lower left corner.
        const int side = int(t);
        const double f = t - side;
        switch (side) {
            case 0: return glm::dvec2(-R + 2 * R * f, -R);
            case 1: return glm::dvec2(R, -R + 2 * R * f);
            case 2: return glm::dvec2(R - 2 * R * f, R);
            default: return glm::dvec2(-R, R - 2 * R * f);
        }
    };
    const glm::dvec2 centre(double(in.nice(-0.999f, 0.999f)) * R, double(in.nice(-0.999f, 0.999f)) * R);

    // One clip-space vertex per point: w (ndc, z, 1).
    const auto vertex = [&](glm::dvec2 p) {
        double w, z;
        if (inside) {
            w = std::pow(10.0, -3.0 + 6.0 * double(in.u16()) / 65535.0);  // 1e-3 .. 1e3
            z = double(in.nice(-0.999f, 0.999f));
        } else {
            w = double(in.nice(1e-3f, 2.0f));
            z = double(in.nice(-3.0f, 3.0f));
        }
        scanrast::ClipVertex v;
        v.position = glm::vec4(float(p.x * w), float(p.y * w), float(z * w), float(w));
        v.colour = glm::vec4(in.nice(0, 1), in.nice(0, 1), in.nice(0, 1), 1.0f);
        return v;
    };
    const scanrast::ClipVertex c = vertex(centre);
    std::vector<scanrast::ClipVertex> ring;
    for (double t : s) ring.push_back(vertex(boundary(t)));
    std::vector<scanrast::ClipVertex> tris;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        tris.push_back(c);
        tris.push_back(ring[i]);
        tris.push_back(ring[(i + 1) % ring.size()]);
    }
    const std::uint64_t n = tris.size() / 3;
    // Rounding w (ndc, z, 1) to float moves a vertex's NDC position by a
    // relative 1e-7 or so; R > 1.0001 keeps the square around the viewport.
    // It can also turn a sliver of the fan round, and snapping to 1/256
    // pixel can move a vertex (one clipping made, say) across a neighbour's
    // edge: then what is drawn does not tile the square, and coverage is not
    // counted. The fan tiles where every triangle, as drawn (clipped and
    // snapped), winds counter-clockwise without folding over itself.
    bool tiles = true;
    std::vector<std::vector<glm::i64vec2>> drawn;  // each triangle's polygon as drawn (clipped, snapped)
    const scanrast::ClipVolume volume =
        scanrast::clip_volume(target.viewport.x, target.viewport.y, target.viewport.width, target.viewport.height);
    for (std::size_t i = 0; i < tris.size() && tiles; i += 3) {
        const scanrast::ClipVertex &a = tris[i], &b = tris[i + 1], &d = tris[i + 2];
        tiles = scanrast::projected_winding(a.position, b.position, d.position) > 0;
        const std::uint32_t codes[3] = {scanrast::outcode(volume, a.position), scanrast::outcode(volume, b.position),
                                        scanrast::outcode(volume, d.position)};
        if (codes[0] & codes[1] & codes[2]) continue;
        const scanrast::ClipPolygon poly =
            scanrast::clip_triangle(volume, a, b, d, (codes[0] | codes[1] | codes[2]) & scanrast::clip_planes_mask);
        std::int64_t x[scanrast::max_clip_vertices], y[scanrast::max_clip_vertices];
        for (int k = 0; k < poly.count; ++k) {
            const scanrast::NdcVertex n = scanrast::perspective_divide(poly, k);
            x[k] = scanrast::snap_to_fixed_clamped(n.ndc.x, target.viewport.x, target.viewport.width);
            y[k] = scanrast::snap_to_fixed_clamped(n.ndc.y, target.viewport.y, target.viewport.height);
        }
        // Flat (every vertex on one line: no pixels), or a counter-clockwise
        // fan of pieces of positive area. A polygon of zero area that is not
        // flat is a bowtie: snapping turned part of it round, and its
        // neighbours overlap where it folded.
        bool flat = true;
        for (int k = 1; k + 1 < poly.count; ++k)
            flat = flat && (x[k] - x[0]) * (y[k + 1] - y[0]) == (x[k + 1] - x[0]) * (y[k] - y[0]);
        const scanrast::Fan f = scanrast::fan_pieces(x, y, poly.count);
        drawn.emplace_back();
        for (int k = 0; k < poly.count; ++k) drawn.back().push_back({x[k], y[k]});
        tiles = tiles &&
                (poly.count < 3 || flat || (f.winding > 0 && !f.folded && f.keep == (1u << (poly.count - 2)) - 1u));
    }

    scanrast::Framebuffer ref = target.make();
    std::vector<int> count(std::size_t(target.width) * std::size_t(target.height), 0);
    const scanrast::Stats rs = scanrast::draw_triangles(ref, std::span<const scanrast::ClipVertex>(tris), o,
                                                        fuzz::CheckingShader{&target, &count});
    fuzz::check_drawn(rs, n, target, ref, "reference");
    // Snapping moves each drawn vertex by at most half a subpixel step in x
    // and y, so each drawn edge lies within 0.71 subpixel steps of the exact
    // one. The exact pieces tile; a pixel centre where the drawn ones do not
    // (covered twice, or not at all) is within that distance of a drawn edge:
    // of all but one of the pieces covering it, or of some piece. Only
    // pixels deeper inside than one step count.
    const auto near_edge = [](const std::vector<glm::i64vec2>& poly, glm::dvec2 p) {
        for (std::size_t k = 0; k < poly.size(); ++k) {
            const glm::dvec2 a(poly[k]), b(poly[(k + 1) % poly.size()]);
            const glm::dvec2 ab = b - a;
            const double len2 = glm::dot(ab, ab);
            const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
            if (glm::length(p - (a + t * ab)) <= 1.0) return true;
        }
        return false;
    };
    const auto deep_inside = [&](const std::vector<glm::i64vec2>& poly, glm::dvec2 p) {
        if (poly.size() < 3 || near_edge(poly, p)) return false;
        int winding = 0;  // p is on no edge: the crossing count decides
        for (std::size_t k = 0; k < poly.size(); ++k) {
            const glm::dvec2 a(poly[k]), b(poly[(k + 1) % poly.size()]);
            const double cross = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);  // > 0: p left of a -> b
            if (a.y <= p.y && b.y > p.y && cross > 0) ++winding;
            if (a.y > p.y && b.y <= p.y && cross < 0) --winding;
        }
        return winding != 0;
    };
    bool excused = false;  // a pixel whose count snapping explains
    for (int y = 0; y < target.height; ++y)
        for (int x = 0; x < target.width; ++x) {
            const int k = count[std::size_t(y) * std::size_t(target.width) + std::size_t(x)];
            const std::string at =
                "(" + std::to_string(x) + ", " + std::to_string(y) + ") covered " + std::to_string(k) + " times";
            if (!tiles) continue;
            const bool expected = !(inside && target.in_scissor(x, y)) ? k <= 1 : k == 1;
            if (expected) continue;
            // The centre of pixel (x, y) in 16.8 window coordinates.
            const glm::dvec2 centre_px(double(x) * scanrast::subpixel_one, double(y) * scanrast::subpixel_one);
            int deep = 0, near = 0;
            for (const auto& poly : drawn) {
                deep += deep_inside(poly, centre_px) ? 1 : 0;
                near += poly.size() >= 3 && near_edge(poly, centre_px) ? 1 : 0;
            }
            fuzz::check(k <= deep + near && deep <= 1 && (k != 0 || (near > 0 && deep == 0)),
                        k > 1 ? "a pixel covered more than once by the fan, away from the snapped edges"
                              : "a pixel of the fan not covered, away from the snapped edges",
                        at);
            excused = true;
        }

    scanrast::Framebuffer fast = target.make();
    const scanrast::Stats fs = fuzz::draw_fast(fast, tris, o);
    fuzz::check_drawn(fs, n, target, fast, "fast path");
    fuzz::check_same_stats(rs, fs);
    // Covered pixels: those whose colour or depth changed (no depth test: the
    // depth buffer stays; colours are never the clear colour's alpha 0.4).
    const scanrast::Rgba8 clear = scanrast::to_rgba8(fuzz::clear_colour);
    for (int y = 0; y < target.height; ++y)
        for (int x = 0; x < target.width; ++x) {
            const bool a = count[std::size_t(y) * std::size_t(target.width) + std::size_t(x)] > 0;
            const bool b = !(fast.colour(x, y) == clear);
            fuzz::check(a == b, "the paths cover a pixel differently",
                        "(" + std::to_string(x) + ", " + std::to_string(y) + ")");
        }
    if (inside && tiles && !excused)
        fuzz::check(rs.fragments_shaded == std::uint64_t(target.scissor_area()), "fan fragments != pixels");
    return 0;
}
