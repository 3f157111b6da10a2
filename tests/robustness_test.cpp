// Robustness: every row of the README's "Bad input" table that the other
// tests do not already cover, on the reference and on the fast path, and a
// regression test for every problem the fuzzers (tests/fuzz) found.
//
// Already covered elsewhere, on every path: NaN and infinite mesh positions
// and clip coordinates (pipeline_test), every w <= 0 and mixed-sign w
// (clip_test), zero area (pipeline_test, raster_test), coordinates up to 1e38
// against an exact oracle (clip_test), framebuffer and viewport sizes,
// indices, lights and materials (pipeline_test), the clipper's vertex bound
// on the reference (clip_test).
//
// Clip-space vertices reach draw() on both paths as the mesh of positions
// (1, 0, 0), (0, 1, 0), (0, 0, 1) under the projection matrix whose columns
// are the vertices (the vertex stage's exact products give them bit for
// bit), as in clip_test; a coordinate that overflows to infinity comes from
// positions 2^100 e_k under the columns divided by 2^100.

#include <doctest/doctest.h>

#include "support/images.hpp"
#include "support/random.hpp"
#include "support/stats.hpp"

#include <scanrast/io/raw.hpp>
#include <scanrast/scanrast.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace {

using test_support::partition_holds;

using scanrast::ClipVertex;
using scanrast::CullMode;
using scanrast::Framebuffer;
using scanrast::Mesh;
using scanrast::Options;
using scanrast::Path;
using scanrast::Pipeline;
using scanrast::Rgba8;
using scanrast::Stats;
using scanrast::Viewport;

constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();
constexpr float inf_f = std::numeric_limits<float>::infinity();
constexpr float max_f = std::numeric_limits<float>::max();
constexpr float denorm_f = std::numeric_limits<float>::denorm_min();

using test_support::Rng;
using test_support::same_pixels;

ClipVertex cv(float x, float y, float z, float w, glm::vec4 colour = glm::vec4(1.0f)) {
    ClipVertex v;
    v.position = {x, y, z, w};
    v.colour = colour;
    return v;
}

std::string describe(const std::vector<ClipVertex>& vs) {
    std::ostringstream s;
    s.precision(9);
    for (const ClipVertex& v : vs)
        s << "(" << v.position.x << ", " << v.position.y << ", " << v.position.z << ", " << v.position.w << ") ";
    return s.str();
}

// The ways a clip-space triangle list is drawn: draw_triangles (the
// reference stages), draw() on the reference path, draw() on the fast path.
enum class Via { draw_triangles, draw_reference, draw_fast };
constexpr Via vias[] = {Via::draw_triangles, Via::draw_reference, Via::draw_fast};
constexpr Path paths[] = {Path::reference, Path::fast};
std::string via_name(Via v) {
    return v == Via::draw_triangles   ? "draw_triangles"
           : v == Via::draw_reference ? "draw, reference path"
                                      : "draw, fast path";
}
std::string path_name(Path p) { return p == Path::reference ? "reference path" : "fast path"; }

// A framebuffer and the viewport drawn into; the pixels outside the
// viewport are a canary that no draw may change.
struct Frame {
    int width = 20, height = 16;
    Viewport viewport{2, 2, 16, 12};
    bool in_viewport(int x, int y) const {
        return x >= viewport.x && x < viewport.x + viewport.width && y >= viewport.y &&
               y < viewport.y + viewport.height && x >= 0 && y >= 0 && x < width && y < height;
    }
    // The NDC position of pixel centre (x, y).
    glm::dvec2 ndc(int x, int y) const {
        return {2.0 * (x + 0.5 - viewport.x) / viewport.width - 1.0,
                2.0 * (y + 0.5 - viewport.y) / viewport.height - 1.0};
    }
};

const glm::vec4 clear_colour{0.1f, 0.2f, 0.3f, 0.4f};  // alpha 0.4: no draw writes it
constexpr float clear_depth = 0.75f;

