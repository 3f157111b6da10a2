// Rasterization invariants of triangle setup (setup.hpp) and the scanline
// rasterizer (raster.hpp), through draw_triangles and directly.
//
// Expected coverage never comes from the code under test: it comes from an
// oracle that applies the definition in exact integer arithmetic. A pixel is
// covered when its centre is inside the triangle, or on an edge that owns
// its centres: a left edge (the interior on its +x side) or a bottom edge
// (horizontal, the interior on its +y side), in OpenGL window coordinates.
//
// Random cases use std::mt19937 seeded with a literal plus the case number;
// a failure reports the seed, which reproduces that case on its own.

#include <doctest/doctest.h>

#include "support/images.hpp"
#include "support/oracles.hpp"
#include "support/random.hpp"

#include <scanrast/clip.hpp>
#include <scanrast/framebuffer.hpp>
#include <scanrast/pipeline.hpp>
#include <scanrast/raster.hpp>
#include <scanrast/setup.hpp>
#include <scanrast/vertex.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace {

using test_support::centre;
using test_support::coin;
using test_support::cross;
using test_support::Fix;
using test_support::i64;
using test_support::ndc_of;
using test_support::one;
using test_support::oracle_covers;
using test_support::oracle_polygon_covers;
using test_support::rand_int;
using test_support::rand_real;
using test_support::snap_oracle;

using scanrast::ClipVertex;
using scanrast::CullMode;
using scanrast::DepthFunc;
using scanrast::FrontFace;
using scanrast::Options;
using scanrast::PixelRect;
using scanrast::SetupStatus;
using scanrast::Stats;
using scanrast::TriangleSetup;
using scanrast::Viewport;

// The oracle (coverage, snapping) is in support/oracles.hpp.

// A vertex: its NDC position as given to the pipeline and its snapped position.
struct Vtx {
    glm::vec2 ndc{0.0f};
    Fix f;
};

Vtx from_fix(Fix f, const Viewport& vp) { return {{ndc_of(f.x, vp.x, vp.width), ndc_of(f.y, vp.y, vp.height)}, f}; }
Vtx from_ndc(glm::vec2 ndc, const Viewport& vp) {
    return {ndc, {snap_oracle(ndc.x, vp.x, vp.width), snap_oracle(ndc.y, vp.y, vp.height)}};
}

// A clip-space vertex at NDC (x, y, z) with clip w.
ClipVertex clip_vertex(glm::vec2 ndc, float z = 0.0f, float w = 1.0f, glm::vec4 colour = glm::vec4(1.0f)) {
    ClipVertex v;
    v.position = glm::vec4(float(double(ndc.x) * w), float(double(ndc.y) * w), float(double(z) * w), w);
    v.colour = colour;
    return v;
}

// ---------------------------------------------------------------------------
// Drawing and counting
// ---------------------------------------------------------------------------

struct Mask {
    int width = 0, height = 0;
    std::vector<int> n;
    Mask(int w, int h) : width(w), height(h), n(std::size_t(w) * std::size_t(h), 0) {}
    bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
    int& at(int x, int y) { return n[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    int at(int x, int y) const { return n[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    int total() const {
        int t = 0;
        for (int v : n) t += v;
        return t;
    }
};

struct Drawn {
    Mask mask;
    Stats stats;
    std::uint64_t stray = 0;  // fragments reported outside the framebuffer
};

// Draws a triangle list with the depth test off and counts the fragments of every pixel.
Drawn draw_coverage(int fb_width, int fb_height, const std::vector<ClipVertex>& vertices, Options options = {}) {
    scanrast::Framebuffer fb(fb_width, fb_height);
    fb.clear(glm::vec4(0.0f));
    Drawn d{Mask(fb_width, fb_height), {}, 0};
    options.depth_test = false;
    options.path = scanrast::Path::reference;  // a custom shader
    d.stats =
        scanrast::draw_triangles(fb, std::span<const ClipVertex>(vertices), options, [&d](const scanrast::Fragment& f) {
            if (d.mask.contains(f.x, f.y))
                ++d.mask.at(f.x, f.y);
            else
                ++d.stray;
            return glm::vec4(1.0f);
        });
    return d;
}

Options no_cull() {
    Options o;
    o.cull = CullMode::none;
    return o;
}

// The first pixel where the mask differs from expected(x, y), "" if none.
template <class Expected> std::string mask_difference(const Mask& m, Expected&& expected) {
    int bad = 0;
    std::string first;
    for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
            const int e = expected(x, y);
            if (m.at(x, y) != e && bad++ == 0)
                first = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") drawn " +
                        std::to_string(m.at(x, y)) + " times, expected " + std::to_string(e);
        }
    if (bad == 0) return {};
    return first + " (" + std::to_string(bad) + " pixels differ)";
}

std::vector<ClipVertex> triangle_list(const std::vector<Vtx>& v) {
    std::vector<ClipVertex> out;
    for (const Vtx& p : v) out.push_back(clip_vertex(p.ndc));
    return out;
}

// Where random vertices lie.
enum class Lattice { pixel_centres, half_pixels, subpixels };

// A random fixed-point coordinate on the lattice for a window coordinate
// within [lo, hi] (the lattice point just above lo if none is within).
i64 lattice_coordinate(std::mt19937& rng, Lattice l, double lo, double hi) {
    const auto pick = [&](double a, double b) {
        const i64 first = i64(std::ceil(a));
        return rand_int(rng, first, std::max(first, i64(std::floor(b))));
    };
    switch (l) {
        case Lattice::pixel_centres: return one * pick(lo - 0.5, hi - 0.5);
        case Lattice::half_pixels: return 128 * pick(2.0 * lo, 2.0 * hi) - 128;  // window k / 2
        case Lattice::subpixels: break;
    }
    return pick((lo - 0.5) * 256.0, (hi - 0.5) * 256.0);
}

Fix lattice_point(std::mt19937& rng, Lattice l, double x0, double x1, double y0, double y1) {
    const i64 x = lattice_coordinate(rng, l, x0, x1);
    return {x, lattice_coordinate(rng, l, y0, y1)};
}

// A random non-degenerate triangle within window [x0, x1] x [y0, y1], of a random size.
std::array<Fix, 3> random_triangle(std::mt19937& rng, Lattice l, double x0, double x1, double y0, double y1) {
    for (;;) {
        const double extent = std::array<double, 3>{3.0, 10.0, std::max(x1 - x0, y1 - y0)}[rand_int(rng, 0, 2)];
        const double bx = rand_real(rng, x0, std::max(x0, x1 - extent)),
                     by = rand_real(rng, y0, std::max(y0, y1 - extent));
        const double ex = std::min(x1, bx + extent), ey = std::min(y1, by + extent);
        std::array<Fix, 3> t;
        for (Fix& p : t) p = lattice_point(rng, l, bx, ex, by, ey);
        if (cross(t[0], t[1], t[2]) != 0) return t;
    }
}

std::vector<Vtx> as_vertices(const std::array<Fix, 3>& t, const Viewport& vp) {
    return {from_fix(t[0], vp), from_fix(t[1], vp), from_fix(t[2], vp)};
}

template <class F> std::string oracle_difference(const Mask& m, F&& oracle) {
    return mask_difference(m, [&](int x, int y) { return oracle(x, y) ? 1 : 0; });
}

// ---------------------------------------------------------------------------
// Meshes
// ---------------------------------------------------------------------------

enum class Placement { pixel_centres, half_pixels, subpixels, floats, floats_perspective };
enum class Border {
    exact,       // the outer grid lines are the viewport's edges, not moved
    margin,      // every grid line moves; the outer ones lie outside the viewport
    guard_band,  // an outer ring far beyond the guard band: clipped
    near_plane,  // an outer ring behind the near plane: clipped
};

const char* name(Placement p) {
    switch (p) {
        case Placement::pixel_centres: return "pixel centres";
        case Placement::half_pixels: return "half pixels";
        case Placement::subpixels: return "1/256 grid";
        case Placement::floats: return "arbitrary floats";
        case Placement::floats_perspective: return "arbitrary floats, w != 1";
    }
    return "?";
}
const char* name(Border b) {
    switch (b) {
        case Border::exact: return "exact";
        case Border::margin: return "margin";
        case Border::guard_band: return "beyond the guard band";
        case Border::near_plane: return "behind the near plane";
    }
    return "?";
}

// A grid over the viewport (coordinates relative to its corner), every
// moving vertex jittered by at most 0.15 of its neighbouring cells' sizes
// (below 1/6, which keeps every triangle of either diagonal counter-
// clockwise), split into triangles with random diagonals, vertex rotations
// and windings. The triangles tile a region that contains the viewport.
std::vector<ClipVertex> jittered_grid(std::mt19937& rng, const Viewport& vp, Placement pl, Border border, int nx,
                                      int ny) {
    struct Lines {
        std::vector<double> pos, bound;
        std::vector<bool> far;
    };
    const auto lines = [&](int size, int n) {
        Lines l;
        const double s = double(size) / n;
        const double far = border == Border::guard_band ? 50000.0 : 4.0 * size;
        std::vector<bool> moves;
        if (border == Border::margin)
            for (int i = 0; i <= n + 1; ++i) l.pos.push_back((i - 0.5) * s), moves.push_back(true);
        else
            for (int i = 0; i <= n; ++i)
                l.pos.push_back(i * s), moves.push_back(border != Border::exact || (i > 0 && i < n));
        if (border == Border::guard_band || border == Border::near_plane) {
            l.pos.insert(l.pos.begin(), -far);
            l.pos.push_back(size + far);
            moves.insert(moves.begin(), false);
            moves.push_back(false);
        }
        for (std::size_t i = 0; i < l.pos.size(); ++i) {
            double b = 0.0;
            if (moves[i]) {
                b = 1e300;
                if (i > 0) b = std::min(b, l.pos[i] - l.pos[i - 1]);
                if (i + 1 < l.pos.size()) b = std::min(b, l.pos[i + 1] - l.pos[i]);
                b *= 0.15;
            }
            l.bound.push_back(b);
            l.far.push_back((border == Border::guard_band || border == Border::near_plane) &&
                            (i == 0 || i + 1 == l.pos.size()));
        }
        return l;
    };
    const Lines lx = lines(vp.width, nx), ly = lines(vp.height, ny);
    const double rounding = pl == Placement::pixel_centres ? 0.5
                            : pl == Placement::half_pixels ? 0.25
                            : pl == Placement::subpixels   ? 1.0 / 512.0
                                                           : 0.0;
    const auto place = [&](double base, double bound) {
        if (bound <= rounding) return base;  // cannot be moved onto the lattice safely: stays where it is
        const double x = base + rand_real(rng, -(bound - rounding), bound - rounding);
        switch (pl) {
            case Placement::pixel_centres: return std::floor(x) + 0.5;
            case Placement::half_pixels: return std::round(2.0 * x) / 2.0;
            case Placement::subpixels: return std::round(256.0 * x) / 256.0;
            default: return x;
        }
    };
    const std::size_t cols = lx.pos.size(), rows = ly.pos.size();
    std::vector<ClipVertex> grid(cols * rows);
    for (std::size_t j = 0; j < rows; ++j)
        for (std::size_t i = 0; i < cols; ++i) {
            const double x = place(lx.pos[i], lx.bound[i]), y = place(ly.pos[j], ly.bound[j]);
            const glm::vec2 ndc(float(2.0 * x / vp.width - 1.0), float(2.0 * y / vp.height - 1.0));
            const bool far = lx.far[i] || ly.far[j];
            const float z = far && border == Border::near_plane ? -3.0f : float(rand_real(rng, -0.9, 0.9));
            const float w = !far && pl == Placement::floats_perspective ? float(rand_real(rng, 0.25, 4.0)) : 1.0f;
            grid[j * cols + i] = clip_vertex(ndc, z, w);
        }
    std::vector<ClipVertex> out;
    const auto emit = [&](const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
        std::array<ClipVertex, 3> t{a, b, c};
        std::rotate(t.begin(), t.begin() + rand_int(rng, 0, 2), t.end());
        if (coin(rng)) std::swap(t[1], t[2]);
        out.insert(out.end(), t.begin(), t.end());
    };
    for (std::size_t j = 0; j + 1 < rows; ++j)
        for (std::size_t i = 0; i + 1 < cols; ++i) {
            const ClipVertex &v00 = grid[j * cols + i], &v10 = grid[j * cols + i + 1], &v01 = grid[(j + 1) * cols + i],
                             &v11 = grid[(j + 1) * cols + i + 1];
            if (coin(rng)) {
                emit(v00, v10, v11);
                emit(v00, v11, v01);
            } else {
                emit(v00, v10, v01);
                emit(v10, v11, v01);
            }
        }
    return out;
}

// Andrew's monotone chain: the strictly convex hull, counter-clockwise.
std::vector<Vtx> convex_hull(std::vector<Vtx> p) {
    std::sort(p.begin(), p.end(),
              [](const Vtx& a, const Vtx& b) { return a.f.x != b.f.x ? a.f.x < b.f.x : a.f.y < b.f.y; });
    p.erase(std::unique(p.begin(), p.end(), [](const Vtx& a, const Vtx& b) { return a.f == b.f; }), p.end());
    if (p.size() < 3) return {};
    std::vector<Vtx> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross(h[k - 2].f, h[k - 1].f, p[i].f) <= 0) --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(h[k - 2].f, h[k - 1].f, p[i - 1].f) <= 0) --k;
        h[k++] = p[i - 1];
    }
    h.resize(k - 1);
    if (h.size() < 3) return {};
    return h;
}

