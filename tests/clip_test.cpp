// Clipping: outcodes and clip_triangle (clip.hpp) on their own, and clipping
// as draw_triangles and draw() (on the reference and the fast path) apply
// it, checked against an analytic coverage oracle evaluated in double from
// the clip-space vertices.
//
// The oracle. A triangle's points are the combinations a v0 + b v1 + c v2
// with a, b, c >= 0; a pixel centre with NDC (X, Y) is covered when one of
// them has w > 0, x = X w, y = Y w and -w <= z <= w. With h_k = (x_k, y_k,
// w_k) and p = (X, Y, 1), the weights a_k = det(h_{k+1}, h_{k+2}, p) satisfy
// sum a_k h_k = D p, D = det(h_0, h_1, h_2) (Cramer's rule), so the point
// sum a_k v_k has w = D. The pixel is covered iff every s a_k >= 0 with s =
// sign(D) (the combination, scaled to w = |D| > 0) and -|D| <= s sum a_k z_k
// <= |D|. All five conditions are linear in (X, Y): the three projected edge
// lines and the near and far lines. Pixel centres closer than a margin to
// one of these lines are not compared (their coverage depends on rounding
// and snapping); the tests check that few are skipped.

#include <doctest/doctest.h>

#include "support/random.hpp"

#include <scanrast/scanrast.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace {

using scanrast::ClipPolygon;
using scanrast::ClipVertex;
using scanrast::ClipVolume;
using scanrast::Viewport;

constexpr double infinity = std::numeric_limits<double>::infinity();

using test_support::Rng;

ClipVertex cv(double x, double y, double z, double w) {
    ClipVertex v;
    v.position = glm::vec4(float(x), float(y), float(z), float(w));
    return v;
}
ClipVertex cv(const glm::dvec4& p) { return cv(p.x, p.y, p.z, p.w); }

std::string describe(const glm::dvec4& p) {
    std::ostringstream s;
    s.precision(9);
    s << "(" << p.x << ", " << p.y << ", " << p.z << ", " << p.w << ")";
    return s.str();
}

std::string describe(std::span<const ClipVertex> vs) {
    std::string s;
    for (const ClipVertex& v : vs) s += describe(glm::dvec4(v.position)) + " ";
    return s;
}

double max_abs(const glm::dvec4& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), std::abs(p.w)}); }

// ---------------------------------------------------------------------------
// The coverage oracle
// ---------------------------------------------------------------------------

// a X + b Y + c, a function of a pixel centre's NDC position.
struct Linear {
    double a = 0.0, b = 0.0, c = 0.0;
};

// A framebuffer size and the viewport drawn into.
struct Frame {
    int width = 64, height = 48;
    Viewport viewport{0, 0, 64, 48};

    double ndc_x(double sx) const { return 2.0 * (sx - viewport.x) / viewport.width - 1.0; }
    double ndc_y(double sy) const { return 2.0 * (sy - viewport.y) / viewport.height - 1.0; }
    bool in_scissor(int px, int py) const {
        return px >= std::max(0, viewport.x) && px < std::min(width, viewport.x + viewport.width) &&
               py >= std::max(0, viewport.y) && py < std::min(height, viewport.y + viewport.height);
    }
    double value(const Linear& f, int px, int py) const { return f.a * ndc_x(px + 0.5) + f.b * ndc_y(py + 0.5) + f.c; }
    // Distance in pixels from the centre of (px, py) to the line f = 0.
    double distance(const Linear& f, int px, int py) const {
        const double v = value(f, px, py);
        const double g = std::hypot(2.0 * f.a / viewport.width, 2.0 * f.b / viewport.height);
        if (g == 0.0) return v == 0.0 ? 0.0 : infinity;
        return std::abs(v) / g;
    }
};

Frame frame(int width, int height) { return {width, height, {0, 0, width, height}}; }

struct TriangleOracle {
    bool valid = false;       // (x, y, w) of the vertices linearly independent
    std::array<Linear, 5> f;  // covered where all >= 0: edges opposite v0, v1, v2; near; far
};

// The lines in exact arithmetic: every 2x2 determinant of floats is a
// difference of two products that are exact in double, and the sums of such
// terms times further floats (the near and far lines, the determinant D)
// are summed exactly (scanrast::detail::Expansion), so the oracle stays
// right for coordinates up to 1e38.
TriangleOracle triangle_oracle(const glm::vec4& p0, const glm::vec4& p1, const glm::vec4& p2) {
    using scanrast::detail::Expansion;
    const glm::vec4 v[3] = {p0, p1, p2};
    double h[3][3];
    for (int k = 0; k < 3; ++k) h[k][0] = v[k].x, h[k][1] = v[k].y, h[k][2] = v[k].w;
    // e[k][i] = plus[k][i] - minus[k][i], both exact products of floats.
    double plus[3][3], minus[3][3];
    for (int k = 0; k < 3; ++k) {
        const double* a = h[(k + 1) % 3];
        const double* b = h[(k + 2) % 3];
        for (int i = 0; i < 3; ++i) {
            plus[k][i] = a[(i + 1) % 3] * b[(i + 2) % 3];
            minus[k][i] = a[(i + 2) % 3] * b[(i + 1) % 3];
        }
    }
    // D = h0 . e0, exactly.
    Expansion<32> dx;
    for (int i = 0; i < 3; ++i) {
        dx.add_product(h[0][i], plus[0][i]);
        dx.add_product(-h[0][i], minus[0][i]);
    }
    const double d = dx.value();
    TriangleOracle t;
    t.valid = std::isfinite(d) && d != 0.0;
    if (!t.valid) return t;
    const double s = d > 0.0 ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k)
        t.f[std::size_t(k)] = {s * (plus[k][0] - minus[k][0]), s * (plus[k][1] - minus[k][1]),
                               s * (plus[k][2] - minus[k][2])};
    // zc = sum z_k e_k, exactly, then rounded once per component.
    double zc[3];
    for (int i = 0; i < 3; ++i) {
        Expansion<32> z;
        for (int k = 0; k < 3; ++k) {
            z.add_product(double(v[k].z), plus[k][i]);
            z.add_product(-double(v[k].z), minus[k][i]);
        }
        if (i == 2) {  // near: z + w >= 0 and far: w - z >= 0 add |D| to the constant term
            Expansion<32> near = z, far;
            for (std::size_t j = 0; j < dx.count; ++j) near.add(dx.terms[j]);
            for (std::size_t j = 0; j < z.count; ++j) far.add(-z.terms[j]);
            for (std::size_t j = 0; j < dx.count; ++j) far.add(dx.terms[j]);
            t.f[3] = {s * zc[0], s * zc[1], s * near.value()};
            t.f[4] = {-s * zc[0], -s * zc[1], s * far.value()};
            break;
        }
        zc[i] = z.value();
    }
    return t;
}

TriangleOracle triangle_oracle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
    return triangle_oracle(a.position, b.position, c.position);
}

// One triangle of the region a draw should cover. `ignore`: constraints
// (bit k for f[k]) that are interior to the region (an edge shared with
// another part), so pixels near them are compared all the same.
struct Part {
    TriangleOracle oracle;
    unsigned ignore = 0;
};

// ---------------------------------------------------------------------------
// Drawing with a fragment counter
// ---------------------------------------------------------------------------

struct Coverage {
    std::vector<int> count;  // fragments per pixel, index py * width + px
    scanrast::Stats stats;
    long long calls = 0;      // fragments shaded
    int outside_scissor = 0;  // fragments outside the viewport or framebuffer
    int bad_fragments = 0;    // NaN, infinity, or weights and colours that are not convex combinations
    int width = 0;
    int at(int px, int py) const { return count[std::size_t(py) * std::size_t(width) + std::size_t(px)]; }
};