// What one draw of a triangle list did: fragments per pixel (each triangle
// drawn into a framebuffer of its own, without depth test, so that a pixel
// covered twice by one triangle shows as more fragments than pixels).
struct Drawn {
    std::vector<int> count;  // per pixel, y * width + x: how many triangles cover it
    Stats stats;
    int width = 0;
    int canary_changed = 0;  // pixels outside the viewport that changed
    int bad_depth = 0;       // depths outside [0, 1] (NaN included)
    int overlapping = 0;     // triangles whose fragments outnumber the pixels they changed
    int at(int x, int y) const { return count[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    int total() const {
        int n = 0;
        for (int c : count) n += c;
        return n;
    }
};

Stats draw_one(Framebuffer& fb, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const Options& o,
               Via via) {
    if (via == Via::draw_triangles) {
        const std::vector<ClipVertex> t = {a, b, c};
        return scanrast::draw_triangles(fb, std::span<const ClipVertex>(t), o);
    }
    Mesh m;
    m.positions = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.colours = {glm::vec3(a.colour), glm::vec3(b.colour), glm::vec3(c.colour)};
    m.indices = {0, 1, 2};
    Pipeline p;
    p.lighting = false;
    p.options = o;
    p.options.path = via == Via::draw_fast ? Path::fast : Path::reference;
    p.projection = glm::mat4(a.position, b.position, c.position, glm::vec4(0.0f));
    return scanrast::draw(fb, m, p);
}

Drawn draw_list(const Frame& fr, const std::vector<ClipVertex>& tris, Options o, Via via) {
    Drawn d;
    d.width = fr.width;
    d.count.assign(std::size_t(fr.width) * std::size_t(fr.height), 0);
    o.viewport = fr.viewport;
    o.depth_test = false;
    Framebuffer clear(fr.width, fr.height);
    clear.clear(clear_colour, clear_depth);
    for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
        Framebuffer fb = clear;
        const Stats s = draw_one(fb, tris[t], tris[t + 1], tris[t + 2], o, via);
        d.stats += s;
        std::uint64_t changed = 0;
        for (int y = 0; y < fr.height; ++y)
            for (int x = 0; x < fr.width; ++x) {
                const float z = fb.depth(x, y);
                d.bad_depth += !(z >= 0.0f && z <= 1.0f);
                if (fb.colour(x, y) == clear.colour(x, y)) continue;
                ++changed;
                if (!fr.in_viewport(x, y))
                    ++d.canary_changed;
                else
                    ++d.count[std::size_t(y) * std::size_t(fr.width) + std::size_t(x)];
            }
        if (s.fragments_shaded != changed) ++d.overlapping;
    }
    return d;
}

// The checks every draw must pass, whatever its input.
void check_sound(const Drawn& d) {
    CHECK(d.canary_changed == 0);
    CHECK(d.bad_depth == 0);
    CHECK(d.overlapping == 0);
    CHECK(partition_holds(d.stats));
}

Options no_cull() {
    Options o;
    o.cull = CullMode::none;
    return o;
}

// Draws each case alone on every path: nothing may be drawn; `expect`
// names the Stats counter that must hold the triangle.
enum class Counted { dropped, outside, degenerate, outside_or_degenerate };
void check_nothing_drawn(const std::vector<std::pair<std::string, std::vector<ClipVertex>>>& cases, Counted expect,
                         const Frame& fr = Frame{}) {
    for (const Via via : vias) {
        for (const auto& c : cases) {
            INFO(via_name(via) << ": " << c.first << ": " << describe(c.second));
            const Drawn d = draw_list(fr, c.second, no_cull(), via);
            check_sound(d);
            CHECK(d.total() == 0);
            CHECK(d.stats.fragments_shaded == 0);
            CHECK(d.stats.triangles_in == c.second.size() / 3);
            CHECK(d.stats.rasterized == 0);
            const std::uint64_t n = c.second.size() / 3;
            switch (expect) {
                case Counted::dropped: CHECK(d.stats.dropped_non_finite == n); break;
                case Counted::outside: CHECK(d.stats.outside == n); break;
                case Counted::degenerate: CHECK(d.stats.degenerate == n); break;
                case Counted::outside_or_degenerate: CHECK(d.stats.outside + d.stats.degenerate == n); break;
            }
        }
    }
}

// Positions 2^100 e_k under the columns v_k / 2^100: the clip-space vertices
// v_k, where a component given as +-2^130 (beyond float) overflows to
// +-infinity in the vertex stage's final rounding. Drawn through draw().
constexpr double two_100 = 0x1p100;
Stats draw_overflowing(Framebuffer& fb, const std::array<glm::dvec4, 3>& v, Path path) {
    Mesh m;
    m.positions = {{float(two_100), 0, 0}, {0, float(two_100), 0}, {0, 0, float(two_100)}};
    m.colours.assign(3, glm::vec3(1.0f));
    m.indices = {0, 1, 2};
    Pipeline p;
    p.lighting = false;
    p.options = no_cull();
    p.options.path = path;
    p.projection =
        glm::mat4(glm::vec4(v[0] / two_100), glm::vec4(v[1] / two_100), glm::vec4(v[2] / two_100), glm::vec4(0.0f));
    return scanrast::draw(fb, m, p);
}

bool all_depths_in_range(const Framebuffer& fb) {
    for (const float z : fb.depth_values())
        if (!(z >= 0.0f && z <= 1.0f)) return false;
    return true;
}

// A grid of n x n quads over [-1.2, 1.2]^2 at eye depth -2, lit (normal +z).
Mesh grid_mesh(int n) {
    Mesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            m.positions.push_back({-1.2f + 2.4f * float(i) / float(n), -1.2f + 2.4f * float(j) / float(n), -2.0f});
            m.normals.push_back({0, 0, 1});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const auto a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n) + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    return m;
}

Pipeline lit_pipeline(Path path) {
    Pipeline p;
    p.options.path = path;
    p.projection = glm::perspective(glm::radians(60.0f), 1.0f, 0.5f, 10.0f);
    p.lights = {scanrast::directional_light({0.3f, 0.2f, 1.0f}, glm::vec3(0.9f)),
                scanrast::point_light({1, 2, 1}, glm::vec3(0.5f), {1.0f, 0.1f, 0.01f})};
    p.material = scanrast::materials::brass;
    return p;
}

}  // namespace

// ---------------------------------------------------------------------------
// NaN or Inf in a vertex position, or in w: that triangle dropped and counted
// ---------------------------------------------------------------------------

TEST_CASE("robustness: a clip coordinate that overflows to +-inf drops the triangle on both paths") {
    // Every component of every vertex in turn, w included, overflowing in the
    // vertex stage's final rounding to float (positions and matrix finite).
    const std::array<glm::dvec4, 3> good = {glm::dvec4(-0.5, -0.5, 0.1, 1), glm::dvec4(0.5, -0.5, 0.2, 1),
                                            glm::dvec4(0.0, 0.5, 0.3, 1)};
    for (const Path path : paths) {
        Framebuffer reference(16, 16);
        reference.clear(clear_colour, clear_depth);
        const Framebuffer before = reference;
        REQUIRE(draw_overflowing(reference, good, path).fragments_shaded > 20);  // the trick draws
        for (int vertex = 0; vertex < 3; ++vertex)
            for (int component = 0; component < 4; ++component)
                for (const double big : {0x1p130, -0x1p130}) {
                    INFO(path_name(path) << ": vertex " << vertex << ", component " << component << " = " << big);
                    std::array<glm::dvec4, 3> v = good;
                    v[std::size_t(vertex)][component] = big;
                    Framebuffer fb = before;
                    const Stats s = draw_overflowing(fb, v, path);
                    CHECK(s.triangles_in == 1);
                    CHECK(s.dropped_non_finite == 1);
                    CHECK(s.fragments_shaded == 0);
                    CHECK(same_pixels(fb, before));
                }
    }
}

TEST_CASE("robustness: non-finite vertices in every SIMD lane drop exactly their triangles, on both paths") {
    // A 12 x 12 grid (169 vertices: batches of 16, 8, 4 lanes and a remainder)
    // with NaN and infinite positions at the first and last lanes of batches.
    const Mesh clean = grid_mesh(12);
    const std::vector<std::uint32_t> bad_vertices = {0, 7, 8, 15, 16, 31, 33, 100, 168};
    Mesh broken = clean;
    for (std::size_t k = 0; k < bad_vertices.size(); ++k) {
        const float bad = std::array{nan_f, inf_f, -inf_f}[k % 3];
        broken.positions[bad_vertices[k]][int(k % 3)] = bad;
    }
    // The same mesh without the triangles that touch a bad vertex.
    Mesh kept = clean;
    kept.indices.clear();
    std::uint64_t dropped = 0;
    for (std::size_t t = 0; t < clean.indices.size(); t += 3) {
        bool touches = false;
        for (std::size_t k = 0; k < 3; ++k)
            touches = touches || std::count(bad_vertices.begin(), bad_vertices.end(), clean.indices[t + k]) > 0;
        if (touches)
            ++dropped;
        else
            kept.indices.insert(kept.indices.end(), clean.indices.begin() + std::ptrdiff_t(t),
                                clean.indices.begin() + std::ptrdiff_t(t + 3));
    }
    REQUIRE(dropped > 20);
    for (const Path path : paths)
        for (const scanrast::Shading shading : {scanrast::Shading::gouraud, scanrast::Shading::flat}) {
            INFO(path_name(path) << ", shading " << int(shading));
            Pipeline p = lit_pipeline(path);
            p.options.shading = shading;
            Framebuffer a(40, 40), b(40, 40);
            a.clear(clear_colour, 1.0f);
            b.clear(clear_colour, 1.0f);
            const Stats s = scanrast::draw(a, broken, p);
            const Stats k = scanrast::draw(b, kept, p);
            CHECK(s.triangles_in == clean.triangle_count());
            CHECK(s.dropped_non_finite == dropped);
            CHECK(s.rasterized == k.rasterized);
            CHECK(s.fragments_shaded == k.fragments_shaded);
            CHECK(k.fragments_shaded > 200);
            CHECK(partition_holds(s));
            CHECK(same_pixels(a, b));
            CHECK(all_depths_in_range(a));
        }
}