bool strictly_inside(const std::vector<Vtx>& ccw, Fix p) {
    for (std::size_t i = 0; i < ccw.size(); ++i)
        if (cross(ccw[i].f, ccw[(i + 1) % ccw.size()].f, p) <= 0) return false;
    return true;
}

// ---------------------------------------------------------------------------
// Depth functions by definition
// ---------------------------------------------------------------------------

bool passes_by_definition(DepthFunc f, float incoming, float stored) {
    switch (f) {
        case DepthFunc::never: return false;
        case DepthFunc::always: return true;
        case DepthFunc::less: return incoming < stored;
        case DepthFunc::lequal: return !(stored < incoming);
        case DepthFunc::equal: return !(incoming < stored) && !(stored < incoming);
        case DepthFunc::greater: return stored < incoming;
        case DepthFunc::gequal: return !(incoming < stored);
        case DepthFunc::notequal: return incoming < stored || stored < incoming;
    }
    return false;
}

const char* name(DepthFunc f) {
    switch (f) {
        case DepthFunc::never: return "never";
        case DepthFunc::less: return "less";
        case DepthFunc::equal: return "equal";
        case DepthFunc::lequal: return "lequal";
        case DepthFunc::greater: return "greater";
        case DepthFunc::notequal: return "notequal";
        case DepthFunc::gequal: return "gequal";
        case DepthFunc::always: return "always";
    }
    return "?";
}

}  // namespace

// ===========================================================================
// The viewport and window transform (the snap to 16.8 fixed point itself is
// tested in setup_test.cpp)
// ===========================================================================

TEST_CASE("NDC y up is window y up; window y = 0 is the last memory row") {
    const int W = 8, H = 8;
    const std::vector<ClipVertex> v{clip_vertex({-1.0f, -1.0f}), clip_vertex({0.0f, -1.0f}),
                                    clip_vertex({-1.0f, 0.0f})};
    const Drawn d = draw_coverage(W, H, v, no_cull());
    // Window (0,0), (4,0), (0,4): pixel centres x + y < 4 (the hypotenuse is a right edge).
    CHECK(oracle_difference(d.mask, [](int x, int y) { return x + y < 3; }) == "");
    CHECK(d.mask.total() == 6);

    scanrast::Framebuffer fb(W, H);
    fb.clear(glm::vec4(0.0f));
    scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), no_cull());
    const std::span<const scanrast::Rgba8> mem = std::as_const(fb).colour_pixels();
    CHECK(mem[std::size_t(H - 1) * W + 0] == scanrast::Rgba8{255, 255, 255, 255});  // window (0, 0)
    CHECK(mem[0] == scanrast::Rgba8{0, 0, 0, 0});                                   // window (0, H - 1)
}

// ===========================================================================
// 1. Meshes that tile the viewport cover every pixel exactly once
// ===========================================================================