bool finite(const glm::vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The vertices carry the colours red, green, blue, so every fragment's
// colour must be a convex combination of them: components in [0, 1]
// summing to 1.
bool good_fragment(const scanrast::Fragment& f) {
    if (!std::isfinite(f.depth) || f.depth < 0.0f || f.depth > 1.0f) return false;
    double sum = 0.0;
    for (double w : f.weights) {
        if (!std::isfinite(w) || w < -1e-9 || w > 1.0 + 1e-9) return false;
        sum += w;
    }
    if (std::abs(sum - 1.0) > 1e-9) return false;
    if (!finite(f.colour) || !finite(f.eye_position) || !finite(f.eye_normal)) return false;
    for (int i = 0; i < 3; ++i)
        if (f.colour[i] < -1e-5f || f.colour[i] > 1.0f + 1e-5f) return false;
    return std::abs(double(f.colour.r) + double(f.colour.g) + double(f.colour.b) - 1.0) < 1e-4;
}

struct CountingShader {
    Coverage* cov;
    const Frame* frame;
    glm::vec4 operator()(const scanrast::Fragment& f) const {
        ++cov->calls;
        if (!frame->in_scissor(f.x, f.y)) {
            ++cov->outside_scissor;
            return glm::vec4(1.0f);
        }
        ++cov->count[std::size_t(f.y) * std::size_t(frame->width) + std::size_t(f.x)];
        if (!good_fragment(f)) ++cov->bad_fragments;
        return glm::vec4(1.0f);
    }
};

// The ways a triangle list reaches the clipper: draw_triangles (the
// reference stages, clip-space vertices given), and draw() of a mesh on the
// reference and on the fast path.
enum class Via { draw_triangles, draw_reference, draw_fast };
constexpr Via all_vias[] = {Via::draw_triangles, Via::draw_reference, Via::draw_fast};

std::string via_name(Via v) {
    return v == Via::draw_triangles   ? "draw_triangles"
           : v == Via::draw_reference ? "draw, reference path"
                                      : "draw, fast path";
}

// Draws a triangle list (no culling, no depth test) and counts the
// fragments of every pixel. draw_triangles counts them with a fragment
// shader. draw() draws each triangle on its own, as the mesh of positions
// (1, 0, 0), (0, 1, 0), (0, 0, 1) under the matrix whose columns are its
// clip-space vertices (the vertex stage's exact products then give those
// vertices bit for bit), into a framebuffer of its own; a pixel is covered
// where it is no longer the clear colour.
Coverage draw_coverage(const Frame& fr, std::vector<ClipVertex> tris, Via via = Via::draw_triangles) {
    Coverage cov;
    cov.width = fr.width;
    cov.count.assign(std::size_t(fr.width) * std::size_t(fr.height), 0);
    if (via == Via::draw_triangles) {
        const glm::vec4 rgb[3] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
        for (std::size_t i = 0; i < tris.size(); ++i) tris[i].colour = rgb[i % 3];
        scanrast::Framebuffer fb(fr.width, fr.height);
        fb.clear({0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
        scanrast::Options o;
        o.cull = scanrast::CullMode::none;
        o.depth_test = false;
        o.viewport = fr.viewport;
        o.path = scanrast::Path::reference;  // a custom shader
        cov.stats = scanrast::draw_triangles(fb, std::span<const ClipVertex>(tris), o, CountingShader{&cov, &fr});
        return cov;
    }
    scanrast::Mesh mesh;
    mesh.positions = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    mesh.colours.assign(3, glm::vec3(1.0f));
    mesh.indices = {0, 1, 2};
    scanrast::Pipeline p;
    p.lighting = false;
    p.options.path = via == Via::draw_fast ? scanrast::Path::fast : scanrast::Path::reference;
    p.options.cull = scanrast::CullMode::none;
    p.options.depth_test = false;
    p.options.viewport = fr.viewport;
    const scanrast::Rgba8 clear{0, 0, 0, 255};
    for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
        p.projection = glm::mat4(tris[t].position, tris[t + 1].position, tris[t + 2].position, glm::vec4(0.0f));
        scanrast::Framebuffer fb(fr.width, fr.height);
        fb.clear({0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
        const scanrast::Stats s = scanrast::draw(fb, mesh, p);
        std::uint64_t changed = 0;
        for (int py = 0; py < fr.height; ++py)
            for (int px = 0; px < fr.width; ++px) {
                const scanrast::Rgba8 c = fb.colour(px, py);
                if (c == clear) continue;
                ++changed;
                if (!fr.in_scissor(px, py))
                    ++cov.outside_scissor;
                else
                    ++cov.count[std::size_t(py) * std::size_t(fr.width) + std::size_t(px)];
                // The colour is white everywhere, up to rounding.
                if (c.r < 254 || c.g < 254 || c.b < 254 || c.a != 255) ++cov.bad_fragments;
            }
        // One fragment per covered pixel: a pixel shaded twice by one triangle shows here.
        if (changed != s.fragments_shaded) ++cov.bad_fragments;
        cov.calls += (long long)s.fragments_shaded;
        cov.stats += s;
    }
    return cov;
}

struct Comparison {
    int compared = 0, skipped = 0, mismatched = 0, overdrawn = 0;
    int expected_covered = 0;  // compared pixels the oracle covers
    std::string first;         // the first mismatch
};

Comparison compare(const Frame& fr, const Coverage& cov, const std::vector<Part>& parts, double margin) {
    Comparison c;
    for (int py = 0; py < fr.height; ++py) {
        for (int px = 0; px < fr.width; ++px) {
            const int n = cov.at(px, py);
            if (n > 1) {
                if (c.overdrawn == 0 && c.first.empty())
                    c.first = "pixel (" + std::to_string(px) + ", " + std::to_string(py) + ") drawn " +
                              std::to_string(n) + " times";
                ++c.overdrawn;
            }
            bool expected = false, ambiguous = false;
            if (fr.in_scissor(px, py)) {
                for (const Part& part : parts) {
                    bool inside = true;
                    for (std::size_t k = 0; k < 5; ++k) {
                        if (fr.value(part.oracle.f[k], px, py) < 0.0) inside = false;
                        if (!(part.ignore & (1u << k)) && fr.distance(part.oracle.f[k], px, py) < margin)
                            ambiguous = true;
                    }
                    expected = expected || inside;
                }
            }
            if (ambiguous) {
                ++c.skipped;
                continue;
            }
            ++c.compared;
            if (expected) ++c.expected_covered;
            if ((n == 1) != expected) {
                if (c.mismatched == 0)
                    c.first = "pixel (" + std::to_string(px) + ", " + std::to_string(py) + ") drawn " +
                              std::to_string(n) + " times, oracle says " + (expected ? "covered" : "not covered");
                ++c.mismatched;
            }
        }
    }
    return c;
}

// How many pixel centres may lie within `margin` of the parts' lines:
// about 2 margin (width + height) per line, and a few more.
int skip_budget(const Frame& fr, const std::vector<Part>& parts, double margin) {
    int lines = 0;
    for (const Part& p : parts)
        for (unsigned k = 0; k < 5; ++k) lines += (p.ignore & (1u << k)) ? 0 : 1;
    return lines * (int(2.0 * margin * (fr.width + fr.height)) + 3);
}

// Draws `tris`, compares with the oracle of `parts`; returns the comparison.
Comparison check_coverage(const Frame& fr, const std::vector<ClipVertex>& tris, const std::vector<Part>& parts,
                          double margin, Via via = Via::draw_triangles) {
    const Coverage cov = draw_coverage(fr, tris, via);
    const Comparison c = compare(fr, cov, parts, margin);
    INFO(via_name(via) << ", first mismatch: " << c.first);
    INFO("compared " << c.compared << ", skipped " << c.skipped << ", mismatched " << c.mismatched);
    CHECK(c.mismatched == 0);
    CHECK(c.overdrawn == 0);
    CHECK(c.skipped <= skip_budget(fr, parts, margin));
    CHECK(cov.outside_scissor == 0);
    CHECK(cov.bad_fragments == 0);
    CHECK(cov.stats.fragments_shaded == std::uint64_t(cov.calls));
    CHECK(cov.stats.fragments_passed == cov.stats.fragments_shaded);
    const scanrast::Stats& s = cov.stats;
    CHECK(s.triangles_in == s.dropped_non_finite + s.outside + s.culled + s.degenerate + s.rasterized);
    return c;
}

// One triangle against its own oracle.
Comparison check_triangle(const Frame& fr, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, double margin,
                          Via via = Via::draw_triangles) {
    const TriangleOracle t = triangle_oracle(a, b, c);
    REQUIRE(t.valid);
    return check_coverage(fr, {a, b, c}, {{t, 0u}}, margin, via);
}

// ---------------------------------------------------------------------------
// Polygon checks for clip_triangle
// ---------------------------------------------------------------------------

// The largest amount by which p is outside a plane of the clip volume,
// relative to `size` and the plane's coefficients.
double worst_violation(const ClipVolume& vol, const glm::dvec4& p, double size) {
    double worst = 0.0;
    for (const scanrast::ClipPlane& plane : vol.planes) {
        const double d = plane.distance(p);
        const double n =
            std::abs(plane.normal.x) + std::abs(plane.normal.y) + std::abs(plane.normal.z) + std::abs(plane.normal.w);
        if (d < 0.0) worst = std::max(worst, -d / (n * std::max(size, 1e-300)));
    }
    return worst;
}

// The distance of p from the plane of the triangle (a, b, c) in clip space,
// relative to the triangle's size: the residual of the least-squares fit
// p = a + beta (b - a) + gamma (c - a) (Gram-Schmidt).
struct Affine {
    bool valid = false;
    double residual = 0.0;
};

Affine affine_residual(const glm::dvec4& a, const glm::dvec4& b, const glm::dvec4& c, const glm::dvec4& p) {
    Affine r;
    const double size = std::max({max_abs(a), max_abs(b), max_abs(c)});
    // Work in units of the triangle's size so that 1e38 squared stays finite.
    const glm::dvec4 u = (b - a) / size, v = (c - a) / size, q = (p - a) / size;
    const double r11 = glm::length(u);
    if (!(r11 > 1e-12)) return r;
    const glm::dvec4 q1 = u / r11;
    const glm::dvec4 v1 = v - glm::dot(q1, v) * q1;
    const double r22 = glm::length(v1);
    if (!(r22 > 1e-9 * glm::length(v))) return r;
    const glm::dvec4 q2 = v1 / r22;
    r.residual = max_abs(q - glm::dot(q1, q) * q1 - glm::dot(q2, q) * q2);
    r.valid = true;
    return r;
}

// How closely a clipped polygon must keep to the planes and to the
// triangle: relative to each vertex's own size (what the divide by w needs,
// and what every test on moderate coordinates asks), or only relative to
// the triangle's size (the backward error bound of any floating-point
// clipper, for random inputs spanning 1e-3 .. 1e38).
enum class Tolerance { vertex, triangle };

struct PolygonCheck {
    bool count_ok = true;       // 0 or 3 .. max_clip_vertices
    bool w_positive = true;     // every vertex has w >= min_clip_w, exactly
    bool inside = true;         // every vertex satisfies every plane (within 1e-9 relative)
    bool on_plane = true;       // every vertex an affine combination of the inputs (within 1e-9 relative)
    bool sources_exact = true;  // input vertices kept exactly
    bool float_copy = true;     // vertices[k].position is positions[k] in float
    // Tolerance::vertex: each vertex, divided by w, inside the oracle's
    // lines (for w > 0 the same as: a convex combination of the inputs)
    bool in_projection = true;
    double worst_violation = 0.0, worst_residual = 0.0, worst_outside = 0.0;
};

PolygonCheck check_polygon(const ClipVolume& vol, const ClipVertex (&in)[3], const ClipPolygon& poly, Tolerance tol) {
    PolygonCheck r;
    r.count_ok = poly.count == 0 || (poly.count >= 3 && poly.count <= scanrast::max_clip_vertices);
    const glm::dvec4 a(in[0].position), b(in[1].position), c(in[2].position);
    const double triangle_size = std::max({max_abs(a), max_abs(b), max_abs(c)});
    const TriangleOracle oracle = triangle_oracle(in[0], in[1], in[2]);
    for (int k = 0; k < std::min(poly.count, scanrast::max_clip_vertices); ++k) {
        const std::size_t i = std::size_t(k);
        const glm::dvec4 p = poly.positions[i];
        if (!(p.w >= scanrast::min_clip_w)) r.w_positive = false;
        r.worst_violation =
            std::max(r.worst_violation, worst_violation(vol, p, tol == Tolerance::vertex ? max_abs(p) : triangle_size));
        const Affine w = affine_residual(a, b, c, p);
        if (w.valid) r.worst_residual = std::max(r.worst_residual, w.residual);
        const int s = poly.source[i];
        if (s < -1 || s > 2 ||
            (s >= 0 && (p != glm::dvec4(in[s].position) || poly.vertices[i].position != in[s].position)))
            r.sources_exact = false;
        if (poly.vertices[i].position != glm::vec4(p)) r.float_copy = false;
        if (tol == Tolerance::vertex && oracle.valid && p.w > 0.0) {
            // The vertex's NDC position is in the triangle's projection (and
            // between its near and far lines), up to rounding in the
            // evaluation of each line's function.
            const double x = p.x / p.w, y = p.y / p.w;
            for (const Linear& f : oracle.f) {
                const double v = f.a * x + f.b * y + f.c;
                const double scale = std::abs(f.a * x) + std::abs(f.b * y) + std::abs(f.c);
                if (v < 0.0) r.worst_outside = std::max(r.worst_outside, -v / scale);
            }
        }
    }
    r.in_projection = r.worst_outside <= 1e-9;
    r.inside = r.worst_violation <= 1e-9;
    r.on_plane = r.worst_residual <= (tol == Tolerance::vertex ? 1e-9 : 1e-6);
    return r;
}

void check_polygon_ok(const ClipVolume& vol, const ClipVertex (&in)[3], const ClipPolygon& poly,
                      Tolerance tol = Tolerance::vertex) {
    const PolygonCheck r = check_polygon(vol, in, poly, tol);
    INFO("count " << poly.count << ", worst violation " << r.worst_violation << ", worst residual " << r.worst_residual
                  << ", worst outside the projection " << r.worst_outside);
    CHECK(r.count_ok);
    CHECK(r.w_positive);
    CHECK(r.inside);
    CHECK(r.on_plane);
    CHECK(r.sources_exact);
    CHECK(r.float_copy);
    CHECK(r.in_projection);
}

std::uint32_t outcode_union(const ClipVolume& vol, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
    return (scanrast::outcode(vol, a.position) | scanrast::outcode(vol, b.position) |
            scanrast::outcode(vol, c.position)) &
           scanrast::clip_planes_mask;
}

// Index of the polygon vertex that is input vertex `source`, or -1.
int find_source(const ClipPolygon& poly, int source) {
    for (int k = 0; k < poly.count; ++k)
        if (poly.source[std::size_t(k)] == source) return k;
    return -1;
}

// The same vertices in the same cyclic order.
bool same_cycle(const ClipPolygon& a, const ClipPolygon& b) {
    if (a.count != b.count) return false;
    if (a.count == 0) return true;
    for (int shift = 0; shift < a.count; ++shift) {
        bool all = true;
        for (int k = 0; all && k < a.count; ++k)
            all = a.positions[std::size_t(k)] == b.positions[std::size_t((k + shift) % a.count)];
        if (all) return true;
    }
    return false;
}

bool near_equal(const glm::dvec4& p, const glm::dvec4& q, double tol = 1e-12) {
    return max_abs(p - q) <= tol * std::max(1.0, max_abs(q));
}

// An attribute that is an affine function of the clip position, so a
// clipped vertex's attribute is known from its position.
glm::vec4 affine_colour(const glm::dvec4& p) {
    return glm::vec4(float(0.5 + 0.1 * p.x + 0.05 * p.y), float(0.5 + 0.02 * p.z), float(0.3 + 0.1 * p.w),
                     float(0.25 + 0.03 * p.x - 0.04 * p.w));
}

ClipVertex coloured(ClipVertex v) {
    v.colour = affine_colour(glm::dvec4(v.position));
    return v;
}

}  // namespace

// ---------------------------------------------------------------------------
// clip_triangle
// ---------------------------------------------------------------------------

TEST_CASE("clip_triangle: one vertex behind the near plane gives a quad with new vertices on z = -w") {
    const ClipVolume vol = scanrast::clip_volume(0, 0, 64, 48);
    struct Case {
        ClipVertex in[3];
        glm::dvec4 p_ab, p_ca;  // the near-plane points of edges ab and ca, worked out by hand
    };
    const Case cases[] = {
        // a: z + w = -2, b: 1, c: 1.5; ab at t = 1/3 from b, ca at t = 3/7 from c.
        {{cv(0, 0, -3, 1), cv(0.5, -0.5, 0, 1), cv(-0.5, 0.5, 0.5, 1)},
         {1.0 / 3.0, -1.0 / 3.0, -1.0, 1.0},
         {-2.0 / 7.0, 2.0 / 7.0, -1.0, 1.0}},
        // a: z + w = -3, b: 1.5, c: 5; ab at t = 1/3 from b, ca at t = 5/8 from c.
        {{cv(0.5, 0.25, -5, 2), cv(1, -1, 0, 1.5), cv(-1, 1, 2, 3)},
         {5.0 / 6.0, -7.0 / 12.0, -5.0 / 3.0, 5.0 / 3.0},
         {-0.0625, 0.53125, -2.375, 2.375}},
    };
    for (const Case& cs : cases) {
        const ClipVertex in[3] = {coloured(cs.in[0]), coloured(cs.in[1]), coloured(cs.in[2])};
        CAPTURE(describe(std::span<const ClipVertex>(in)));
        const std::uint32_t mask = outcode_union(vol, in[0], in[1], in[2]);
        CHECK(mask == (1u << 1));  // only the near plane is crossed
        for (const std::uint32_t m : {mask, scanrast::clip_planes_mask}) {
            const ClipPolygon poly = scanrast::clip_triangle(vol, in[0], in[1], in[2], m);
            REQUIRE(poly.count == 4);
            check_polygon_ok(vol, in, poly);
            CHECK(find_source(poly, 0) == -1);
            const int ib = find_source(poly, 1);
            REQUIRE(ib >= 0);
            // The triangle's winding: p_ab, b, c, p_ca.
            const auto at = [&](int k) { return std::size_t((ib + k + 4) % 4); };
            CHECK(poly.source[at(1)] == 2);
            CHECK(poly.source[at(-1)] == -1);
            CHECK(poly.source[at(2)] == -1);
            CHECK(near_equal(poly.positions[at(-1)], cs.p_ab));
            CHECK(near_equal(poly.positions[at(2)], cs.p_ca));
            for (const std::size_t k : {at(-1), at(2)}) {
                const glm::dvec4 p = poly.positions[k];
                CHECK(p.z == -p.w);  // exactly on the near plane
                CHECK(poly.vertices[k].position.z == -poly.vertices[k].position.w);
                // Attributes interpolated linearly in clip space, like the position.
                const glm::vec4 want = affine_colour(p), got = poly.vertices[k].colour;
                for (int i = 0; i < 4; ++i) CHECK(std::abs(got[i] - want[i]) < 1e-6f);
            }
        }
    }
}

TEST_CASE("clip_triangle: two vertices behind the near plane give a triangle") {
    const ClipVolume vol = scanrast::clip_volume(0, 0, 64, 48);
    // a: z + w = -2, b: -1, c: 2. bc at t = 2/3 from c, ca at t = 1/2 from c.
    const ClipVertex in[3] = {coloured(cv(0, 0, -3, 1)), coloured(cv(1, 0, -2, 1)), coloured(cv(0, 1, 1, 1))};
    const ClipPolygon poly = scanrast::clip_triangle(vol, in[0], in[1], in[2]);
    REQUIRE(poly.count == 3);
    check_polygon_ok(vol, in, poly);
    const int ic = find_source(poly, 2);
    REQUIRE(ic >= 0);
    CHECK(find_source(poly, 0) == -1);
    CHECK(find_source(poly, 1) == -1);
    const glm::dvec4 p_bc = poly.positions[std::size_t((ic + 2) % 3)];
    const glm::dvec4 p_ca = poly.positions[std::size_t((ic + 1) % 3)];
    CHECK(near_equal(p_bc, {2.0 / 3.0, 1.0 / 3.0, -1.0, 1.0}));
    CHECK(near_equal(p_ca, {0.0, 0.5, -1.0, 1.0}));
    CHECK(p_bc.z == -p_bc.w);
    CHECK(p_ca.z == -p_ca.w);
    // All three behind: nothing.
    const ClipPolygon none = scanrast::clip_triangle(vol, in[0], in[1], coloured(cv(0, 1, -1.5, 1)));
    CHECK(none.count == 0);
}

TEST_CASE("clip_triangle: planes_mask selects the planes clipped against") {
    const ClipVolume vol = scanrast::clip_volume(0, 0, 64, 48);
    // a behind the near plane, b beyond the far plane.
    const ClipVertex in[3] = {cv(0, 0, -3, 1), cv(0.5, 0, 3, 1), cv(0, 0.5, 0, 1)};
    const std::uint32_t near_bit = 1u << 1, far_bit = 1u << 2;
    CHECK(outcode_union(vol, in[0], in[1], in[2]) == (near_bit | far_bit));

    const ClipPolygon untouched = scanrast::clip_triangle(vol, in[0], in[1], in[2], 0u);
    REQUIRE(untouched.count == 3);
    for (int k = 0; k < 3; ++k) {
        CHECK(untouched.source[std::size_t(k)] == k);
        CHECK(untouched.positions[std::size_t(k)] == glm::dvec4(in[k].position));
    }
    const ClipPolygon near_only = scanrast::clip_triangle(vol, in[0], in[1], in[2], near_bit);
    CHECK(near_only.count == 4);
    CHECK(find_source(near_only, 0) == -1);
    CHECK(find_source(near_only, 1) >= 0);  // the far vertex stays
    const ClipPolygon far_only = scanrast::clip_triangle(vol, in[0], in[1], in[2], far_bit);
    CHECK(far_only.count == 4);
    CHECK(find_source(far_only, 0) >= 0);
    CHECK(find_source(far_only, 1) == -1);
    const ClipPolygon both = scanrast::clip_triangle(vol, in[0], in[1], in[2]);
    CHECK(both.count == 5);  // two corners cut off
    check_polygon_ok(vol, in, both);
}

TEST_CASE("clip_triangle: random triangles give convex polygons in the volume on the triangle's plane") {
    const std::uint64_t seed = 0x5eed0001;
    Rng rng(seed);
    const ClipVolume vol = scanrast::clip_volume(0, 0, 64, 48);
    int nonempty = 0, max_count = 0;
    for (int i = 0; i < 4000; ++i) {
        ClipVertex in[3];
        const bool huge = rng.below(10) < 3;
        for (ClipVertex& v : in) {
            if (huge) {
                double c[4];
                for (double& x : c) {
                    const double sign = rng.sign();
                    x = sign * std::pow(10.0, rng.uniform(-3.0, 38.0));
                }
                v = cv(c[0], c[1], c[2], c[3]);
            } else {
                v = cv(rng.box({-1200, -1200, -3, -1.5}, {1200, 1200, 3, 2.5}));
            }
        }
        INFO("seed " << seed << " case " << i << std::string(huge ? " (huge)" : "") << ": "
                     << describe(std::span<const ClipVertex>(in)));
        const ClipPolygon poly = scanrast::clip_triangle(vol, in[0], in[1], in[2]);
        check_polygon_ok(vol, in, poly, huge ? Tolerance::triangle : Tolerance::vertex);
        max_count = std::max(max_count, poly.count);
        if (poly.count > 0) ++nonempty;
        if (huge) continue;

        // Planes no vertex is outside of cannot change the polygon (its
        // first vertex may differ: compare as cyclic sequences).
        const ClipPolygon masked =
            scanrast::clip_triangle(vol, in[0], in[1], in[2], outcode_union(vol, in[0], in[1], in[2]));
        CHECK(masked.count == poly.count);
        CHECK(same_cycle(masked, poly));

        // Some point of the triangle well inside the volume: the polygon is not empty.
        const glm::dvec4 a(in[0].position), b(in[1].position), c(in[2].position);
        bool sample_inside = false;
        for (int s = 0; s < 40 && !sample_inside; ++s) {
            double l0 = rng.uniform(), l1 = rng.uniform();
            if (l0 + l1 > 1.0) {
                l0 = 1.0 - l0;
                l1 = 1.0 - l1;
            }
            const glm::dvec4 p = l0 * a + l1 * b + (1.0 - l0 - l1) * c;
            bool in_all = p.w > 0.0;
            for (const scanrast::ClipPlane& plane : vol.planes)
                in_all = in_all && plane.distance(p) > 1e-6 * max_abs(p);
            sample_inside = in_all;
        }
        if (sample_inside) CHECK(poly.count >= 3);

        // The triangle's winding survives: the projected polygon turns the way D's sign says.
        if (poly.count >= 3) {
            double area = 0.0, size = 0.0;
            for (int k = 0; k < poly.count; ++k) {
                const glm::dvec4 p = poly.positions[std::size_t(k)];
                const glm::dvec4 q = poly.positions[std::size_t((k + 1) % poly.count)];
                area += (p.x / p.w) * (q.y / q.w) - (q.x / q.w) * (p.y / p.w);
                size = std::max({size, std::abs(p.x / p.w), std::abs(p.y / p.w)});
            }
            const glm::dvec3 h0(a.x, a.y, a.w), h1(b.x, b.y, b.w), h2(c.x, c.y, c.w);
            const double d = glm::dot(h0, glm::cross(h1, h2));
            if (std::abs(area) > 1e-6 * size * size &&
                std::abs(d) > 1e-9 * glm::length(h0) * glm::length(glm::cross(h1, h2)))
                CHECK((area > 0.0) == (d > 0.0));
        }
    }
    CHECK(nonempty > 1000);
    CHECK(max_count >= 6);
}

TEST_CASE("clip_triangle: huge triangles clip to polygons inside their projection") {
    // Every vertex of the polygon, divided by its w, must lie in the
    // triangle's projection relative to its own size, however large the
    // input vertices are: the guard band is only +-32768 pixels.
    const ClipVolume vol = scanrast::clip_volume(0, 0, 64, 48);
    for (const double m : {1e5, 1e10, 1e20, 1e30, 1e38}) {
        const std::vector<std::pair<const char*, std::array<ClipVertex, 3>>> cases = {
            {"half plane y < x", {cv(-m, -m, 0, 1), cv(m, -m, 0, 1), cv(m, m, 0, 1)}},
            {"half plane y > 0.5 x", {cv(-m, -0.5 * m, 0.2, 1), cv(m, 0.5 * m, 0.2, 1), cv(-m, m, 0.2, 1)}},
            {"containing the viewport", {cv(-m, -0.3 * m, 0, 1), cv(0.7 * m, -m, 0, 1), cv(0.2 * m, m, 0, 1)}},
            {"wedge from an on-screen vertex", {cv(0.3, -0.2, 0, 1), cv(m, 0.7 * m, 0, 1), cv(-0.4 * m, m, 0, 1)}},
            {"mixed-sign w", {cv(0.5 * m, 0.2 * m, 0, m), cv(-0.3, 0.4, 0, 1), cv(0.1 * m, -0.8 * m, 0, -m)}},
            {"huge z and x", {cv(-m, -0.5, -m, 1), cv(m, -0.4, m, 1), cv(0, 0.8, 0, 1)}},
        };
        for (const auto& cs : cases) {
            const auto& t = cs.second;
            const std::string name = cs.first;
            const ClipVertex in[3] = {t[0], t[1], t[2]};
            INFO("m = " << m << ": " << name);
            const ClipPolygon poly = scanrast::clip_triangle(vol, in[0], in[1], in[2]);
            CHECK(poly.count >= 3);
            check_polygon_ok(vol, in, poly, Tolerance::vertex);
        }
    }
    // Worked out by hand: the guard band x in [-1025, 1023] (64 pixels wide)
    // and y in [-1366 1/3, 1364 1/3] (48 high) cut y <= x to the polygon
    // (-1025, -1025), (-1025, -1366 1/3), (1023, -1366 1/3), (1023, 1023).
    for (const double m : {1e5, 1e20, 1e38}) {
        CAPTURE(m);
        const ClipPolygon poly = scanrast::clip_triangle(vol, cv(-m, -m, 0, 1), cv(m, -m, 0, 1), cv(m, m, 0, 1));
        CHECK(poly.count == 4);
        const glm::dvec2 want[4] = {{-1025, -1025}, {-1025, -4099.0 / 3.0}, {1023, -4099.0 / 3.0}, {1023, 1023}};
        for (const glm::dvec2& q : want) {
            bool found = false;
            for (int k = 0; k < poly.count; ++k) {
                const glm::dvec4 p = poly.positions[std::size_t(k)];
                found = found || (std::abs(p.x / p.w - q.x) < 1e-6 && std::abs(p.y / p.w - q.y) < 1e-4);
            }
            CAPTURE(q.x);
            CAPTURE(q.y);
            CHECK(found);
        }
    }
}

TEST_CASE(
    "exact_plane_intersection: the corner of two planes on triangles of mixed scale lies on both, inside the "
    "triangle") {
    // Vertices of sizes 1e-20 .. 1e38 (w = 0 among them, points at
    // infinity), planes of the clip volume: where the corner exists, it is
    // on both planes to a rounding of its own size and is the combination
    // of the vertices its barycentric coordinates say.
    const std::uint64_t seed = 0x5eed0c01;
    Rng rng(seed);
    const ClipVolume vol = scanrast::clip_volume(0, 0, 40, 30);
    int found = 0;
    for (int i = 0; i < 20000; ++i) {
        std::array<glm::vec4, 3> t;
        for (auto& v : t) {
            const double scale = std::pow(10.0, rng.uniform(-20, 38));
            v = glm::vec4(float(rng.uniform(-1, 1) * scale), float(rng.uniform(-1, 1) * scale),
                          float(rng.uniform(-1, 1) * scale),
                          rng.uniform(0, 1) < 0.2 ? 0.0f : float(rng.uniform(-0.2, 1) * scale));
        }
        const int k = int(rng.uniform(0, 7)), p = (k + 1 + int(rng.uniform(0, 6))) % 7;
        glm::dvec4 q;
        glm::dvec3 c;
        if (!scanrast::detail::exact_plane_intersection(vol.planes[std::size_t(k)], vol.planes[std::size_t(p)], t, q,
                                                        c))
            continue;
        ++found;
        INFO("seed " << seed << " case " << i << ", planes " << k << " and " << p);
        const double size = max_abs(q);
        const double slack = 1e-12 * size + 1e-300;
        CHECK(std::abs(vol.planes[std::size_t(k)].distance(q)) <= 4 * slack);
        CHECK(std::abs(vol.planes[std::size_t(p)].distance(q)) <= 4 * slack);
        CHECK(c.x >= 0.0);
        CHECK(c.y >= 0.0);
        CHECK(c.z >= 0.0);
        CHECK(std::abs(c.x + c.y + c.z - 1.0) < 1e-12);
        // The combination in long double is good to its size where it does not cancel.
        for (int a = 0; a < 4; ++a) {
            const long double r = (long double)c.x * t[0][a] + (long double)c.y * t[1][a] + (long double)c.z * t[2][a];
            const long double bound =
                1e-15L * ((long double)c.x * std::abs(t[0][a]) + (long double)c.y * std::abs(t[1][a]) +
                          (long double)c.z * std::abs(t[2][a]));
            CHECK(std::abs((long double)q[a] - r) <= 4 * bound + 1e-15L * size);
        }
    }
    CHECK(found > 1000);
}

TEST_CASE("clip_triangle: a triangle crossing near, far and all four guard planes stays within max_clip_vertices") {
    // In coordinates (u, v) normalised to the guard band ([-1, 1]^2), the
    // near and far planes are u + v = -1.5 and u + v = 1.5 (z = (u + v) / 1.5,
    // w = 1), which cut two opposite corners off the square: a hexagon
    // (-1, 1), (0.5, 1), (1, 0.5), (1, -1), (-0.5, -1), (-1, -0.5). The
    // triangle bounded by -u + v <= 1.55, u + 0.3 v <= 1 and -0.3 u - v <= 1
    // cuts its corners (-1, 1), (1, 0.5), (-0.5, -1) (worked out by hand), so
    // the clipped polygon has 6 + 3 = 9 vertices.
    const Frame fr = frame(64, 48);
    const ClipVolume vol = scanrast::clip_volume(0, 0, fr.width, fr.height);
    const double g = scanrast::guard_band_extent;
    const double left = fr.ndc_x(-g), right = fr.ndc_x(g), bottom = fr.ndc_y(-g), top = fr.ndc_y(g);
    const auto at = [&](double u, double v) {
        return cv(0.5 * (left + right) + 0.5 * (right - left) * u, 0.5 * (bottom + top) + 0.5 * (top - bottom) * v,
                  (u + v) / 1.5, 1.0);
    };
    // The corners: intersections of the three lines.
    const ClipVertex in[3] = {at(0.535 / 1.3, 1.55 + 0.535 / 1.3), at(-2.55 / 1.3, 1.55 - 2.55 / 1.3),
                              at(1.0 + 0.3 * 1.3 / 0.91, -1.3 / 0.91)};
    CHECK(outcode_union(vol, in[0], in[1], in[2]) == scanrast::clip_planes_mask - 1u);  // all but w > 0
    const ClipPolygon poly = scanrast::clip_triangle(vol, in[0], in[1], in[2]);
    CHECK(poly.count == 9);
    CHECK(poly.count <= scanrast::max_clip_vertices);
    check_polygon_ok(vol, in, poly);
    // Each vertex of the polygon lies on two of the nine bounding lines;
    // here at least: every guard, near and far plane holds a vertex.
    for (std::size_t plane = 1; plane < std::size_t(scanrast::clip_plane_count); ++plane) {
        bool touched = false;
        for (int k = 0; k < poly.count; ++k) {
            const glm::dvec4 p = poly.positions[std::size_t(k)];
            touched = touched || std::abs(vol.planes[plane].distance(p)) <= 1e-9 * max_abs(p);
        }
        CAPTURE(plane);
        CHECK(touched);
    }
    // Drawn: the viewport is deep inside, so every pixel is covered once.
    const Comparison c = check_triangle(fr, in[0], in[1], in[2], 0.01);
    CHECK(c.expected_covered == fr.width * fr.height);

    // Random triangles crossing many planes at once never overflow.
    const std::uint64_t seed = 0x5eed0002;
    Rng rng(seed);
    int max_count = 0;
    for (int i = 0; i < 3000; ++i) {
        ClipVertex r[3];
        for (ClipVertex& v : r) {
            const double w = rng.uniform(-0.2, 1.0);
            const glm::dvec4 q = rng.box({-3, -3, -3, -1}, {3, 3, 3, 1});
            v = cv(q.x * std::abs(right) * w + q.w, q.y * top * w, q.z * w, w);
        }
        INFO("seed " << seed << " case " << i << ": " << describe(std::span<const ClipVertex>(r)));
        const ClipPolygon p = scanrast::clip_triangle(vol, r[0], r[1], r[2]);
        CHECK(p.count <= scanrast::max_clip_vertices);
        check_polygon_ok(vol, r, p);
        max_count = std::max(max_count, p.count);
    }
    CHECK(max_count >= 7);
}

TEST_CASE("outcode: one bit per plane outside") {
    const std::uint32_t w_bit = 1u << 0, near_bit = 1u << 1, far_bit = 1u << 2, left_bit = 1u << 3, right_bit = 1u << 4,
                        bottom_bit = 1u << 5, top_bit = 1u << 6, fl = 1u << 7, fr_ = 1u << 8, fb = 1u << 9,
                        ft = 1u << 10;
    CHECK(scanrast::clip_planes_mask == 0x7fu);
    for (const Frame f : {frame(64, 48), Frame{400, 300, {1000, -500, 300, 200}}}) {
        const Viewport& vp = f.viewport;
        CAPTURE(vp.x);
        const ClipVolume vol = scanrast::clip_volume(vp.x, vp.y, vp.width, vp.height);
        const double g = scanrast::guard_band_extent;
        const double w = 2.0;
        // A point at window position (sx, sy), with clip w = 2.
        const auto window = [&](double sx, double sy, double z = 0.0) {
            return glm::vec4(float(f.ndc_x(sx) * w), float(f.ndc_y(sy) * w), float(z), float(w));
        };
        const auto code = [&](glm::vec4 p) { return scanrast::outcode(vol, p); };
        const double cx = vp.x + 0.5 * vp.width, cy = vp.y + 0.5 * vp.height;  // the viewport centre
        CHECK(code(window(cx, cy)) == 0u);
        CHECK(code({0, 0, 0, 2}) == 0u);
        // On a plane is inside.
        CHECK(code({0, 0, -2, 2}) == 0u);
        CHECK(code({0, 0, 2, 2}) == 0u);
        CHECK(code({2, -2, 0, 2}) == 0u);
        CHECK(code({0, 0, 0, float(scanrast::min_clip_w)}) == 0u);
        // w
        CHECK(code({0, 0, 0, 0}) == w_bit);
        CHECK(code({0, 0, 0, float(scanrast::min_clip_w) / 2.0f}) == w_bit);
        CHECK(code({0, 0, 0, -1}) == scanrast::clip_planes_mask + (fl | fr_ | fb | ft));  // outside all
        // near, far
        CHECK(code({0, 0, -2.5f, 2}) == near_bit);
        CHECK(code({0, 0, 2.5f, 2}) == far_bit);
        // the frustum sides, within the guard band
        CHECK(code({-2.5f, 0, 0, 2}) == fl);
        CHECK(code({2.5f, 0, 0, 2}) == fr_);
        CHECK(code({0, -2.5f, 0, 2}) == fb);
        CHECK(code({0, 2.5f, 0, 2}) == ft);
        CHECK(code(window(vp.x - 1.0, cy)) == fl);
        CHECK(code(window(vp.x + vp.width + 1.0, cy)) == fr_);
        CHECK(code(window(-g + 1.0, cy)) == fl);
        CHECK(code(window(g - 1.0, cy)) == fr_);
        CHECK(code(window(cx, -g + 1.0)) == fb);
        CHECK(code(window(cx, g - 1.0)) == ft);
        // beyond the guard band
        CHECK(code(window(-g - 1.0, cy)) == (left_bit | fl));
        CHECK(code(window(g + 1.0, cy)) == (right_bit | fr_));
        CHECK(code(window(cx, -g - 1.0)) == (bottom_bit | fb));
        CHECK(code(window(cx, g + 1.0)) == (top_bit | ft));
        CHECK(code(window(g + 1.0, g + 1.0, -3.0)) == (near_bit | right_bit | top_bit | fr_ | ft));
        CHECK(code(window(-g - 1.0, -g - 1.0, 3.0)) == (far_bit | left_bit | bottom_bit | fl | fb));
        // Bit 11 for a NaN or infinite coordinate, and only then; such a
        // point is inside no clip plane.
        const float inf = std::numeric_limits<float>::infinity();
        for (int c = 0; c < 4; ++c)
            for (const float bad : {std::nanf(""), inf, -inf}) {
                glm::vec4 p(0.1f, 0.2f, 0.3f, 1.0f);
                p[c] = bad;
                CAPTURE(c);
                CAPTURE(bad);
                CHECK((code(p) & scanrast::outcode_non_finite) != 0u);
                CHECK((code(p) & scanrast::clip_planes_mask) != 0u);
            }
        CHECK((code({3e38f, -3e38f, 3e38f, 3e38f}) & scanrast::outcode_non_finite) == 0u);
        CHECK((code(window(-g - 1.0, -g - 1.0, 3.0)) & scanrast::outcode_non_finite) == 0u);
    }
}

// ---------------------------------------------------------------------------
// Clipping through draw_triangles and draw() (both paths)
// ---------------------------------------------------------------------------

TEST_CASE("draw: triangles with all w < 0 or all w = 0 draw nothing") {
    const Frame fr = frame(32, 24);
    const std::vector<std::vector<ClipVertex>> cases = {
        // Behind the eye; ignoring the sign of w they would project onto the screen.
        {cv(0, 0, 0, -1), cv(0.5, 0, 0, -1), cv(0, 0.5, 0, -2)},
        {cv(-1, -1, 0.5, -1), cv(3, -1, 0.5, -1), cv(-1, 3, 0.5, -1)},
        {cv(1e30, 1e30, 0, -1e-30), cv(-1e30, 1e30, 0, -1e-30), cv(0, -1e30, 0, -1e-30)},
        // w = 0
        {cv(0.1, 0.2, 0, 0), cv(0.3, -0.2, 0, 0), cv(-0.1, 0.4, 0, 0)},
        {cv(0, 0, 0, 0), cv(0, 0, 0, 0), cv(0, 0, 0, 0)},
        {cv(-1, -1, 0, 0), cv(1, -1, 0, 0), cv(0, 1, 0, -0.0)},
    };
    for (const Via via : all_vias) {
        for (std::size_t i = 0; i < cases.size(); ++i) {
            INFO(via_name(via) << ", case " << i);
            const Coverage cov = draw_coverage(fr, cases[i], via);
            const scanrast::Stats& s = cov.stats;
            CHECK(s.triangles_in == 1);
            CHECK(s.outside == 1);
            CHECK(s.rasterized == 0);
            CHECK(s.fragments_shaded == 0);
            CHECK(std::count(cov.count.begin(), cov.count.end(), 0) == fr.width * fr.height);
            CHECK(cov.outside_scissor == 0);
        }
    }
    // draw_triangles leaves the framebuffer as it was, bit for bit.
    scanrast::Framebuffer fb(32, 24);
    fb.clear({0.2f, 0.4f, 0.6f, 1.0f}, 0.5f);
    const scanrast::Framebuffer before = fb;
    scanrast::Options o;
    o.cull = scanrast::CullMode::none;
    for (const auto& t : cases) scanrast::draw_triangles(fb, std::span<const ClipVertex>(t), o);
    CHECK(std::equal(fb.colour_pixels().begin(), fb.colour_pixels().end(), before.colour_pixels().begin()));
    CHECK(std::equal(fb.depth_values().begin(), fb.depth_values().end(), before.depth_values().begin()));
}

TEST_CASE("draw: mixed-sign w is clipped and the external wedge is not drawn") {
    const Frame fr = frame(64, 48);
    const std::vector<std::array<ClipVertex, 3>> cases = {
        {cv(0.2, 0.1, 0, 1), cv(0.5, -0.3, 0, -1), cv(-0.4, 0.6, 0.2, 0.7)},
        {cv(-0.5, -0.5, 0.1, 1), cv(0.5, -0.5, 0.1, 1), cv(0.3, 0.4, 0.1, -0.5)},
        {cv(0.1, -0.2, 0.3, 0.5), cv(-0.6, 0.3, -0.9, -2), cv(0.9, 0.8, 0.4, -1)},
        // z = 0 everywhere: the near and far planes meet the w = 0 plane on the
        // triangle, so only the w > 0 plane keeps the vertices off w = 0.
        {cv(-0.5, -0.5, 0, 1), cv(0.5, -0.5, 0, 1), cv(0.3, 0.4, 0, -0.5)},
    };
    for (const Via via : all_vias) {
        for (std::size_t i = 0; i < cases.size(); ++i) {
            const auto& t = cases[i];
            INFO(via_name(via) << ", case " << i << ": " << describe(std::span<const ClipVertex>(t)));
            const Comparison c = check_triangle(fr, t[0], t[1], t[2], 0.01, via);
            const Coverage cov = draw_coverage(fr, {t[0], t[1], t[2]}, via);
            CHECK(cov.stats.clipped == 1);
            CHECK(cov.stats.rasterized == 1);
            CHECK(c.expected_covered > 0);
            // The wedge: covered by the 2D triangle of the projected vertices
            // (the divide ignoring the sign of w), not by the triangle itself.
            const TriangleOracle o = triangle_oracle(t[0], t[1], t[2]);
            glm::dvec2 q[3];
            for (std::size_t k = 0; k < 3; ++k) q[k] = glm::dvec2(t[k].position) / double(t[k].position.w);
            int wedge = 0, wedge_drawn = 0;
            for (int py = 0; py < fr.height; ++py)
                for (int px = 0; px < fr.width; ++px) {
                    const glm::dvec2 p(fr.ndc_x(px + 0.5), fr.ndc_y(py + 0.5));
                    double e[3];
                    for (int k = 0; k < 3; ++k) {
                        const glm::dvec2 a = q[(k + 1) % 3], b = q[(k + 2) % 3];
                        e[k] = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
                    }
                    const bool naive = (e[0] > 0 && e[1] > 0 && e[2] > 0) || (e[0] < 0 && e[1] < 0 && e[2] < 0);
                    bool covered = true;
                    double dmin = infinity;
                    for (const Linear& f : o.f) {
                        covered = covered && fr.value(f, px, py) >= 0.0;
                        dmin = std::min(dmin, fr.distance(f, px, py));
                    }
                    if (naive && !covered && dmin > 0.01) {
                        ++wedge;
                        wedge_drawn += cov.at(px, py);
                    }
                }
            CHECK(wedge > 0);
            CHECK(wedge_drawn == 0);
        }
    }
    // The z = 0 case in the clipper itself: no vertex on w = 0.
    const ClipVolume vol = scanrast::clip_volume(0, 0, fr.width, fr.height);
    const ClipVertex in[3] = {cases[3][0], cases[3][1], cases[3][2]};
    const ClipPolygon poly = scanrast::clip_triangle(vol, in[0], in[1], in[2]);
    CHECK(poly.count >= 3);
    check_polygon_ok(vol, in, poly);
}

TEST_CASE("draw: random triangles with mixed-sign w match the coverage oracle") {
    const std::uint64_t seed = 0x5eed0003;
    const Frame frames[] = {frame(64, 48), Frame{70, 50, {5, 3, 60, 40}}, Frame{64, 48, {-10, 20, 64, 48}}};
    for (const Via via : all_vias) {
        Rng rng(seed);  // the same triangles on every path
        int meaningful = 0, invalid = 0;
        const int n = 200;
        for (int i = 0; i < n; ++i) {
            ClipVertex v[3];
            for (ClipVertex& x : v) x = cv(rng.box({-2, -2, -2.5, -2}, {2, 2, 2.5, 2}));
            const Frame& fr = frames[i % 3];
            INFO(via_name(via) << ", seed " << seed << " case " << i << ": "
                               << describe(std::span<const ClipVertex>(v)));
            const TriangleOracle o = triangle_oracle(v[0], v[1], v[2]);
            if (!o.valid) {
                ++invalid;
                continue;
            }
            const Comparison c = check_coverage(fr, {v[0], v[1], v[2]}, {{o, 0u}}, 0.01, via);
            if (c.expected_covered > 0) ++meaningful;
        }
        CHECK(invalid < 3);
        CHECK(meaningful > n / 5);
    }
}

TEST_CASE("draw: huge coordinates match the coverage oracle") {
    const Frame fr = frame(64, 48);
    for (const Via via : all_vias) {
        for (const double m : {1e5, 1e10, 1e20, 1e30, 1e38}) {
            struct Case {
                const char* name;
                std::array<ClipVertex, 3> v;
                bool covers;  // covers pixel centres (the huge-z strips are thinner than a pixel)
            };
            const std::vector<Case> cases = {
                // Edges through the screen whose vertices are all far away.
                {"half plane y < x", {cv(-m, -m, 0, 1), cv(m, -m, 0, 1), cv(m, m, 0, 1)}, true},
                {"half plane y > 0.5 x", {cv(-m, -0.5 * m, 0.2, 1), cv(m, 0.5 * m, 0.2, 1), cv(-m, m, 0.2, 1)}, true},
                {"wedge from an on-screen vertex",
                 {cv(0.3, -0.2, 0, 1), cv(m, 0.7 * m, 0, 1), cv(-0.4 * m, m, 0, 1)},
                 true},
                {"two on-screen vertices",
                 {cv(0.3, -0.2, 0.1, 1), cv(-0.5, 0.4, 0.1, 1), cv(0.6 * m, -0.8 * m, 0.1, 1)},
                 true},
                // Large w.
                {"large w",
                 {cv(0.5 * m, 0.2 * m, 0, m), cv(-0.3, 0.4, 0.1, 1), cv(0.1 * m, -0.8 * m, 0.3 * m, m)},
                 true},
                {"mixed-sign large w",
                 {cv(0.5 * m, 0.2 * m, 0, m), cv(-0.3, 0.4, 0, 1), cv(0.1 * m, -0.8 * m, 0, -m)},
                 true},
                {"mixed-sign w, huge x and y", {cv(m, m, 0, -m), cv(-0.5, -0.25, 0, 1), cv(0.3 * m, -m, 0, 1)}, true},
                // Near and far planes through the screen.
                {"huge z", {cv(-0.6, -0.5, -m, 1), cv(0.7, -0.4, m, 1), cv(0, 0.8, 0, 1)}, false},
                {"huge z and x", {cv(-m, -0.5, -m, 1), cv(m, -0.4, m, 1), cv(0, 0.8, 0, 1)}, false},
            };
            for (const Case& cs : cases) {
                const auto& t = cs.v;
                INFO(via_name(via) << ", m = " << m << ": " << std::string(cs.name) << ": "
                                   << describe(std::span<const ClipVertex>(t)));
                const Comparison c = check_triangle(fr, t[0], t[1], t[2], 0.05, via);
                if (cs.covers) CHECK(c.expected_covered > 0);
            }
        }
    }
}

TEST_CASE("draw: huge triangles containing the viewport cover every pixel") {
    const Frame frames[] = {frame(64, 48), Frame{64, 48, {7, -5, 40, 60}}};
    for (const Via via : all_vias) {
        for (const Frame& fr : frames) {
            for (const double m : {1e4, 1e5, 1e10, 1e20, 1e30, 1e38}) {
                // Each contains the NDC square [-m / 2, m / 2]^2 (checked by
                // hand for the unit triangles: the origin is inside every edge
                // by at least 0.3 of the edge's length).
                const std::vector<std::array<ClipVertex, 3>> cases = {
                    {cv(-m, -m, 0, 1), cv(m, -m, 0, 1), cv(0, m, 0, 1)},
                    {cv(-m, -0.3 * m, 0, 1), cv(0.7 * m, -m, 0, 1), cv(0.2 * m, m, 0, 1)},
                    {cv(-0.8 * m, 0.6 * m, 0.5, 1), cv(m, 0.9 * m, 0.5, 1), cv(0.1 * m, -m, 0.5, 1)},  // clockwise
                    {cv(-m, -m, 0, 1), cv(m, -m, 0, 2), cv(0, m, 0, 0.5)},  // NDC (-m, -m), (m/2, -m/2), (0, 2m)
                };
                for (std::size_t i = 0; i < cases.size(); ++i) {
                    const auto& t = cases[i];
                    INFO(via_name(via) << ", m = " << m << " case " << i << ": "
                                       << describe(std::span<const ClipVertex>(t)));
                    const Coverage cov = draw_coverage(fr, {t[0], t[1], t[2]}, via);
                    int wrong = 0, expected = 0;
                    for (int py = 0; py < fr.height; ++py)
                        for (int px = 0; px < fr.width; ++px) {
                            const int want = fr.in_scissor(px, py) ? 1 : 0;
                            expected += want;
                            wrong += cov.at(px, py) != want ? 1 : 0;
                        }
                    CHECK(wrong == 0);
                    CHECK(cov.stats.fragments_shaded == std::uint64_t(expected));
                    CHECK(cov.bad_fragments == 0);
                    CHECK(cov.outside_scissor == 0);
                }
                // With w = m the same corners are the NDC triangle (-1, -1), (1, -1), (0, 1).
                const ClipVertex a = cv(-m, -m, 0, m), b = cv(m, -m, 0, m), c = cv(0, m, 0, m);
                INFO(via_name(via) << ", m = " << m << ", w = m");
                check_triangle(fr, a, b, c, 0.05, via);
            }
        }
    }
}

TEST_CASE("draw: vertices on the guard band planes are drawn where they are") {
    // Vertices exactly on a guard plane are inside the clip volume, so they
    // reach setup unclipped; their window coordinates are +-32768 and must
    // be used as they are. Each triangle has an edge running from one side
    // of the guard band to the other through the screen, so moving an end
    // by part of a pixel moves the edge on the screen.
    const Frame fr = frame(64, 48);
    const ClipVolume vol = scanrast::clip_volume(0, 0, fr.width, fr.height);
    REQUIRE(vol.left == -1025.0);  // window x = -32768
    REQUIRE(vol.right == 1023.0);  // window x = 32768
    // Window (x, y) to clip space with w = 1.
    const auto window = [&](double x, double y) { return cv(fr.ndc_x(x), fr.ndc_y(y), 0, 1); };
    const auto on_bottom = [&](double x) { return cv(fr.ndc_x(x), vol.bottom, 0, 1); };
    const auto on_top = [&](double x) { return cv(fr.ndc_x(x), vol.top, 0, 1); };
    const std::vector<std::pair<std::string, std::array<ClipVertex, 3>>> cases = {
        // From the left plane to the right plane: window y = 0.75 x.
        {"left and right planes", {window(-32768, -24576), window(32768, -24576), window(32768, 24576)}},
        // From the bottom plane to the top plane: about y = 2 x - 24.6, which
        // passes 0.045 pixels above the centres with 2 px - py = 24.
        {"bottom and top planes", {on_bottom(-16371.7), on_bottom(32768), on_top(16396.3)}},
    };
    for (const Via via : all_vias) {
        for (const auto& cs : cases) {
            const auto& t = cs.second;
            INFO(via_name(via) << ": " << cs.first << ": " << describe(std::span<const ClipVertex>(t)));
            for (const ClipVertex& v : t)
                CHECK((scanrast::outcode(vol, v.position) & scanrast::clip_planes_mask) == 0u);
            const Comparison c = check_triangle(fr, t[0], t[1], t[2], 0.01, via);
            CHECK(c.expected_covered > 0);
        }
    }
}

TEST_CASE("draw: random triangles with huge coordinates match the coverage oracle") {
    const std::uint64_t seed = 0x5eed0004;
    const Frame fr = frame(64, 48);
    for (const Via via : all_vias) {
        Rng rng(seed);  // the same triangles on every path
        int invalid = 0, meaningful = 0, total = 0;
        for (const double m : {1e5, 1e10, 1e20, 1e30, 1e38}) {
            for (int i = 0; i < 60; ++i) {
                ClipVertex v[3];
                for (ClipVertex& x : v) {
                    switch (rng.below(4)) {
                        case 0:  // on screen
                            x = cv(rng.box({-1.5, -1.5, -0.9, 1}, {1.5, 1.5, 0.9, 1}));
                            break;
                        case 1:  // far away, w = 1
                            x = cv(rng.box({-m, -m, -0.9, 1}, {m, m, 0.9, 1}));
                            break;
                        case 2: {  // huge w of either sign, NDC moderate
                            const double sign = rng.sign();
                            const double w = sign * m * rng.uniform(0.1, 1.0);
                            x = cv(w * rng.box({-2, -2, -0.9, 1}, {2, 2, 0.9, 1}));
                            break;
                        }
                        default:  // everything huge
                            x = cv(m * rng.box({-1, -1, -1, -1}, {1, 1, 1, 1}));
                            break;
                    }
                }
                INFO(via_name(via) << ", seed " << seed << " m = " << m << " case " << i << ": "
                                   << describe(std::span<const ClipVertex>(v)));
                const TriangleOracle o = triangle_oracle(v[0], v[1], v[2]);
                ++total;
                if (!o.valid) {
                    ++invalid;
                    continue;
                }
                const Comparison c = check_coverage(fr, {v[0], v[1], v[2]}, {{o, 0u}}, 0.05, via);
                if (c.expected_covered > 0) ++meaningful;
            }
        }
        CHECK(invalid < 5);
        CHECK(meaningful > total / 5);
    }
}

// ---------------------------------------------------------------------------
// Shared edges after clipping
// ---------------------------------------------------------------------------

TEST_CASE("watertight: a shared edge across the near and far planes (w = 1)") {
    // A quad over the whole screen with z = 3 x: only |x| <= 1/3 is in the
    // volume. The diagonal shared by its triangles runs from behind the near
    // plane to beyond the far plane. On 64 columns, x = 2 (px + 0.5) / 64 - 1
    // is within +-1/3 for px = 21 .. 42.
    const Frame fr = frame(64, 48);
    const ClipVertex c0 = cv(-2, -2, -6, 1), c1 = cv(2, -2, 6, 1), c2 = cv(2, 2, 6, 1), c3 = cv(-2, 2, -6, 1);
    for (const Via via : all_vias) {
        INFO(via_name(via));
        const Coverage cov = draw_coverage(fr, {c0, c1, c2, c0, c2, c3}, via);
        int wrong = 0;
        for (int py = 0; py < fr.height; ++py)
            for (int px = 0; px < fr.width; ++px) wrong += cov.at(px, py) != ((px >= 21 && px <= 42) ? 1 : 0);
        CHECK(wrong == 0);
        CHECK(cov.stats.fragments_shaded == 22u * 48u);
        CHECK(cov.stats.clipped == 2);
        CHECK(cov.stats.rasterized == 2);
        CHECK(cov.bad_fragments == 0);
    }
}

namespace {

// The union of triangles (a, b, c) and (a, c, d), sharing edge a-c: parts
// for the oracle with the shared edge ignored.
std::vector<Part> quad_parts(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const ClipVertex& d) {
    // In (a, b, c) edge a-c is opposite b (f[1]); in (a, c, d) it is opposite d (f[2]).
    return {{triangle_oracle(a, b, c), 1u << 1}, {triangle_oracle(a, c, d), 1u << 2}};
}

// An n x n grid of quads, each two triangles, from a corner function.
std::vector<ClipVertex> grid(int n, const std::function<ClipVertex(int, int)>& corner) {
    std::vector<ClipVertex> tris;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const ClipVertex a = corner(i, j), b = corner(i + 1, j), c = corner(i + 1, j + 1), d = corner(i, j + 1);
            tris.insert(tris.end(), {a, b, c, a, c, d});
        }
    return tris;
}

}  // namespace

TEST_CASE("watertight: a floor crossing the near plane and the plane of the eye") {
    // Eye space: the floor y = -1, x in [-4, 4], z in [-8, 1], partly behind
    // the eye (w < 0) and crossing the near plane at z = -0.5.
    const Frame fr = frame(64, 48);
    const glm::mat4 proj = glm::perspective(glm::radians(60.0f), 64.0f / 48.0f, 0.5f, 10.0f);
    const auto corner = [&](int i, int j) {
        ClipVertex v;
        v.position = proj * glm::vec4(-4.0f + float(i), -1.0f, 1.0f - 1.125f * float(j), 1.0f);
        return v;
    };
    const ClipVertex a = corner(0, 0), b = corner(8, 0), c = corner(8, 8), d = corner(0, 8);
    REQUIRE(a.position.w < 0.0f);
    REQUIRE(c.position.w > 0.0f);
    const std::vector<Part> parts = quad_parts(a, b, c, d);
    REQUIRE(parts[0].oracle.valid);
    REQUIRE(parts[1].oracle.valid);
    for (const Via via : all_vias) {
        INFO(via_name(via));
        const Comparison two = check_coverage(fr, {a, b, c, a, c, d}, parts, 0.01, via);
        CHECK(two.expected_covered > fr.width * fr.height / 4);
        const Comparison many = check_coverage(fr, grid(8, corner), parts, 0.01, via);
        CHECK(many.expected_covered > fr.width * fr.height / 4);
    }
}

TEST_CASE("watertight: shared edges across the guard band") {
    const Frame fr = frame(64, 48);
    for (const Via via : all_vias) {
        INFO(via_name(via));
        // A thin quad spanning +-1e5.
        const ClipVertex a = cv(-1e5, -0.6, 0.2, 1), b = cv(1e5, -0.5, 0.1, 1), c = cv(1e5, 0.7, -0.3, 1),
                         d = cv(-1e5, 0.4, 0.0, 1);
        const Comparison cmp = check_coverage(fr, {a, b, c, a, c, d}, quad_parts(a, b, c, d), 0.01, via);
        CHECK(cmp.expected_covered > fr.width * fr.height / 4);

        // A rotated 8 x 8 grid of 25000-unit cells around a vertex on the screen.
        const double s = 25000.0, ca = std::cos(0.3), sa = std::sin(0.3);
        const auto corner = [&](int i, int j) {
            const double u = (i - 4) * s, v = (j - 4) * s;
            const double x = 0.1 + ca * u - sa * v, y = -0.2 + sa * u + ca * v;
            return cv(x, y, 1e-6 * x, 1.0);
        };
        const Coverage cov = draw_coverage(fr, grid(8, corner), via);
        int wrong = 0;
        for (int py = 0; py < fr.height; ++py)
            for (int px = 0; px < fr.width; ++px) wrong += cov.at(px, py) != 1;
        CHECK(wrong == 0);
        CHECK(cov.stats.fragments_shaded == std::uint64_t(fr.width * fr.height));
        CHECK(cov.stats.clipped > 0);
        CHECK(cov.bad_fragments == 0);
    }
}

TEST_CASE("watertight: random triangle pairs sharing an edge across the near plane or the guard band") {
    const std::uint64_t seed = 0x5eed0005;
    const Frame frames[] = {frame(64, 48), Frame{70, 50, {5, 3, 60, 40}}};
    for (const Via via : all_vias) {
        Rng rng(seed);  // the same pairs on every path
        int meaningful = 0, unpaired = 0;
        const int n = 150;
        for (int i = 0; i < n; ++i) {
            const Frame& fr = frames[i % 2];
            const auto small = [&] {
                const double w = rng.uniform(0.5, 2.0);
                return cv(w * rng.box({-1.2, -1.2, -0.9, 1}, {1.2, 1.2, 0.9, 1}));
            };
            ClipVertex v0;
            switch (i % 3) {
                case 0: {  // behind the near plane, w > 0
                    const double w = rng.uniform(0.5, 2.0);
                    v0 = cv(w * rng.box({-2, -2, -4, 1}, {2, 2, -1.5, 1}));
                    break;
                }
                case 1:  // behind the eye
                    v0 = cv(rng.box({-2, -2, -2, -2}, {2, 2, 2, -0.2}));
                    break;
                default: {  // beyond the guard band
                    const double sign = rng.sign();
                    v0 = cv(rng.box({2e3, -1e4, -0.5, 1}, {1e5, 1e4, 0.5, 1}));
                    v0.position.x *= float(sign);
                    break;
                }
            }
            const ClipVertex v1 = small();
            // v2 and v3 on opposite sides of the plane through the eye and edge
            // v0 v1, so (v0, v1, v2) and (v1, v0, v3) are neighbours of the same winding.
            const glm::dvec3 h0(v0.position.x, v0.position.y, v0.position.w),
                h1(v1.position.x, v1.position.y, v1.position.w);
            const glm::dvec3 nrm = glm::cross(h0, h1);
            const auto side = [&](const ClipVertex& v) {
                return glm::dot(nrm, glm::dvec3(v.position.x, v.position.y, v.position.w));
            };
            ClipVertex v2 = small(), v3 = small();
            for (int tries = 0; tries < 100 && !(side(v2) > 0 && side(v3) < 0); ++tries) {
                if (!(side(v2) > 0)) v2 = small();
                if (!(side(v3) < 0)) v3 = small();
            }
            INFO(via_name(via) << ", seed " << seed << " case " << i << ": "
                               << describe(std::span<const ClipVertex>(std::array{v0, v1, v2, v3})));
            if (!(side(v2) > 0 && side(v3) < 0)) {  // the edge's line misses the screen
                ++unpaired;
                continue;
            }
            // (v0, v1, v2): the shared edge v0 v1 is opposite v2 (f[2]); (v1, v0, v3): opposite v3 (f[2]).
            const std::vector<Part> parts = {{triangle_oracle(v0, v1, v2), 1u << 2},
                                             {triangle_oracle(v1, v0, v3), 1u << 2}};
            if (!parts[0].oracle.valid || !parts[1].oracle.valid) continue;
            const Comparison c = check_coverage(fr, {v0, v1, v2, v1, v0, v3}, parts, 0.01, via);
            if (c.expected_covered > 0) ++meaningful;
        }
        CHECK(unpaired < n / 5);
        CHECK(meaningful > n / 2);
    }
}