// ---------------------------------------------------------------------------
// Every w = 0, or every w < 0: nothing drawn
// ---------------------------------------------------------------------------

TEST_CASE("robustness: w = -0, w below the smallest normal float, w = -FLT_MAX: nothing drawn on both paths") {
    // The clip volume's w plane is w >= 1.17549435e-38 (clip.hpp): a w
    // between 0 and that counts as w <= 0, however the point projects.
    check_nothing_drawn(
        {
            {"every w = -0", {cv(-0.5f, -0.5f, 0, -0.0f), cv(0.5f, -0.5f, 0, -0.0f), cv(0, 0.5f, 0, -0.0f)}},
            {"every w subnormal",
             {cv(-1e-39f, -1e-39f, 0, 1e-39f), cv(1e-39f, -1e-39f, 0, 1e-39f), cv(0, 1e-39f, 0, denorm_f)}},
            {"every w -FLT_MAX",
             {cv(-max_f, -max_f, 0, -max_f), cv(max_f, -max_f, 0, -max_f), cv(0, max_f, 0, -max_f)}},
            {"every w = 0, coordinates FLT_MAX",
             {cv(-max_f, -max_f, max_f, 0), cv(max_f, -max_f, -max_f, 0), cv(0, max_f, 0, 0)}},
            {"w < 0 by one subnormal", {cv(0, 0, 0, -denorm_f), cv(1, 0, 0, -denorm_f), cv(0, 1, 0, -denorm_f)}},
        },
        Counted::outside);
}

// ---------------------------------------------------------------------------
// Zero area after snapping, collinear or repeated vertices: no pixels
// ---------------------------------------------------------------------------

TEST_CASE("robustness: collinear and repeated vertices at any scale, and across the clip planes, draw no pixels") {
    check_nothing_drawn(
        {
            // Through the screen, far beyond the guard band: clipped to a segment.
            {"collinear, 1e30 apart", {cv(-1e30f, -1e30f, 0, 1), cv(0, 0, 0, 1), cv(1e30f, 1e30f, 0, 1)}},
            {"collinear, FLT_MAX apart", {cv(-max_f, 0.25f, 0, 1), cv(0.5f, 0.25f, 0, 1), cv(max_f, 0.25f, 0, 1)}},
            // (x, y, w) of the third is a combination of the others': one line
            // through the eye, on the screen, with w of both signs.
            {"projectively collinear, mixed-sign w",
             {cv(0.5f, 0.25f, 0, 1), cv(-0.25f, 0.5f, 0, -2), cv(0, 1.25f, 0, -3)}},
            {"repeated vertex, the other behind the eye",
             {cv(0.2f, 0.3f, 0, 1), cv(0.2f, 0.3f, 0, 1), cv(0.5f, 0.1f, 0, -1)}},
            {"repeated vertex, the other at 1e38",
             {cv(0.2f, 0.3f, 0, 1), cv(1e38f, -1e38f, 0, 1), cv(0.2f, 0.3f, 0, 1)}},
            {"all three at one point, w = 1e-30", {cv(0, 0, 0, 1e-30f), cv(0, 0, 0, 1e-30f), cv(0, 0, 0, 1e-30f)}},
        },
        Counted::outside_or_degenerate);
}

// ---------------------------------------------------------------------------
// A sliver that misses every pixel centre: no pixels
// ---------------------------------------------------------------------------

TEST_CASE("robustness: slivers between pixel centres draw nothing on both paths") {
    // On a 32 x 32 viewport at the origin, window x is 16 (ndc + 1) and every
    // NDC value below is exact; pixel centres are at window x + 0.5.
    Frame fr;
    fr.width = fr.height = 32;
    fr.viewport = {0, 0, 32, 32};
    const auto at = [](double wx, double wy, double w = 1.0) {
        return cv(float((wx / 16.0 - 1.0) * w), float((wy / 16.0 - 1.0) * w), 0, float(w));
    };
    const std::vector<std::pair<std::string, std::vector<ClipVertex>>> slivers = {
        // Between centre rows 10.5 and 11.5.
        {"between rows", {at(0, 10.6), at(32, 10.7), at(16, 11.4)}},
        {"between columns", {at(4.6, 0), at(5.4, 30), at(4.7, 31)}},
        {"between the diagonals y = x and y = x - 1", {at(0.6, 0.4), at(30.6, 30.4), at(30.6, 29.7)}},
        // A sliver whose top edge runs through a row of centres (a top edge
        // owns none of them).
        {"top edge through centres", {at(1.5, 12.1), at(9.5, 12.5), at(1.5, 12.5)}},
        // Long slivers through the guard band (clipped), with various w.
        {"between rows, 1e5 pixels long", {at(-1e5, 10.6), at(1e5, 10.7, 2.0), at(1e5, 11.4, 0.5)}},
        {"between columns, 1e7 pixels long", {at(4.6, -1e7, 3.0), at(5.4, 1e7), at(4.55, 1e7, 0.25)}},
        {"between rows, crossing the near plane",
         {cv(-1, 10.6f / 16 - 1, -3, 1), cv(1, 10.7f / 16 - 1, 0, 1), cv(1, 11.4f / 16 - 1, 0.5f, 1)}},
    };
    for (const Via via : vias) {
        for (const auto& c : slivers) {
            INFO(via_name(via) << ": " << c.first << ": " << describe(c.second));
            const Drawn d = draw_list(fr, c.second, no_cull(), via);
            check_sound(d);
            CHECK(d.total() == 0);
            CHECK(d.stats.fragments_shaded == 0);
            CHECK(d.stats.degenerate + d.stats.rasterized == 1);  // area > 0 after snapping, or not
        }
    }
}