TEST_CASE("jittered grid meshes cover every viewport pixel exactly once") {
    struct Size {
        int w, h;
    };
    const Size sizes[] = {{17, 13}, {64, 64}, {33, 20}, {7, 3}, {1, 1}};
    const Placement placements[] = {Placement::pixel_centres, Placement::half_pixels, Placement::subpixels,
                                    Placement::floats, Placement::floats_perspective};
    const Border borders[] = {Border::exact, Border::margin, Border::guard_band, Border::near_plane};
    std::uint32_t case_number = 0;
    std::uint64_t triangles = 0, clipped = 0;
    for (const Size s : sizes)
        for (const Placement pl : placements)
            for (const Border border : borders)
                for (int rep = 0; rep < 4; ++rep, ++case_number) {
                    const std::uint32_t seed = 100000u + case_number;
                    std::mt19937 rng(seed);
                    // Half the cases: the viewport somewhere in a larger framebuffer, maybe partly outside it.
                    int fbw = s.w, fbh = s.h;
                    Viewport vp{0, 0, s.w, s.h};
                    if (rep % 2 == 1) {
                        fbw += int(rand_int(rng, 0, 6));
                        fbh += int(rand_int(rng, 0, 6));
                        vp.x = int(rand_int(rng, -3, fbw - s.w + 3));
                        vp.y = int(rand_int(rng, -3, fbh - s.h + 3));
                    }
                    const int min_cell = pl == Placement::pixel_centres ? 4 : pl == Placement::half_pixels ? 2 : 1;
                    const int nx = int(rand_int(rng, 1, std::max(1, s.w / min_cell)));
                    const int ny = int(rand_int(rng, 1, std::max(1, s.h / min_cell)));
                    const std::vector<ClipVertex> mesh = jittered_grid(rng, vp, pl, border, nx, ny);
                    Options o = no_cull();
                    o.viewport = vp;
                    const Drawn d = draw_coverage(fbw, fbh, mesh, o);
                    INFO("seed ", seed, " case ", case_number, ": ", s.w, "x", s.h, " viewport at (", vp.x, ", ", vp.y,
                         ") in ", fbw, "x", fbh, ", ", nx, "x", ny, " cells, ", name(pl), ", border ", name(border));
                    CHECK(mask_difference(d.mask, [&](int x, int y) {
                              return x >= vp.x && x < vp.x + vp.width && y >= vp.y && y < vp.y + vp.height ? 1 : 0;
                          }) == "");
                    CHECK(d.stray == 0);
                    CHECK(d.stats.culled == 0);
                    CHECK(d.stats.triangles_in == mesh.size() / 3);
                    if (border == Border::exact || border == Border::margin) {
                        CHECK(d.stats.degenerate == 0);
                        CHECK(d.stats.clipped == 0);
                        CHECK(d.stats.rasterized == mesh.size() / 3);
                    } else {
                        CHECK(d.stats.clipped > 0);
                    }
                    triangles += d.stats.triangles_in;
                    clipped += d.stats.clipped;
                }
    // The cases reach the clipper often (146826 triangles, 10042 clipped with these seeds).
    CHECK(triangles > 100000);
    CHECK(clipped > 5000);
}

TEST_CASE("fans around an interior point cover their convex polygon exactly once") {
    struct Size {
        int w, h;
    };
    const Size sizes[] = {{17, 13}, {64, 64}, {40, 25}, {5, 9}};
    int drawn_fans = 0, ties_on_boundary = 0;
    for (std::uint32_t k = 0; k < 600; ++k) {
        const std::uint32_t seed = 200000u + k;
        std::mt19937 rng(seed);
        const Size s = sizes[k % 4];
        const int mode = int((k / 4) % 4);  // 0 pixel centres, 1 half pixels, 2 1/256 grid, 3 arbitrary floats
        const Viewport vp{0, 0, s.w, s.h};
        INFO("seed ", seed, " case ", k, ": ", s.w, "x", s.h, " mode ", mode);
        // Random points over the framebuffer and a little beyond; their hull is the polygon.
        const double x0 = -3.0, x1 = s.w + 3.0, y0 = -3.0, y1 = s.h + 3.0;
        const double ext = std::array<double, 3>{4.0, 12.0, 1e9}[rand_int(rng, 0, 2)];
        const double bx = rand_real(rng, x0, std::max(x0, x1 - ext)), by = rand_real(rng, y0, std::max(y0, y1 - ext));
        const double ex = std::min(x1, bx + ext), ey = std::min(y1, by + ext);
        std::vector<Vtx> pts;
        const int n = int(rand_int(rng, 3, 12));
        for (int i = 0; i < n; ++i) {
            if (mode == 3) {
                const double x = rand_real(rng, bx, ex), y = rand_real(rng, by, ey);
                const glm::vec2 ndc(float(2.0 * x / s.w - 1.0), float(2.0 * y / s.h - 1.0));
                pts.push_back(from_ndc(ndc, vp));
            } else {
                const Lattice l = mode == 0   ? Lattice::pixel_centres
                                  : mode == 1 ? Lattice::half_pixels
                                              : Lattice::subpixels;
                pts.push_back(from_fix(lattice_point(rng, l, bx, ex, by, ey), vp));
            }
        }
        const std::vector<Vtx> hull = convex_hull(pts);
        if (hull.empty()) continue;
        // The centre: strictly inside; a pixel centre in mode 0.
        i64 hx0 = hull[0].f.x, hx1 = hx0, hy0 = hull[0].f.y, hy1 = hy0;
        for (const Vtx& v : hull) {
            hx0 = std::min(hx0, v.f.x), hx1 = std::max(hx1, v.f.x);
            hy0 = std::min(hy0, v.f.y), hy1 = std::max(hy1, v.f.y);
        }
        // Lattice steps in fixed point: pixel centres are multiples of 256,
        // half pixels (window k / 2) multiples of 128.
        const i64 step = mode == 0 ? one : mode == 1 ? 128 : 1;
        const auto on_lattice = [&](i64 v) { return (v % step + step) % step == 0; };
        const auto pick = [&](i64 lo, i64 hi) {
            const i64 v = rand_int(rng, lo, hi);
            return v - (v % step + step) % step;
        };
        bool found = false;
        Vtx c;
        for (int attempt = 0; attempt < 200 && !found; ++attempt) {
            if (mode == 3) {
                const i64 fx = rand_int(rng, hx0, hx1), fy = rand_int(rng, hy0, hy1);
                const double jx = rand_real(rng, -1e-3, 1e-3), jy = rand_real(rng, -1e-3, 1e-3);
                const glm::vec2 ndc(ndc_of(fx, 0, s.w) + float(jx), ndc_of(fy, 0, s.h) + float(jy));
                c = from_ndc(ndc, vp);
            } else {
                c = from_fix({pick(hx0, hx1), pick(hy0, hy1)}, vp);
            }
            found = strictly_inside(hull, c.f);
        }
        if (!found) continue;
        // Rim: the hull, with a collinear vertex added on some edges.
        std::vector<Vtx> rim;
        for (std::size_t i = 0; i < hull.size(); ++i) {
            rim.push_back(hull[i]);
            const Fix a = hull[i].f, b = hull[(i + 1) % hull.size()].f;
            if (mode != 3 && coin(rng) && (a.x + b.x) % 2 == 0 && (a.y + b.y) % 2 == 0) {
                const Fix m{(a.x + b.x) / 2, (a.y + b.y) / 2};
                if (on_lattice(m.x) && on_lattice(m.y)) rim.push_back(from_fix(m, vp));
            }
        }
        std::vector<ClipVertex> tris;
        for (std::size_t i = 0; i < rim.size(); ++i) {
            std::array<Vtx, 3> t{c, rim[i], rim[(i + 1) % rim.size()]};
            std::rotate(t.begin(), t.begin() + rand_int(rng, 0, 2), t.end());
            if (coin(rng)) std::swap(t[1], t[2]);
            for (const Vtx& v : t) tris.push_back(clip_vertex(v.ndc));
        }
        std::vector<Fix> poly;
        for (const Vtx& v : hull) poly.push_back(v.f);
        const Drawn d = draw_coverage(s.w, s.h, tris, no_cull());
        CHECK(oracle_difference(d.mask, [&](int x, int y) { return oracle_polygon_covers(poly, x, y); }) == "");
        CHECK(d.stray == 0);
        CHECK(d.stats.degenerate == 0);
        ++drawn_fans;
        for (int y = 0; y < s.h; ++y)
            for (int x = 0; x < s.w; ++x)
                for (std::size_t i = 0; i < poly.size(); ++i)
                    if (cross(poly[i], poly[(i + 1) % poly.size()], centre(x, y)) == 0) ++ties_on_boundary;
    }
    CHECK(drawn_fans > 400);
    CHECK(ties_on_boundary > 1000);  // the cases do exercise the fill rule on the boundary
}

// ===========================================================================
// 2. The Direct3D fill-rule example, mirrored into OpenGL window coordinates
// ===========================================================================

// Direct3D's rasterization rules illustrate the top-left rule with two
// triangles over a 5 x 5 block of pixels, pixel centres at integer
// coordinates, y down: (0, 0), (5, 0), (5, 5) gets 15 pixels and
// (0, 5), (0, 0), (5, 5) gets 10, since the shared diagonal is the first
// one's left edge. The first triangle's horizontal edge (y = 0, interior
// towards +y) is a top edge there, owned.
//
// scanrast applies the same rule to OpenGL window coordinates (y up): the
// same numbers, read with y up, give the same pixels, now owned through a
// bottom edge. Read with the picture kept upright instead (y = H - y_d),
// that edge becomes a top edge, which OpenGL's mirrored rule does not own,
// and the counts trade places.
TEST_CASE("the Direct3D top-left example, mirrored: 15 and 10 pixels") {
    const int W = 9, H = 9, ox = 2, oy = 2;
    const Viewport vp{0, 0, W, H};
    const std::array<std::array<int, 2>, 3> first{{{0, 0}, {5, 0}, {5, 5}}}, second{{{0, 5}, {0, 0}, {5, 5}}};

    // Direct3D 9's point (x, y) is the centre of its pixel (x, y).
    const auto same_numbers = [&](std::array<int, 2> p) { return centre(ox + p[0], oy + p[1]); };
    const auto upright = [&](std::array<int, 2> p) { return centre(ox + p[0], H - 1 - oy - p[1]); };
    const auto triangle = [&](const auto& t, const auto& map) {
        return std::array<Fix, 3>{map(t[0]), map(t[1]), map(t[2])};
    };
    const auto draw = [&](const std::array<Fix, 3>& t) {
        return draw_coverage(W, H, triangle_list(as_vertices(t, vp)), no_cull());
    };

    SUBCASE("the same numbers, y read upwards (the mirror image): 15 and 10") {
        const std::array<Fix, 3> a = triangle(first, same_numbers), b = triangle(second, same_numbers);
        const Drawn da = draw(a), db = draw(b);
        CHECK(da.mask.total() == 15);
        CHECK(db.mask.total() == 10);
        // Pixel (ox + i, oy + j) of the block: the first triangle has j <= i, the second j > i.
        CHECK(mask_difference(da.mask, [&](int x, int y) {
                  const int i = x - ox, j = y - oy;
                  return i >= 0 && i < 5 && j >= 0 && j <= i ? 1 : 0;
              }) == "");
        CHECK(mask_difference(db.mask, [&](int x, int y) {
                  const int i = x - ox, j = y - oy;
                  return i >= 0 && j < 5 && j > i ? 1 : 0;
              }) == "");
        CHECK(oracle_difference(da.mask, [&](int x, int y) { return oracle_covers(a[0], a[1], a[2], x, y); }) == "");
        CHECK(oracle_difference(db.mask, [&](int x, int y) { return oracle_covers(b[0], b[1], b[2], x, y); }) == "");
        // The pixel at the shared corner (0, 0) and the diagonal belong to the first.
        CHECK(da.mask.at(ox, oy) == 1);
        CHECK(db.mask.at(ox, oy) == 0);
        CHECK(da.mask.at(ox + 3, oy + 3) == 1);
        CHECK(db.mask.at(ox + 3, oy + 3) == 0);
    }
    SUBCASE("the picture kept upright (y = H - y_d): 10 and 15") {
        const std::array<Fix, 3> a = triangle(first, upright), b = triangle(second, upright);
        const Drawn da = draw(a), db = draw(b);
        CHECK(da.mask.total() == 10);
        CHECK(db.mask.total() == 15);
        // j = rows below the block's top edge: the first triangle loses its (now top) edge row j = 0,
        // the second gains its (now bottom) edge row j = 5.
        const int top = H - 1 - oy;
        CHECK(mask_difference(da.mask, [&](int x, int y) {
                  const int i = x - ox, j = top - y;
                  return i >= 0 && i < 5 && j >= 1 && j <= i ? 1 : 0;
              }) == "");
        CHECK(mask_difference(db.mask, [&](int x, int y) {
                  const int i = x - ox, j = top - y;
                  return i >= 0 && j <= 5 && j > i ? 1 : 0;
              }) == "");
        CHECK(oracle_difference(da.mask, [&](int x, int y) { return oracle_covers(a[0], a[1], a[2], x, y); }) == "");
        CHECK(oracle_difference(db.mask, [&](int x, int y) { return oracle_covers(b[0], b[1], b[2], x, y); }) == "");
    }
    SUBCASE("together, each pixel of a 5 x 5 block exactly once") {
        std::vector<ClipVertex> both = triangle_list(as_vertices(triangle(first, same_numbers), vp));
        const std::vector<ClipVertex> b = triangle_list(as_vertices(triangle(second, same_numbers), vp));
        both.insert(both.end(), b.begin(), b.end());
        const Drawn d = draw_coverage(W, H, both, no_cull());
        CHECK(mask_difference(
                  d.mask, [&](int x, int y) { return x >= ox && x < ox + 5 && y >= oy && y < oy + 5 ? 1 : 0; }) == "");
    }
}

// ===========================================================================
// 3. A pinwheel around a pixel centre
// ===========================================================================

TEST_CASE("an 8-triangle pinwheel around a pixel centre gives that pixel to exactly one triangle") {
    const int W = 24, H = 24, cx = 11, cy = 12;
    const Viewport vp{0, 0, W, H};
    SUBCASE("square pinwheel: spokes horizontal, vertical and diagonal through pixel centres") {
        for (int r : {1, 2, 3, 5, 9}) {
            INFO("radius ", r);
            const std::array<std::array<int, 2>, 8> rim{
                {{r, 0}, {r, r}, {0, r}, {-r, r}, {-r, 0}, {-r, -r}, {0, -r}, {r, -r}}};
            std::vector<ClipVertex> all;
            int owners = 0, owner = -1;
            for (int k = 0; k < 8; ++k) {
                const auto p = rim[std::size_t(k)], q = rim[std::size_t((k + 1) % 8)];
                const std::vector<ClipVertex> t = triangle_list(
                    as_vertices({centre(cx, cy), centre(cx + p[0], cy + p[1]), centre(cx + q[0], cy + q[1])}, vp));
                all.insert(all.end(), t.begin(), t.end());
                const Drawn d = draw_coverage(W, H, t, no_cull());
                if (d.mask.at(cx, cy) > 0) ++owners, owner = k;
            }
            CHECK(owners == 1);
            // The centre lies on the bottom edge of the triangle from angle 0 to 45 degrees
            // and on its left edge (the diagonal, traversed downwards): that one owns it.
            CHECK(owner == 0);
            // Together: the square [cx - r, cx + r) x [cy - r, cy + r) (left and bottom edges owned), once.
            const Drawn d = draw_coverage(W, H, all, no_cull());
            CHECK(mask_difference(d.mask, [&](int x, int y) {
                      return x >= cx - r && x < cx + r && y >= cy - r && y < cy + r ? 1 : 0;
                  }) == "");
        }
    }
    SUBCASE("random pinwheels") {
        int cases = 0;
        for (std::uint32_t k = 0; k < 300; ++k) {
            const std::uint32_t seed = 300000u + k;
            std::mt19937 rng(seed);
            INFO("seed ", seed, " case ", k);
            const Lattice l = k % 3 == 0   ? Lattice::pixel_centres
                              : k % 3 == 1 ? Lattice::half_pixels
                                           : Lattice::subpixels;
            const Fix c = centre(cx, cy);
            // One rim vertex per octant, the first sometimes exactly on the +x axis.
            std::array<Fix, 8> rim;
            bool ok = true;
            for (int i = 0; i < 8; ++i) {
                const double a =
                    (i + (i == 0 && coin(rng) ? 0.0 : rand_real(rng, 0.0, 1.0))) * (3.14159265358979 / 4.0);
                const double r = rand_real(rng, 1.0, 10.0);
                const double x = cx + 0.5 + r * std::cos(a), y = cy + 0.5 + r * std::sin(a);
                rim[std::size_t(i)] = lattice_point(rng, l, x - 0.3, x + 0.3, y - 0.3, y + 0.3);
            }
            for (int i = 0; i < 8; ++i) ok = ok && cross(c, rim[std::size_t(i)], rim[std::size_t((i + 1) % 8)]) > 0;
            if (!ok) continue;
            ++cases;
            std::vector<ClipVertex> all;
            int owners = 0, oracle_owners = 0;
            for (int i = 0; i < 8; ++i) {
                const std::array<Fix, 3> t{c, rim[std::size_t(i)], rim[std::size_t((i + 1) % 8)]};
                const std::vector<ClipVertex> v = triangle_list(as_vertices(t, vp));
                all.insert(all.end(), v.begin(), v.end());
                const Drawn d = draw_coverage(W, H, v, no_cull());
                CHECK(oracle_difference(d.mask, [&](int x, int y) { return oracle_covers(t[0], t[1], t[2], x, y); }) ==
                      "");
                owners += d.mask.at(cx, cy);
                oracle_owners += oracle_covers(t[0], t[1], t[2], cx, cy) ? 1 : 0;
            }
            CHECK(owners == 1);
            CHECK(oracle_owners == 1);
            const Drawn d = draw_coverage(W, H, all, no_cull());
            int max_count = 0;
            for (int v : d.mask.n) max_count = std::max(max_count, v);
            CHECK(max_count == 1);
            CHECK(d.mask.at(cx, cy) == 1);
        }
        CHECK(cases > 100);
    }
}