// ---------------------------------------------------------------------------
// Coordinates from 1e5 up to 1e38 (and FLT_MAX): the analytic pixels
// ---------------------------------------------------------------------------

TEST_CASE("robustness: half planes with vertices at +-FLT_MAX cover exactly their half of the screen") {
    // The triangle (-M, -M), (M, -M), (M, M) with M = FLT_MAX covers the
    // NDC half plane y < x (and its diagonal edge is a left edge of a
    // counter-clockwise triangle, so it owns the centres on it: x >= y);
    // the other half with y > x, mirrored: px < py.
    Frame fr;
    fr.width = fr.height = 24;
    fr.viewport = {0, 0, 24, 24};
    const float m = max_f;
    const std::vector<ClipVertex> lower = {cv(-m, -m, 0, 1), cv(m, -m, 0, 1), cv(m, m, 0, 1)};
    const std::vector<ClipVertex> upper = {cv(-m, -m, 0, 1), cv(m, m, 0, 1), cv(-m, m, 0, 1)};
    for (const Via via : vias) {
        INFO(via_name(via));
        const Drawn a = draw_list(fr, lower, no_cull(), via), b = draw_list(fr, upper, no_cull(), via);
        check_sound(a);
        check_sound(b);
        int wrong = 0;
        for (int y = 0; y < fr.height; ++y)
            for (int x = 0; x < fr.width; ++x) wrong += a.at(x, y) != (x >= y ? 1 : 0) || b.at(x, y) != (x < y ? 1 : 0);
        CHECK(wrong == 0);
    }
}

TEST_CASE("robustness: two vertices at infinity (w = +-0) and one at w = 1e38 cover their analytic region once") {
    // Found by fuzz_raw_pipeline. B = (0, 0, 0, 1e38) is the NDC origin;
    // A = (-1e-20, -1e8, 0, 0) and C = (1e38, 1e38, 1e38, 0) are points at
    // infinity in the directions (0, -1) and (1, 1). The triangle's points
    // a A + b B + c C with b > 0 have NDC x = c / b - 1e-58 a / b and
    // y = c / b - 1e-30 a / b, and z <= w is c <= b: with q = c / b in
    // [0, 1] and any a / b >= 0 they cover the strip 0 <= x <= 1, y <= x.
    // Clipping interpolated between points of very different scale along an
    // earlier clip plane and lost the small one's coordinates (the vertex
    // landed at NDC (-5042, 0)), which made the polygon non-convex: 356
    // fragments on 256 pixels.
    Frame fr;
    fr.width = fr.height = 16;
    fr.viewport = {0, 0, 16, 16};
    const std::vector<std::vector<ClipVertex>> cases = {
        {cv(-1e-20f, -1e8f, 0, 0), cv(0, 0, 0, 1e38f), cv(1e38f, 1e38f, 1e38f, 0)},
        {cv(-1e-20f, -1e8f, 0, -0.0f), cv(0, 0, 0, 1e38f), cv(1e38f, 1e38f, 1e38f, 0)},
        // The fuzzer's own input, on its 13 x 10 viewport at (2, 2) of 17 x 14 pixels.
        {cv(-4.06584515e-21f, -107376112.0f, 8.68805048e-44f, -0.0f),
         cv(-9.69223964e-19f, 9.69228927e-19f, 1.84367438e-40f, 9.99984452e+37f),
         cv(9.99999968e+37f, 9.99984452e+37f, 9.99999968e+37f, 0.0f)},
    };
    for (const Via via : vias) {
        for (std::size_t i = 0; i < cases.size(); ++i) {
            Frame f = fr;
            if (i == 2) f = Frame{17, 14, {2, 2, 13, 10}};
            INFO(via_name(via) << ", case " << i << ": " << describe(cases[i]));
            const Drawn d = draw_list(f, cases[i], no_cull(), via);
            check_sound(d);
            int wrong = 0, expected = 0;
            for (int y = 0; y < f.height; ++y)
                for (int x = 0; x < f.width; ++x) {
                    if (!f.in_viewport(x, y)) continue;
                    const glm::dvec2 p = f.ndc(x, y);
                    // On the edges y = x and x = 0: the fill rule and rounding decide.
                    if (std::abs(p.y - p.x) < 1e-6 || std::abs(p.x) < 1e-6) continue;
                    const bool inside = p.x > 0.0 && p.x < 1.0 && p.y < p.x;
                    expected += inside;
                    wrong += d.at(x, y) != (inside ? 1 : 0);
                }
            CHECK(expected > 20);
            CHECK(wrong == 0);
        }
    }
}

// ---------------------------------------------------------------------------
// A single triangle never covers a pixel twice
// ---------------------------------------------------------------------------

TEST_CASE("robustness: a thin triangle crossing the near and far planes covers each pixel at most once") {
    // Found by fuzz_nice_fan. The triangle is a sliver along the diagonal of
    // its viewport with one vertex beyond the far plane and two in front of
    // the near plane; clipped, it is a thin quadrilateral, which snapping to
    // 1/256 pixel made non-convex: the fan of two pieces drawn from it
    // overlaps, and pixel (3, 5) was covered twice. Pieces of a clipped
    // polygon whose snapped winding is the reverse of the polygon's are
    // artefacts of rounding and must not cover pixels.
    const Frame fr{10, 17, {2, 2, 6, 13}};
    const std::vector<ClipVertex> t = {cv(3.1802938f, 3.39231634f, 6, 2),
                                       cv(-2.27861619f, -2.27833796f, -3.79307914f, 1.34205496f),
                                       cv(-2.01718354f, -2.01718354f, -2.08806753f, 1.18807685f)};
    for (const Via via : vias) {
        INFO(via_name(via) << ": " << describe(t));
        const Drawn d = draw_list(fr, t, no_cull(), via);
        check_sound(d);
        int twice = 0;
        for (int c : d.count) twice += c > 1;
        CHECK(twice == 0);
    }
}