// ===========================================================================
// 4. Whole-pixel translation
// ===========================================================================

TEST_CASE("translating by whole pixels shifts the coverage exactly") {
    const int W = 96, H = 96;
    const Viewport full{0, 0, W, H};
    int nonempty = 0;
    for (std::uint32_t k = 0; k < 400; ++k) {
        const std::uint32_t seed = 400000u + k;
        std::mt19937 rng(seed);
        INFO("seed ", seed, " case ", k);
        const Lattice l = Lattice(k % 3);
        const std::array<Fix, 3> t = random_triangle(rng, l, 24.0, 72.0, 24.0, 72.0);
        const int dx = int(rand_int(rng, -24, 24)), dy = int(rand_int(rng, -24, 24));
        const std::array<Fix, 3> u{Fix{t[0].x + dx * one, t[0].y + dy * one}, Fix{t[1].x + dx * one, t[1].y + dy * one},
                                   Fix{t[2].x + dx * one, t[2].y + dy * one}};
        CAPTURE(dx);
        CAPTURE(dy);
        const Drawn a = draw_coverage(W, H, triangle_list(as_vertices(t, full)), no_cull());
        const Drawn b = draw_coverage(W, H, triangle_list(as_vertices(u, full)), no_cull());
        CHECK(oracle_difference(a.mask, [&](int x, int y) { return oracle_covers(t[0], t[1], t[2], x, y); }) == "");
        CHECK(mask_difference(b.mask, [&](int x, int y) {
                  return a.mask.contains(x - dx, y - dy) ? a.mask.at(x - dx, y - dy) : 0;
              }) == "");
        CHECK(b.mask.total() == a.mask.total());
        if (a.mask.total() > 0) ++nonempty;

        // The same NDC through a viewport moved by whole pixels.
        const Viewport v0{0, 0, 48, 48}, v1{24 + dx, 24 + dy, 48, 48};
        const std::array<Fix, 3> s = random_triangle(rng, l, 0.0, 48.0, 0.0, 48.0);
        const std::vector<ClipVertex> sv = triangle_list(as_vertices(s, v0));
        Options o0 = no_cull(), o1 = no_cull();
        o0.viewport = v0;
        o1.viewport = v1;
        const Drawn c0 = draw_coverage(W, H, sv, o0), c1 = draw_coverage(W, H, sv, o1);
        CHECK(c0.mask.total() == c1.mask.total());
        CHECK(mask_difference(c1.mask, [&](int x, int y) {
                  return c0.mask.contains(x - v1.x, y - v1.y) ? c0.mask.at(x - v1.x, y - v1.y) : 0;
              }) == "");
    }
    CHECK(nonempty > 300);
}

// ===========================================================================
// 5. Vertex order
// ===========================================================================

TEST_CASE("every vertex order gives the same coverage; culling follows the winding") {
    struct Size {
        int w, h;
    };
    const Size sizes[] = {{17, 13}, {64, 64}, {31, 7}};
    int culled_checked = 0;
    for (std::uint32_t k = 0; k < 300; ++k) {
        const std::uint32_t seed = 500000u + k;
        std::mt19937 rng(seed);
        INFO("seed ", seed, " case ", k);
        const Size s = sizes[k % 3];
        const Viewport vp{0, 0, s.w, s.h};
        std::vector<Vtx> v;
        if (k % 4 == 3) {  // arbitrary floats
            for (int i = 0; i < 3; ++i)
                v.push_back(from_ndc({float(rand_real(rng, -1.2, 1.2)), float(rand_real(rng, -1.2, 1.2))}, vp));
            if (cross(v[0].f, v[1].f, v[2].f) == 0) continue;
        } else {
            v = as_vertices(random_triangle(rng, Lattice(k % 4), -2.0, s.w + 2.0, -2.0, s.h + 2.0), vp);
        }
        const Fix a = v[0].f, b = v[1].f, c = v[2].f;
        const bool ccw = cross(a, b, c) > 0;
        // Wholly beyond one side of the view frustum: rejected before setup, never culled.
        const auto all = [&](auto pred) { return pred(v[0].ndc) && pred(v[1].ndc) && pred(v[2].ndc); };
        const bool outside =
            all([](glm::vec2 n) { return n.x > 1.0f; }) || all([](glm::vec2 n) { return n.x < -1.0f; }) ||
            all([](glm::vec2 n) { return n.y > 1.0f; }) || all([](glm::vec2 n) { return n.y < -1.0f; });
        const std::uint64_t visible = outside ? 0u : 1u;
        const std::array<std::array<int, 3>, 6> orders{
            {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}}};
        const Drawn reference = draw_coverage(s.w, s.h, triangle_list(v), no_cull());
        CHECK(oracle_difference(reference.mask, [&](int x, int y) { return oracle_covers(a, b, c, x, y); }) == "");
        for (std::size_t o = 0; o < orders.size(); ++o) {
            CAPTURE(o);
            const std::vector<Vtx> p{v[std::size_t(orders[o][0])], v[std::size_t(orders[o][1])],
                                     v[std::size_t(orders[o][2])]};
            const Drawn d = draw_coverage(s.w, s.h, triangle_list(p), no_cull());
            CHECK(d.mask.n == reference.mask.n);
            CHECK(d.stats.rasterized == visible);
            CHECK(d.stats.outside == 1u - visible);
            // Culling: the first three orders keep the winding, the last three reverse it.
            const bool this_ccw = (o < 3) == ccw;
            Options back;  // default: cull back faces, counter-clockwise front
            const Drawn db = draw_coverage(s.w, s.h, triangle_list(p), back);
            CHECK(db.stats.culled == (this_ccw ? 0u : visible));
            CHECK(db.mask.n == (this_ccw ? reference.mask.n : Mask(s.w, s.h).n));
            Options front = no_cull();
            front.cull = CullMode::front;
            const Drawn df = draw_coverage(s.w, s.h, triangle_list(p), front);
            CHECK(df.stats.culled == (this_ccw ? visible : 0u));
            Options cw_front;
            cw_front.front_face = FrontFace::cw;
            const Drawn dc = draw_coverage(s.w, s.h, triangle_list(p), cw_front);
            CHECK(dc.stats.culled == (this_ccw ? visible : 0u));
            CHECK(dc.mask.n == (this_ccw ? Mask(s.w, s.h).n : reference.mask.n));
            ++culled_checked;
        }
    }
    CHECK(culled_checked > 1500);
}

// ===========================================================================
// 6. Redrawing with depth func EQUAL passes every fragment
// ===========================================================================

TEST_CASE("redrawing the same triangles with depth func equal passes every fragment") {
    SUBCASE("a tiling mesh of random depth and w, drawn in one call") {
        for (std::uint32_t k = 0; k < 40; ++k) {
            const std::uint32_t seed = 600000u + k;
            std::mt19937 rng(seed);
            INFO("seed ", seed, " case ", k);
            const int W = k % 2 == 0 ? 64 : 17, H = k % 2 == 0 ? 64 : 13;
            const Viewport vp{0, 0, W, H};
            const Border border = k % 4 < 2 ? Border::exact : Border::near_plane;
            const int nx = int(rand_int(rng, 1, W / 2)), ny = int(rand_int(rng, 1, H / 2));
            const std::vector<ClipVertex> mesh = jittered_grid(rng, vp, Placement::floats_perspective, border, nx, ny);
            scanrast::Framebuffer fb(W, H);
            fb.clear(glm::vec4(0.0f), 1.0f);
            Options first = no_cull();
            first.path = scanrast::Path::reference;  // as the redraw below: depth equal needs the same path's bits
            const Stats s1 = scanrast::draw_triangles(fb, std::span<const ClipVertex>(mesh), first);
            CHECK(s1.fragments_shaded == std::uint64_t(W) * std::uint64_t(H));
            for (const bool write : {false, true}) {
                CAPTURE(write);
                Options again = no_cull();
                again.depth_func = DepthFunc::equal;
                again.depth_write = write;
                again.path = scanrast::Path::reference;  // a custom shader
                const Stats s2 = scanrast::draw_triangles(
                    fb, std::span<const ClipVertex>(mesh), again,
                    [](const scanrast::Fragment&) { return glm::vec4(0.0f, 1.0f, 0.0f, 1.0f); });
                CHECK(s2.fragments_shaded == s1.fragments_shaded);
                CHECK(s2.fragments_passed == s2.fragments_shaded);
                int green = 0;
                for (int y = 0; y < H; ++y)
                    for (int x = 0; x < W; ++x) green += fb.colour(x, y) == scanrast::Rgba8{0, 255, 0, 255} ? 1 : 0;
                CHECK(green == W * H);
                fb.clear_colour(glm::vec4(0.0f));
            }
        }
    }
    SUBCASE("random overlapping triangles, each on a cleared depth buffer") {
        std::uint64_t fragments = 0;
        int clipped = 0;
        for (std::uint32_t k = 0; k < 300; ++k) {
            const std::uint32_t seed = 610000u + k;
            std::mt19937 rng(seed);
            INFO("seed ", seed, " case ", k);
            const int W = 40, H = 30;
            std::vector<ClipVertex> v;
            for (int i = 0; i < 3; ++i) {
                const float w = k % 3 == 0 ? 1.0f : float(rand_real(rng, 0.2, 5.0));
                // Depths within the volume, or (a third of the cases) crossing the near and far planes.
                const float z = float(k % 3 == 2 ? rand_real(rng, -2.0, 2.0) : rand_real(rng, -0.99, 0.99));
                v.push_back(clip_vertex({float(rand_real(rng, -1.5, 1.5)), float(rand_real(rng, -1.5, 1.5))}, z, w));
            }
            scanrast::Framebuffer fb(W, H);
            fb.clear(glm::vec4(0.0f), 1.0f);
            const Stats s1 = scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), no_cull());
            for (const bool write : {false, true}) {
                CAPTURE(write);
                Options again = no_cull();
                again.depth_func = DepthFunc::equal;
                again.depth_write = write;
                const Stats s2 = scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), again);
                CHECK(s2.fragments_shaded == s1.fragments_shaded);
                CHECK(s2.fragments_passed == s2.fragments_shaded);
            }
            fragments += s1.fragments_shaded;
            clipped += int(s1.clipped);
        }
        CHECK(fragments > 10000);
        CHECK(clipped > 20);
    }
}

// ===========================================================================
// 7. Fill rule specifics
// ===========================================================================

TEST_CASE("fill rule: centres on left and bottom edges are covered, on right and top edges not") {
    const int W = 12, H = 12;
    const Viewport vp{0, 0, W, H};
    const auto draw = [&](std::array<Fix, 3> t) {
        const Drawn d = draw_coverage(W, H, triangle_list(as_vertices(t, vp)), no_cull());
        CHECK(oracle_difference(d.mask, [&](int x, int y) { return oracle_covers(t[0], t[1], t[2], x, y); }) == "");
        return d.mask;
    };
    // The square of pixel centres (2, 2) .. (6, 6), cut along either diagonal.
    const Fix p22 = centre(2, 2), p62 = centre(6, 2), p66 = centre(6, 6), p26 = centre(2, 6);

    SUBCASE("lower right half: bottom edge, right edge, hypotenuse a left edge") {
        const Mask m = draw({p22, p62, p66});
        CHECK(m.total() == 10);
        CHECK(m.at(2, 2) == 1);  // corner on the bottom and left edges
        CHECK(m.at(4, 2) == 1);  // on the bottom edge
        CHECK(m.at(4, 4) == 1);  // on the hypotenuse, a left edge
        CHECK(m.at(3, 3) == 1);
        CHECK(m.at(6, 4) == 0);  // on the right edge
        CHECK(m.at(6, 2) == 0);  // corner on the right edge
        CHECK(m.at(6, 6) == 0);
        CHECK(m.at(5, 4) == 1);  // interior
    }
    SUBCASE("upper left half: left edge, top edge, hypotenuse a right edge") {
        const Mask m = draw({p22, p66, p26});
        CHECK(m.total() == 6);
        CHECK(m.at(2, 4) == 1);  // on the left edge
        CHECK(m.at(2, 2) == 0);  // on the hypotenuse, a right edge
        CHECK(m.at(4, 4) == 0);
        CHECK(m.at(3, 6) == 0);  // on the top edge
        CHECK(m.at(2, 6) == 0);  // corner on the top edge
        CHECK(m.at(3, 5) == 1);  // interior
    }
    SUBCASE("lower left half: bottom and left edges, hypotenuse a right edge") {
        const Mask m = draw({p22, p62, p26});
        CHECK(m.total() == 10);
        CHECK(m.at(2, 2) == 1);
        CHECK(m.at(5, 2) == 1);
        CHECK(m.at(2, 5) == 1);
        CHECK(m.at(4, 4) == 0);  // on the hypotenuse (going up-left: a right edge)
        CHECK(m.at(5, 3) == 0);
        CHECK(m.at(6, 2) == 0);
        CHECK(m.at(2, 6) == 0);
    }
    SUBCASE("upper right half: right and top edges, hypotenuse a left edge") {
        const Mask m = draw({p62, p66, p26});
        CHECK(m.total() == 6);
        CHECK(m.at(4, 4) == 1);  // on the hypotenuse (going down-right: a left edge)
        CHECK(m.at(5, 3) == 1);
        CHECK(m.at(6, 4) == 0);  // right edge
        CHECK(m.at(4, 6) == 0);  // top edge
        CHECK(m.at(6, 6) == 0);
    }
    SUBCASE("each pair of halves covers the 4 x 4 block once") {
        const Mask a = draw({p22, p62, p66}), b = draw({p22, p66, p26});
        const Mask c = draw({p22, p62, p26}), d = draw({p62, p66, p26});
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const int inside = x >= 2 && x < 6 && y >= 2 && y < 6 ? 1 : 0;
                CHECK(a.at(x, y) + b.at(x, y) == inside);
                CHECK(c.at(x, y) + d.at(x, y) == inside);
            }
    }
    SUBCASE("a slanted left edge and a slanted right edge through pixel centres") {
        // (2, 1) -> (9, 1) bottom; (9, 1) -> (5, 7) right, through (7, 4); (5, 7) -> (2, 1) left, through (4, 5), (3,
        // 3).
        const Mask m = draw({centre(2, 1), centre(9, 1), centre(5, 7)});
        CHECK(m.at(3, 3) == 1);
        CHECK(m.at(4, 5) == 1);
        CHECK(m.at(7, 4) == 0);
        CHECK(m.at(2, 1) == 1);  // on the bottom and left edges
        CHECK(m.at(8, 1) == 1);  // on the bottom edge
        CHECK(m.at(9, 1) == 0);  // on the right edge
        CHECK(m.at(5, 7) == 0);  // apex: on the right edge too
        CHECK(m.at(6, 4) == 1);
        // One subpixel moves decide it.
        const Fix r{1, 0}, u{0, 1};
        const auto add = [](Fix a, Fix b) { return Fix{a.x + b.x, a.y + b.y}; };
        const auto sub = [](Fix a, Fix b) { return Fix{a.x - b.x, a.y - b.y}; };
        const Mask left_right = draw({add(centre(2, 1), r), centre(9, 1), add(centre(5, 7), r)});
        CHECK(left_right.at(3, 3) == 0);
        CHECK(left_right.at(4, 5) == 0);
        const Mask left_left = draw({sub(centre(2, 1), r), centre(9, 1), sub(centre(5, 7), r)});
        CHECK(left_left.at(3, 3) == 1);
        CHECK(left_left.at(4, 5) == 1);
        const Mask right_right = draw({centre(2, 1), add(centre(9, 1), r), add(centre(5, 7), r)});
        CHECK(right_right.at(7, 4) == 1);
        const Mask bottom_up = draw({add(centre(2, 1), u), add(centre(9, 1), u), centre(5, 7)});
        CHECK(bottom_up.at(5, 1) == 0);
        const Mask bottom_down = draw({sub(centre(2, 1), u), sub(centre(9, 1), u), centre(5, 7)});
        CHECK(bottom_down.at(5, 1) == 1);
    }
    SUBCASE("a horizontal top edge one subpixel above the centres covers them") {
        const Mask on = draw({centre(1, 3), centre(8, 5), centre(1, 5)});  // top edge y = 5
        const Mask above = draw({centre(1, 3), Fix{8 * one, 5 * one + 1}, Fix{1 * one, 5 * one + 1}});
        CHECK(on.at(3, 5) == 0);
        CHECK(above.at(3, 5) == 1);
    }
}