TEST_CASE("robustness: a fan whose clipped sliver snapping folds over its tip covers each pixel at most once") {
    // Found by fuzz_nice_fan: a fan around a centre at z / w = 1.0004 (beyond
    // the far plane). Clipped by the far plane, triangle 5 is a sliver quad
    // whose two vertices at the tip, two 1/256 pixel steps apart, crossed over
    // when snapped: no fan of its four vertices has pieces of one winding,
    // and the piece drawn from vertex 0 reached over the shared edge into
    // triangle 6, covering pixel (3, 9) twice. Such a polygon is drawn by its
    // winding number instead.
    const Frame fr{6, 22, {2, 2, 2, 18}};
    const ClipVertex c = cv(1.38377702f, -0.582032323f, 1.30354965f, 1.30307245f);
    const std::vector<ClipVertex> ring = {cv(-0.103655346f, -0.103655346f, -0.153592557f, 0.0615785271f),
                                          cv(1.76642609f, -1.76642609f, -2.47081232f, 1.04938066f),
                                          cv(2.10099316f, 2.03508067f, -0.789562821f, 1.24813688f),
                                          cv(0.287780106f, 0.287780106f, 0.213754714f, 0.170961514f),
                                          cv(-0.595493317f, 0.595493317f, -0.82194221f, 0.353764683f),
                                          cv(-2.23382378f, 1.60583353f, 0.622974277f, 1.32704759f),
                                          cv(-0.869215846f, 0.475458503f, 0.127385929f, 0.516375005f),
                                          cv(-1.9998939f, -1.98988461f, 3.56423044f, 1.18807685f)};
    std::vector<ClipVertex> fan;
    for (std::size_t i = 0; i < ring.size(); ++i) fan.insert(fan.end(), {c, ring[i], ring[(i + 1) % ring.size()]});
    for (const Via via : vias) {
        INFO(via_name(via));
        const Drawn d = draw_list(fr, fan, no_cull(), via);
        check_sound(d);
        int twice = 0, once = 0;
        for (int k : d.count) twice += k > 1, once += k == 1;
        CHECK(twice == 0);
        CHECK(once > 10);
    }
}

TEST_CASE("robustness: a clipped sliver that snapping turned round is not drawn over its neighbour") {
    // Found by fuzz_nice_fan: in a fan, triangle 7 (c, r7, r0) projects to
    // a sliver along the diagonal less than 1/4 of a 1/256 pixel step wide;
    // clipped by the near and far planes and snapped, its polygon turned
    // clockwise and lay over triangle 0, covering pixel (2, 6) twice. A
    // clipped polygon whose snapped winding is not its projection's
    // (projected_winding) covers only what rounding gave it: degenerate.
    const Frame fr{6, 22, {2, 2, 2, 18}};
    const ClipVertex c = cv(3.36324024f, 3.36324024f, -5.95330763f, 2.0f);
    const std::vector<ClipVertex> ring = {cv(-0.46959427f, -0.46959427f, 0.836915553f, 0.278971851f),
                                          cv(3.36660695f, -3.36660695f, 6.0f, 2.0f),
                                          cv(1.60530412f, 1.60530412f, 2.86098886f, 0.953662932f),
                                          cv(-3.36660695f, 3.36660695f, -2.5905242f, 2.0f),
                                          cv(-0.0016833035f, 0.000797473243f, -0.003f, 0.001f),
                                          cv(-0.0016833035f, 0.000340893632f, -0.003f, 0.001f),
                                          cv(-0.0016833035f, -0.00109336642f, -0.003f, 0.001f),
                                          cv(-0.0016833035f, -0.00168309803f, -0.003f, 0.001f)};
    std::vector<ClipVertex> fan;
    for (std::size_t i = 0; i < ring.size(); ++i) fan.insert(fan.end(), {c, ring[i], ring[(i + 1) % ring.size()]});
    CHECK(scanrast::projected_winding(fan[21].position, fan[22].position, fan[23].position) == 1);
    for (const Via via : vias) {
        INFO(via_name(via));
        const Drawn d = draw_list(fr, fan, no_cull(), via);
        check_sound(d);
        int twice = 0, once = 0;
        for (int k : d.count) twice += k > 1, once += k == 1;
        CHECK(twice == 0);
        CHECK(once >= 8);
    }
}

TEST_CASE("robustness: random thin triangles through the clip planes never cover a pixel twice") {
    // Thin triangles along random lines through the viewport: one vertex
    // near the screen, two spread up to 1e5 NDC along the line (beyond the
    // guard band), all within a pixel of it, z / w in [-2, 2] (so the near
    // and far planes cut them), w from 0.01 to 100.
    const std::uint64_t seed = 0x5eed0a01;
    Rng rng(seed);
    const Frame fr{12, 12, {1, 1, 10, 10}};
    int overlapping[3] = {0, 0, 0}, drawn = 0;
    for (int i = 0; i < 400; ++i) {
        const glm::dvec2 o(rng.uniform(-1, 1), rng.uniform(-1, 1));
        const double angle = rng.uniform(0, 6.283185307179586);
        const glm::dvec2 dir(std::cos(angle), std::sin(angle)), nrm(-dir.y, dir.x);
        const double spread = std::pow(10.0, rng.uniform(0, 5));
        std::vector<ClipVertex> t;
        for (int k = 0; k < 3; ++k) {
            // Off the line by up to a pixel (0.2 NDC); z / w within [-2, 2].
            const double s = k == 0 ? rng.uniform(-1, 1) : rng.uniform(-spread, spread);
            const double off = rng.uniform(-0.2, 0.2);
            const double w = std::pow(10.0, rng.uniform(-2, 2)), z = rng.uniform(-2, 2);
            const glm::dvec2 p = o + s * dir + off * nrm;
            t.push_back(cv(float(p.x * w), float(p.y * w), float(z * w), float(w)));
        }
        for (int v = 0; v < 3; ++v) {
            const Drawn d = draw_list(fr, t, no_cull(), vias[v]);
            CAPTURE(i);
            CAPTURE(describe(t));
            CHECK(d.canary_changed == 0);
            CHECK(partition_holds(d.stats));
            overlapping[v] += d.overlapping;
            if (v == 0) drawn += d.stats.fragments_shaded > 0;
        }
    }
    INFO("seed " << seed);
    CHECK(drawn > 20);
    CHECK(overlapping[0] == 0);
    CHECK(overlapping[1] == 0);
    CHECK(overlapping[2] == 0);
}

// ---------------------------------------------------------------------------
// Viewport or framebuffer of the documented maximum size
// ---------------------------------------------------------------------------

TEST_CASE("robustness: framebuffers of the largest width or height are covered exactly on both paths") {
    const int m = scanrast::max_framebuffer_size;
    const Mesh screen = scanrast::quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    for (const Path path : paths)
        for (const std::array<int, 2> size : {std::array{m, 1}, std::array{1, m}, std::array{m, 2}}) {
            INFO(path_name(path) << ", " << size[0] << " x " << size[1]);
            Pipeline p;
            p.lighting = false;
            p.options.path = path;
            Framebuffer fb(size[0], size[1]);
            fb.clear(clear_colour, 1.0f);
            const Stats s = scanrast::draw(fb, screen, p);
            CHECK(s.fragments_shaded == std::uint64_t(size[0]) * std::uint64_t(size[1]));
            CHECK(std::count(fb.depth_values().begin(), fb.depth_values().end(), 0.5f) == size[0] * size[1]);
        }
}