// ===========================================================================
// 8. Zero-area triangles and slivers
// ===========================================================================

TEST_CASE("zero-area triangles draw nothing and count as degenerate") {
    const int W = 16, H = 16;
    const Viewport vp{0, 0, W, H};
    const auto check_degenerate = [&](const std::vector<ClipVertex>& v) {
        scanrast::Framebuffer fb(W, H);
        fb.clear(glm::vec4(0.0f));
        const Stats s = scanrast::draw_triangles(fb, std::span<const ClipVertex>(v), no_cull());
        CHECK(s.triangles_in == v.size() / 3);
        CHECK(s.degenerate == v.size() / 3);
        CHECK(s.rasterized == 0);
        CHECK(s.culled == 0);
        CHECK(s.fragments_shaded == 0);
        int touched = 0;
        for (const scanrast::Rgba8& px : std::as_const(fb).colour_pixels()) touched += px == scanrast::Rgba8{} ? 0 : 1;
        CHECK(touched == 0);
        return s;
    };
    const Vtx a = from_fix(centre(1, 1), vp), b = from_fix(centre(5, 3), vp), c = from_fix(centre(9, 5), vp);
    SUBCASE("collinear through pixel centres") { check_degenerate(triangle_list({a, b, c})); }
    SUBCASE("collinear, every order") { check_degenerate(triangle_list({a, c, b, b, a, c, c, b, a, b, c, a})); }
    SUBCASE("repeated vertices") { check_degenerate(triangle_list({a, a, b, a, b, a, b, a, a, c, c, c})); }
    SUBCASE("horizontal and vertical lines") {
        check_degenerate(
            triangle_list({from_fix(centre(1, 4), vp), from_fix(centre(9, 4), vp), from_fix(centre(5, 4), vp),
                           from_fix(centre(3, 1), vp), from_fix(centre(3, 12), vp), from_fix(centre(3, 7), vp)}));
    }
    SUBCASE("distinct floats that snap to one point, or onto one line") {
        // Window x = 3.5, 3.5 + 1/1024, 3.5 + 1/1000: all snap to 768.
        const auto ndc = [&](double x, double y) {
            return glm::vec2(float(2.0 * x / W - 1.0), float(2.0 * y / H - 1.0));
        };
        const std::vector<ClipVertex> v{clip_vertex(ndc(3.5, 3.5)),
                                        clip_vertex(ndc(3.5 + 1.0 / 1024.0, 3.5)),
                                        clip_vertex(ndc(3.5 + 1.0 / 1000.0, 3.5 + 1.0 / 1000.0)),
                                        clip_vertex(ndc(0.5, 0.5)),
                                        clip_vertex(ndc(4.5, 2.5)),
                                        clip_vertex(ndc(8.5, 4.5 + 1.0 / 1000.0))};
        check_degenerate(v);
    }
    SUBCASE("collinear on screen, clipped by the near plane") {
        // In the plane x = y; one vertex behind the near plane.
        const std::vector<ClipVertex> v{clip_vertex({-0.5f, -0.5f}, 0.0f), clip_vertex({0.1f, 0.1f}, -3.0f),
                                        clip_vertex({0.5f, 0.5f}, 0.5f)};
        const Stats s = check_degenerate(v);
        CHECK(s.clipped == 1);
    }
}

TEST_CASE("slivers between pixel centres draw nothing") {
    const int W = 24, H = 24;
    const Viewport vp{0, 0, W, H};
    const auto draw = [&](std::array<Fix, 3> t) {
        const Drawn d = draw_coverage(W, H, triangle_list(as_vertices(t, vp)), no_cull());
        CHECK(d.stats.rasterized == 1);
        CHECK(d.stats.degenerate == 0);
        CHECK(oracle_difference(d.mask, [&](int x, int y) { return oracle_covers(t[0], t[1], t[2], x, y); }) == "");
        return d;
    };
    // Between centre rows 2 and 3 (fixed y 512 and 768).
    CHECK(draw({Fix{0, 522}, Fix{20 * one, 532}, Fix{10 * one, 752}}).mask.total() == 0);
    // Between centre columns 4 and 5.
    CHECK(draw({Fix{4 * one + 1, 0}, Fix{5 * one - 1, 3 * one}, Fix{4 * one + 100, 20 * one}}).mask.total() == 0);
    // Between the diagonals y = x and y = x - 1.
    CHECK(draw({Fix{0, -51}, Fix{20 * one, 20 * one - 51}, Fix{20 * one, 20 * one - 179}}).mask.total() == 0);
    // A sliver whose top edge runs through a row of centres gets none of them...
    CHECK(draw({Fix{one, 668}, Fix{9 * one, 768}, Fix{one, 768}}).mask.total() == 0);
    // ...and one whose bottom edge does gets those up to, not including, the right end.
    const Drawn d = draw({Fix{one, 768}, Fix{9 * one, 768}, Fix{one, 868}});
    CHECK(d.mask.total() == 8);
    CHECK(mask_difference(d.mask, [](int x, int y) { return y == 3 && x >= 1 && x <= 8 ? 1 : 0; }) == "");
}

// ===========================================================================
// 9. row_span against a brute-force test of every pixel
// ===========================================================================

namespace {

// A viewport of 16384 pixels (a power of two): every fixed-point coordinate
// within the guard band has an exact float NDC, so setup snaps it back exactly.
constexpr int big = 16384;

SetupStatus setup_fixed(const std::array<Fix, 3>& p, const PixelRect& scissor, TriangleSetup& t) {
    const Viewport vp{0, 0, big, big};
    std::array<ClipVertex, 3> cv;
    for (std::size_t i = 0; i < 3; ++i) cv[i] = clip_vertex({ndc_of(p[i].x, 0, big), ndc_of(p[i].y, 0, big)});
    return scanrast::setup_triangle(
        {scanrast::perspective_divide(cv[0].position), &cv[0]}, {scanrast::perspective_divide(cv[1].position), &cv[1]},
        {scanrast::perspective_divide(cv[2].position), &cv[2]}, vp, scissor, CullMode::none, FrontFace::ccw, t);
}

i64 floor_px(i64 f) { return i64(std::floor(double(f) / 256.0)); }
i64 ceil_px(i64 f) { return i64(std::ceil(double(f) / 256.0)); }

struct RowCheck {
    int pixels = 0, bad = 0;
    std::string first;
    void fail(const std::string& what) {
        if (bad++ == 0) first = what;
    }
};

// Compares row_span on rows [y0, y1) with EdgeFunction::inside and the oracle at
// every pixel of columns [x0, x1), within the scissor.
void check_rows(const TriangleSetup& t, const std::array<Fix, 3>& p, const PixelRect& scissor, i64 x0, i64 x1,
                const std::vector<i64>& rows, RowCheck& rc) {
    for (const i64 py : rows) {
        scanrast::Span span;
        const bool in_bounds = py >= t.bounds.y0 && py < t.bounds.y1;
        const bool has = in_bounds && scanrast::row_span(t, int(py), span);
        if (has && (span.y != py || span.x0 >= span.x1 || span.x0 < t.bounds.x0 || span.x1 > t.bounds.x1))
            rc.fail("row " + std::to_string(py) + ": span [" + std::to_string(span.x0) + ", " +
                    std::to_string(span.x1) + ") outside the bounds");
        for (i64 px = x0; px < x1; ++px) {
            ++rc.pixels;
            const bool brute = t.edges[0].inside(px, py) && t.edges[1].inside(px, py) && t.edges[2].inside(px, py);
            const bool oracle = oracle_covers(p[0], p[1], p[2], px, py);
            const bool scissored = px >= scissor.x0 && px < scissor.x1 && py >= scissor.y0 && py < scissor.y1;
            const bool spanned = has && px >= span.x0 && px < span.x1;
            if (brute != oracle)
                rc.fail("pixel (" + std::to_string(px) + ", " + std::to_string(py) + "): inside() " +
                        std::to_string(brute) + ", oracle " + std::to_string(oracle));
            else if (spanned != (brute && scissored))
                rc.fail("pixel (" + std::to_string(px) + ", " + std::to_string(py) + "): row_span " +
                        std::to_string(spanned) + ", inside() " + std::to_string(brute));
        }
    }
}

}  // namespace

TEST_CASE("row_span equals a per-pixel EdgeFunction::inside test over the bounding box") {
    const PixelRect unbounded{-40000, -40000, 40000, 40000};
    const i64 guard = i64(scanrast::guard_band_extent) * one - 256;  // fixed coordinates within the guard band
    RowCheck rc;
    int cases = 0;
    for (std::uint32_t k = 0; k < 240; ++k) {
        const std::uint32_t seed = 900000u + k;
        std::mt19937 rng(seed);
        const int kind = int(k % 3);  // 0 moderate, 1 huge with a small scissor, 2 huge, sampled rows
        std::array<Fix, 3> p;
        if (kind == 0) {
            const double ext = rand_real(rng, 1.0, 150.0);
            const double bx = rand_real(rng, -30000.0, 30000.0), by = rand_real(rng, -30000.0, 30000.0);
            for (Fix& q : p) q = lattice_point(rng, Lattice(rand_int(rng, 0, 2)), bx, bx + ext, by, by + ext);
        } else {
            for (Fix& q : p) q = {rand_int(rng, -guard, guard), rand_int(rng, -guard, guard)};
            if (coin(rng)) p[1] = {p[0].x + rand_int(rng, -3000, 3000), p[0].y + rand_int(rng, -3000, 3000)};
        }
        if (cross(p[0], p[1], p[2]) == 0) continue;
        INFO("seed ", seed, " case ", k, " kind ", kind);
        PixelRect scissor = unbounded;
        if (kind == 1) {  // a 200 x 200 window around a point on an edge
            const std::size_t e = std::size_t(rand_int(rng, 0, 2));
            const double f = rand_real(rng, 0.0, 1.0);
            const Fix a = p[e], b = p[(e + 1) % 3];
            const int cx = int(std::lround((a.x + f * double(b.x - a.x)) / 256.0));
            const int cy = int(std::lround((a.y + f * double(b.y - a.y)) / 256.0));
            scissor = {cx - 100, cy - 100, cx + 100, cy + 100};
        }
        TriangleSetup t;
        REQUIRE(setup_fixed(p, scissor, t) == SetupStatus::visible);
        ++cases;
        // Snapping kept the points, and the bounds are the pixel box of the points within the scissor.
        std::array<Fix, 3> snapped{Fix{t.x[0], t.y[0]}, Fix{t.x[1], t.y[1]}, Fix{t.x[2], t.y[2]}};
        CHECK(std::is_permutation(snapped.begin(), snapped.end(), p.begin()));
        const i64 bx0 = ceil_px(std::min({p[0].x, p[1].x, p[2].x})),
                  bx1 = floor_px(std::max({p[0].x, p[1].x, p[2].x})) + 1;
        const i64 by0 = ceil_px(std::min({p[0].y, p[1].y, p[2].y})),
                  by1 = floor_px(std::max({p[0].y, p[1].y, p[2].y})) + 1;
        const i64 x0 = std::max<i64>(bx0, scissor.x0), x1 = std::min<i64>(bx1, scissor.x1);
        const i64 y0 = std::max<i64>(by0, scissor.y0), y1 = std::min<i64>(by1, scissor.y1);
        CHECK(t.bounds.x0 == x0);
        CHECK(t.bounds.x1 == x1);
        CHECK(t.bounds.y0 == y0);
        CHECK(t.bounds.y1 == y1);
        // Rows and columns: the bounds and two pixels more on every side.
        std::vector<i64> rows;
        if (kind == 2) {
            for (int i = 0; i < 5; ++i) rows.push_back(rand_int(rng, y0 - 2, y1 + 1));
            for (const Fix& q : p) rows.push_back(floor_px(q.y)), rows.push_back(ceil_px(q.y));
        } else {
            for (i64 y = y0 - 2; y < y1 + 2; ++y) rows.push_back(y);
        }
        check_rows(t, p, scissor, x0 - 2, x1 + 2, rows, rc);
        // for_each_span gives the same spans as row_span, bottom row first.
        if (kind != 2) {
            std::vector<std::array<int, 3>> spans, expected;
            scanrast::for_each_span(t, [&](const scanrast::Span& sp) { spans.push_back({sp.y, sp.x0, sp.x1}); });
            for (int y = t.bounds.y0; y < t.bounds.y1; ++y) {
                scanrast::Span sp;
                if (scanrast::row_span(t, y, sp)) expected.push_back({sp.y, sp.x0, sp.x1});
            }
            CHECK(spans == expected);
        }
    }
    INFO(rc.pixels, " pixels: ", rc.first);
    CHECK(rc.bad == 0);
    CHECK(cases > 200);
    CHECK(rc.pixels > 5000000);
}

// ===========================================================================
// 10. Depth test functions
// ===========================================================================

TEST_CASE("depth test functions, with depth writes on and off") {
    const int W = 24, H = 24;
    const Viewport vp{0, 0, W, H};
    // A at window depth 0.5, drawn first with less; B overlaps part of A.
    const std::array<Fix, 3> a{centre(1, 1), centre(22, 2), centre(4, 21)};
    const std::array<Fix, 3> b{centre(8, 6), centre(23, 15), centre(10, 23)};
    const glm::vec4 red(1, 0, 0, 1), green(0, 1, 0, 1), blue(0, 0, 1, 1);
    const auto tri = [&](const std::array<Fix, 3>& t, float z, glm::vec4 colour) {
        std::vector<ClipVertex> v;
        for (const Fix& f : t) v.push_back(clip_vertex(from_fix(f, vp).ndc, z, 1.0f, colour));
        return v;
    };
    int overlap = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            overlap += oracle_covers(a[0], a[1], a[2], x, y) && oracle_covers(b[0], b[1], b[2], x, y) ? 1 : 0;
    REQUIRE(overlap > 20);

    const DepthFunc funcs[] = {DepthFunc::never,   DepthFunc::less,   DepthFunc::lequal,   DepthFunc::equal,
                               DepthFunc::greater, DepthFunc::gequal, DepthFunc::notequal, DepthFunc::always};
    // z_ndc -> window depth z / 2 + 1/2: 0.25, 0.5 (A's), 0.75 and 1 (the far plane, the cleared depth).
    const float zs[] = {-0.5f, 0.0f, 0.5f, 1.0f};
    for (const DepthFunc f : funcs)
        for (const float z : zs)
            for (const bool write : {false, true})
                for (const bool test : {true, false}) {
                    INFO("func ", name(f), " z_ndc ", z, " depth write ", write, " depth test ", test);
                    const float db = z * 0.5f + 0.5f;
                    scanrast::Framebuffer fb(W, H);
                    fb.clear(blue, 1.0f);
                    const Stats sa =
                        scanrast::draw_triangles(fb, std::span<const ClipVertex>(tri(a, 0.0f, red)), no_cull());
                    Options o = no_cull();
                    o.depth_test = test;
                    o.depth_func = f;
                    o.depth_write = write;
                    const Stats sb = scanrast::draw_triangles(fb, std::span<const ClipVertex>(tri(b, z, green)), o);
                    std::uint64_t passes = 0, in_b = 0, in_a = 0;
                    int bad = 0;
                    std::string first;
                    for (int y = 0; y < H; ++y)
                        for (int x = 0; x < W; ++x) {
                            const bool ina = oracle_covers(a[0], a[1], a[2], x, y);
                            const bool inb = oracle_covers(b[0], b[1], b[2], x, y);
                            const float stored = ina ? 0.5f : 1.0f;
                            const glm::vec4 before = ina ? red : blue;
                            const bool pass = inb && (!test || passes_by_definition(f, db, stored));
                            const glm::vec4 colour = pass ? green : before;
                            // OpenGL: no depth writes while the depth test is off.
                            const float depth = pass && test && write ? db : stored;
                            passes += pass ? 1 : 0;
                            in_b += inb ? 1 : 0;
                            in_a += ina ? 1 : 0;
                            if ((fb.colour(x, y) != scanrast::to_rgba8(colour) || fb.depth(x, y) != depth) &&
                                bad++ == 0)
                                first = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + "): depth " +
                                        std::to_string(fb.depth(x, y)) + ", expected " + std::to_string(depth);
                        }
                    INFO(first);
                    CHECK(bad == 0);
                    CHECK(sa.fragments_passed == in_a);
                    CHECK(sb.fragments_shaded == in_b);
                    CHECK(sb.fragments_passed == passes);
                }
}