// ---------------------------------------------------------------------------
// Meshes: empty ones, and index errors before any work
// ---------------------------------------------------------------------------

TEST_CASE("robustness: empty meshes draw nothing and throw nothing, on both paths") {
    for (const Path path : paths) {
        INFO(path_name(path));
        Framebuffer fb(8, 8);
        fb.clear(clear_colour, clear_depth);
        const Framebuffer before = fb;
        Mesh empty;
        Pipeline unlit = lit_pipeline(path);
        unlit.lighting = false;
        Stats s;
        CHECK_NOTHROW(s = scanrast::draw(fb, empty, unlit));
        CHECK(s.triangles_in == 0);
        CHECK_NOTHROW(s = scanrast::draw(fb, empty, lit_pipeline(path)));  // no normals needed for no vertices
        CHECK(s.triangles_in == 0);
        Mesh no_indices = grid_mesh(3);
        no_indices.indices.clear();
        CHECK_NOTHROW(s = scanrast::draw(fb, no_indices, lit_pipeline(path)));
        CHECK(s.triangles_in == 0);
        CHECK(same_pixels(fb, before));
        // No vertices, but an index: out of range.
        empty.indices = {0, 0, 0};
        CHECK_THROWS_AS(scanrast::draw(fb, empty, unlit), scanrast::error);
        CHECK(same_pixels(fb, before));
    }
}

// ---------------------------------------------------------------------------
// NaN normal, zero-length normal: a defined colour, no NaN in the buffer
// ---------------------------------------------------------------------------

TEST_CASE("robustness: NaN, infinite and zero normals are lit by emission and ambient only, on both paths") {
    // A quad facing the eye, every normal bad: the colour of every pixel is
    // emission + global ambient x ka + ka Ia (a directional light: no
    // attenuation or spot factor, so both models give the same ambient).
    scanrast::Material mat;
    mat.ambient = {0.4f, 0.3f, 0.2f};
    mat.diffuse = {0.9f, 0.9f, 0.9f};
    mat.specular = {0.8f, 0.8f, 0.8f};
    mat.emission = {0.05f, 0.1f, 0.0f};
    mat.shininess = 20.0f;
    scanrast::Light light = scanrast::directional_light({0, 0, 1}, glm::vec3(1.0f));
    light.ambient = {0.5f, 0.25f, 1.0f};
    const glm::vec3 global(0.2f, 0.2f, 0.2f);
    const glm::vec3 want = mat.emission + global * mat.ambient + mat.ambient * light.ambient;
    const Rgba8 expected = scanrast::to_rgba8(glm::vec4(want, 1.0f));
    const std::vector<std::pair<std::string, glm::vec3>> normals = {
        {"NaN", {nan_f, 0, 1}},   {"all NaN", glm::vec3(nan_f)}, {"+inf", {0, 0, inf_f}},
        {"-inf", {-inf_f, 0, 0}}, {"zero", {0, 0, 0}},           {"-0", {-0.0f, -0.0f, -0.0f}},
    };
    for (const Path path : paths)
        for (const scanrast::Shading shading :
             {scanrast::Shading::gouraud, scanrast::Shading::flat, scanrast::Shading::phong})
            for (const scanrast::LightingModel model :
                 {scanrast::LightingModel::opengl, scanrast::LightingModel::phong})
                for (const auto& n : normals) {
                    INFO(path_name(path) << ", shading " << int(shading) << ", model " << int(model) << ", normal "
                                         << n.first);
                    Mesh m = scanrast::quad({-3, -3, -2}, {3, -3, -2}, {3, 3, -2}, {-3, 3, -2});
                    m.normals.assign(4, n.second);
                    Pipeline p;
                    p.projection = glm::perspective(glm::radians(90.0f), 1.0f, 0.5f, 10.0f);
                    p.lights = {light};
                    p.material = mat;
                    p.global_ambient = global;
                    p.lighting_model = model;
                    p.options.path = path;
                    p.options.shading = shading;
                    Framebuffer fb(12, 12);
                    fb.clear(clear_colour, 1.0f);
                    const Stats s = scanrast::draw(fb, m, p);
                    CHECK(s.fragments_passed == 144u);
                    int wrong = 0;
                    for (const Rgba8 c : fb.colour_pixels())
                        wrong += std::abs(c.r - expected.r) > 1 || std::abs(c.g - expected.g) > 1 ||
                                 std::abs(c.b - expected.b) > 1 || c.a != 255;
                    CHECK(wrong == 0);
                    CHECK(all_depths_in_range(fb));
                }
}

TEST_CASE("robustness: a singular model matrix (no normal matrix) gives the ambient colour; tiny normals are lit") {
    scanrast::Material mat;
    mat.ambient = {0.5f, 0.5f, 0.5f};
    mat.diffuse = {0.7f, 0.7f, 0.7f};
    const scanrast::Light light = scanrast::directional_light({0, 0, 1}, glm::vec3(1.0f));
    for (const Path path : paths) {
        INFO(path_name(path));
        Pipeline p;
        p.projection = glm::perspective(glm::radians(90.0f), 1.0f, 0.5f, 10.0f);
        p.lights = {light};
        p.material = mat;
        p.options.path = path;
        // Flattened along z: the quad is still at eye z = -2, the normal matrix is not finite.
        p.view = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -2));
        p.model = glm::scale(glm::mat4(1.0f), glm::vec3(1, 1, 0));
        Mesh m = scanrast::quad({-3, -3, 5}, {3, -3, 5}, {3, 3, 5}, {-3, 3, 5});
        Framebuffer fb(12, 12);
        const Stats s = scanrast::draw(fb, m, p);
        CHECK(s.fragments_passed == 144u);
        const Rgba8 ambient = scanrast::to_rgba8(glm::vec4(0.2f * 0.5f, 0.2f * 0.5f, 0.2f * 0.5f, 1.0f));
        int wrong = 0;
        for (const Rgba8 c : fb.colour_pixels()) wrong += std::abs(c.r - ambient.r) > 1 || c.a != 255;
        CHECK(wrong == 0);
        CHECK(all_depths_in_range(fb));

        // Subnormal normals have a direction: lit as the unit normal is.
        Pipeline q = p;
        q.view = glm::mat4(1.0f);
        q.model = glm::mat4(1.0f);
        Mesh tiny = scanrast::quad({-3, -3, -2}, {3, -3, -2}, {3, 3, -2}, {-3, 3, -2});
        Mesh unit = tiny;
        tiny.normals.assign(4, glm::vec3(0, 0, denorm_f));
        Framebuffer a(12, 12), b(12, 12);
        scanrast::draw(a, tiny, q);
        scanrast::draw(b, unit, q);
        CHECK(same_pixels(a, b));
        CHECK(a.colour(6, 6).r > ambient.r + 100);
    }
}

// ---------------------------------------------------------------------------
// Light and material values: NaN and infinity are refused (pipeline_test);
// huge finite ones must give the same colours on both paths
// ---------------------------------------------------------------------------

TEST_CASE("robustness: huge finite light and material values: no NaN, the fast path agrees with the reference") {
    // kd Id = 3e38 x 3e38 overflows to infinity. Where l.n <= 0 the
    // reference adds no diffuse term (the vertex keeps its ambient colour);
    // the fast path multiplied infinity by max(l.n, 0) = 0, and the NaN
    // made the colour 0 (black) on the back-lit vertices.
    Mesh m = scanrast::quad({-3, -3, -2}, {3, -3, -2}, {3, 3, -2}, {-3, 3, -2});
    m.normals = {{0, 0, 1}, {0, 0, -1}, {0, 0, 1}, {0, 0, -1}};
    for (const scanrast::LightingModel model : {scanrast::LightingModel::opengl, scanrast::LightingModel::phong})
        for (const int which : {0, 1, 2}) {
            INFO("model " << int(model) << ", case " << which);
            Pipeline p;
            p.projection = glm::perspective(glm::radians(90.0f), 1.0f, 0.5f, 10.0f);
            scanrast::Light l = which == 2 ? scanrast::point_light({0, 0, 0}, glm::vec3(3e38f))
                                           : scanrast::directional_light({0, 0, 1}, glm::vec3(3e38f));
            l.ambient = glm::vec3(0.5f);
            p.lights = {l};
            p.lighting_model = model;
            p.material.ambient = glm::vec3(0.5f);
            p.material.diffuse = glm::vec3(3e38f);
            if (which == 1) {
                p.material.specular = glm::vec3(3e38f);
                p.material.shininess = 1.0f;
            }
            Framebuffer a(8, 8), b(8, 8);
            p.options.path = Path::reference;
            scanrast::draw(a, m, p);
            p.options.path = Path::fast;
            scanrast::draw(b, m, p);
            int differ = 0;
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 8; ++x) {
                    const Rgba8 u = a.colour(x, y), v = b.colour(x, y);
                    differ += std::abs(u.r - v.r) > 1 || std::abs(u.g - v.g) > 1 || std::abs(u.b - v.b) > 1;
                }
            CHECK(differ == 0);
            CHECK(all_depths_in_range(a));
            CHECK(all_depths_in_range(b));
        }
}

// ---------------------------------------------------------------------------
// A clip that produces the most vertices possible: no buffer overflow
// ---------------------------------------------------------------------------

TEST_CASE(
    "robustness: the 9-vertex clip (near, far and all four guard planes) covers the viewport once on both paths") {
    // The triangle of clip_test's max_clip_vertices case: in coordinates
    // normalised to the guard band, the near and far planes cut two corners
    // off the square and the triangle's edges three more, so its clipped
    // polygon has 9 vertices; the viewport lies deep inside.
    const Frame fr{64, 48, {0, 0, 64, 48}};
    const scanrast::ClipVolume vol = scanrast::clip_volume(0, 0, fr.width, fr.height);
    const double g = scanrast::guard_band_extent;
    const double left = 2.0 * -g / fr.width - 1.0, right = 2.0 * g / fr.width - 1.0;
    const double bottom = 2.0 * -g / fr.height - 1.0, top = 2.0 * g / fr.height - 1.0;
    const auto at = [&](double u, double v) {
        return cv(float(0.5 * (left + right) + 0.5 * (right - left) * u),
                  float(0.5 * (bottom + top) + 0.5 * (top - bottom) * v), float((u + v) / 1.5), 1.0f);
    };
    const std::vector<ClipVertex> t = {at(0.535 / 1.3, 1.55 + 0.535 / 1.3), at(-2.55 / 1.3, 1.55 - 2.55 / 1.3),
                                       at(1.0 + 0.3 * 1.3 / 0.91, -1.3 / 0.91)};
    REQUIRE(scanrast::clip_triangle(vol, t[0], t[1], t[2]).count == 9);
    for (const Via via : vias) {
        INFO(via_name(via));
        const Drawn d = draw_list(fr, t, no_cull(), via);
        check_sound(d);
        CHECK(std::count(d.count.begin(), d.count.end(), 1) == fr.width * fr.height);
        CHECK(d.stats.clipped == 1);
    }
    // Random triangles over many planes at once, through both paths: sound.
    const std::uint64_t seed = 0x5eed0a02;
    Rng rng(seed);
    int most = 0;
    for (int i = 0; i < 300; ++i) {
        std::vector<ClipVertex> r;
        for (int k = 0; k < 3; ++k) {
            const double w = rng.uniform(-0.2, 1.0);
            r.push_back(cv(float(rng.uniform(-3, 3) * right * w), float(rng.uniform(-3, 3) * top * w),
                           float(rng.uniform(-3, 3) * w), float(w)));
        }
        most = std::max(most, scanrast::clip_triangle(vol, r[0], r[1], r[2]).count);
        for (const Via via : {Via::draw_reference, Via::draw_fast}) {
            INFO("seed " << seed << " case " << i << ", " << via_name(via) << ": " << describe(r));
            const Drawn d = draw_list(Frame{8, 8, {0, 0, 8, 8}}, r, no_cull(), via);
            CHECK(d.canary_changed == 0);
            CHECK(d.bad_depth == 0);
            CHECK(partition_holds(d.stats));
        }
    }
    CHECK(most >= 7);
}

// ---------------------------------------------------------------------------
// The clipper on its own: findings of fuzz_clipper
// ---------------------------------------------------------------------------

TEST_CASE("robustness: clip_triangle keeps every vertex inside the clip volume when an edge runs along two planes") {
    // Found by fuzz_clipper. The triangle lies in the plane x = y, and with
    // this viewport the left and bottom guard planes have the same bound, so
    // a polygon edge along the left plane lies on the bottom plane too.
    // Clipping against the bottom plane recomputed the distances of that
    // edge's ends, both rounding noise of either sign, and extrapolated: the
    // new vertex had z + w = -0.02 w, far outside the near plane.
    const scanrast::ClipVolume vol = scanrast::clip_volume(4820, 4820, 11566, 11566);
    const ClipVertex a = cv(-1.94117641f, -1.94117641f, -1.98805213f, 1.17605877f),
                     b = cv(-1.94117641f, -1.94117641f, -1.94117641f, -1.94117641f),
                     c = cv(45396992.0f, 45396992.0f, 1.32164616e+11f, 9.89016883e+10f);
    const std::uint32_t mask =
        (scanrast::outcode(vol, a.position) | scanrast::outcode(vol, b.position) | scanrast::outcode(vol, c.position)) &
        scanrast::clip_planes_mask;
    const scanrast::ClipPolygon poly = scanrast::clip_triangle(vol, a, b, c, mask);
    CHECK(poly.count <= scanrast::max_clip_vertices);
    for (int k = 0; k < poly.count; ++k) {
        const glm::dvec4 p = poly.positions[std::size_t(k)];
        const double size = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), std::abs(p.w)});
        for (std::size_t i = 0; i < vol.planes.size(); ++i) {
            CAPTURE(k);
            CAPTURE(i);
            CHECK(vol.planes[i].distance(p) >= -1e-6 * size);
        }
    }
}

TEST_CASE("robustness: clip_triangle keeps the corner of two planes on its edge when the edge lies at w ~ 0") {
    // Found by fuzz_clipper. Vertex c is behind the eye, so plane w >= w_min
    // makes an edge of points "at infinity" (w = 1.2e-38, x, y, z of order
    // 1); the far plane keeps the part with z <= 0 of it. The bottom guard
    // plane then cut that edge, and both ends' distances to it were rounding
    // noise: the exact corner of the two planes lay beyond the edge, at
    // z = 3 w / 1e-38, far outside the far plane. The corner is used only
    // where it lies on the edge.
    const scanrast::ClipVolume vol = scanrast::clip_volume(2123, 2123, 14264, 14264);
    const ClipVertex a = cv(1.30588245f, 1.30588245f, 3, 3),
                     b = cv(-47031, 9.5370342e-07f, 9.53674316e-07f, 5.0706024e+30f),
                     c = cv(-3.09480287e+26f, -3.09480287e+26f, -3.09480287e+26f, -3.24513602e+32f);
    const std::uint32_t mask =
        (scanrast::outcode(vol, a.position) | scanrast::outcode(vol, b.position) | scanrast::outcode(vol, c.position)) &
        scanrast::clip_planes_mask;
    const scanrast::ClipPolygon poly = scanrast::clip_triangle(vol, a, b, c, mask);
    CHECK(poly.count >= 3);
    for (int k = 0; k < poly.count; ++k) {
        const glm::dvec4 p = poly.positions[std::size_t(k)];
        const double size = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), std::abs(p.w)});
        for (std::size_t i = 0; i < vol.planes.size(); ++i) {
            CAPTURE(k);
            CAPTURE(i);
            CHECK(vol.planes[i].distance(p) >= -1e-6 * size);
        }
    }
}

// ---------------------------------------------------------------------------
// The fast path and the reference clip the same vertices: found by fuzz_mesh
// ---------------------------------------------------------------------------

namespace {

// As the fast path's clip_and_bin does: transform_point, then clip_triangle.
struct ClipOfTransformed {
    double x0;  // vertex 0's x as the clipper saw it
    int count;
};
#if defined(__GNUC__)
__attribute__((noinline))
#endif
ClipOfTransformed
clip_transformed(const scanrast::ClipVolume& vol, const glm::mat4& m, const glm::vec3* pos, const std::uint32_t* idx,
                 std::uint32_t crossing) {
    ClipVertex v[3];
    for (int k = 0; k < 3; ++k) v[k].position = scanrast::transform_point(m, pos[idx[k]]);
    const scanrast::ClipPolygon poly = scanrast::clip_triangle(vol, v[0], v[1], v[2], crossing);
    return {double(v[0].position.x), poly.count};
}

}  // namespace

TEST_CASE("robustness: a clip position is a float wherever it is used, so both paths clip it alike") {
    // Found by fuzz_mesh (the Stats of the paths differed: "degenerate" on the
    // reference, "outside" on the fast path). With GCC 12 at -O3 (its SLP
    // vectorizer) the float rounding at the end of transform_point was lost
    // when clip_triangle followed it in the same function: vertex 0's x
    // reached the clipper as the double 0x1.0241f74d62d8p+2 instead of the
    // float 0x1.0241f8p+2, and the polygon came out empty instead of 3
    // vertices. The reference's vertex stage rounds, so the paths disagreed.
    const float e[16] = {0x1.7b002p-3f,   0x1.6640bcp+0f,  0x1.6640bcp+0f,  0x1.6640bcp+0f,
                         0x1.833ce4p+0f,  0x1.5d0ecep+1f,  0x1.5d0ecep+1f,  0x1.5d0ecep+1f,
                         -0x1.b892e6p+1f, -0x1.1d228ap+1f, -0x1.1d228ap+1f, -0x1.1d228ap+1f,
                         0x1.0716dap+3f,  -0x1.2cb858p+3f, -0x1.cce024p+2f, -0x1.297254p+3f};
    glm::mat4 m;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[c][r] = e[c * 4 + r];
    const glm::vec3 pos[2] = {{2.4000001f, 2.4000001f, 2.4000001f}, {336519168.0f, 1.63999908e+10f, 7949.125f}};
    const std::uint32_t idx[3] = {0, 1, 0};
    const scanrast::ClipVolume vol = scanrast::clip_volume(4, 4, 22, 2);
    const ClipOfTransformed r = clip_transformed(vol, m, pos, idx, scanrast::clip_planes_mask);
    const glm::vec4 a = scanrast::transform_point(m, pos[0]);
    CHECK(r.x0 == double(a.x));
    CHECK(r.x0 == double(float(r.x0)));
    CHECK(r.count == scanrast::clip_triangle(vol, ClipVertex{a}, ClipVertex{scanrast::transform_point(m, pos[1])},
                                             ClipVertex{a}, scanrast::clip_planes_mask)
                         .count);
    // The same triangle through draw() on both paths: the same Stats.
    Mesh mesh;
    mesh.positions = {pos[0], pos[1]};
    mesh.colours.assign(2, glm::vec3(1.0f));
    mesh.indices = {0, 1, 0};
    Stats s[2];
    for (int k = 0; k < 2; ++k) {
        Pipeline p;
        p.lighting = false;
        p.projection = m;
        p.options.path = paths[k];
        p.options.viewport = Viewport{4, 4, 22, 2};
        Framebuffer fb(6, 14);
        s[k] = scanrast::draw(fb, mesh, p);
    }
    CHECK(s[0].outside == s[1].outside);
    CHECK(s[0].degenerate == s[1].degenerate);
    CHECK(s[0].rasterized == s[1].rasterized);
}
