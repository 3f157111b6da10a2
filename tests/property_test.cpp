// Property tests at scale: over a million random triangles per run through
// the coverage invariants, on the reference and on the fast path.
//
// Every case is a mesh that tiles a region containing the viewport: a
// jittered grid (cells of very different sizes, out to far beyond the guard
// band) or a fan around an interior point, under a projection whose w
// varies across the mesh (and a random overall scale, which changes no
// NDC position). Each triangle has vertices of its own (shared positions,
// bit for bit) and a flat colour unique to it. Drawn without depth test:
//   - every pixel of the viewport is covered exactly once (as many
//     fragments as pixels, and every pixel written), on both paths;
//   - no pixel outside the viewport changes;
//   - both paths give every pixel to the same triangle, with the same Stats.
//
// Seeds are fixed; a failure reports the seed and case. The environment
// variable SCANRAST_TEST_SCALE (a factor, default 1) scales the number of
// cases, e.g. under sanitizers (scripts/test); at 1 the run draws 3 x 10^6
// triangles on each path (in about a second in Release).

#include <doctest/doctest.h>

#include "support/random.hpp"
#include "support/stats.hpp"

#include <scanrast/scanrast.hpp>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using scanrast::Framebuffer;
using scanrast::Mesh;
using scanrast::Path;
using scanrast::Pipeline;
using scanrast::Rgba8;
using scanrast::Stats;
using scanrast::Viewport;

using test_support::Rng;

std::string hex(std::uint64_t v) {
    char b[24];
    std::snprintf(b, sizeof b, "0x%llx", (unsigned long long)v);
    return b;
}

double test_scale() {
    const char* s = std::getenv("SCANRAST_TEST_SCALE");
    if (s == nullptr || *s == '\0') return 1.0;
    const double v = std::strtod(s, nullptr);
    return v > 0.0 && v <= 100.0 ? v : 1.0;
}

// One case: the framebuffer, the viewport, the mesh and the matrix.
struct Case {
    int width = 0, height = 0;
    Viewport viewport;
    Mesh mesh;
    glm::mat4 projection{1.0f};
};

// Points of the region [-L, L]^2 (z given per point) as a triangle list.
void add_triangle(Mesh& m, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const std::size_t id = m.positions.size() / 3 + 1;  // 1 .. 65535: a colour unique to the triangle
    const glm::vec3 colour(float(id & 255u) / 255.0f, float((id >> 8) & 255u) / 255.0f, 0.5f);
    for (const glm::vec3& p : {a, b, c}) {
        m.indices.push_back(std::uint32_t(m.positions.size()));
        m.positions.push_back(p);
        m.colours.push_back(colour);
    }
}

// Grid coordinates -L .. L in n steps: uniform, or growing geometrically
// from the centre (small cells on the screen, cells far beyond the guard
// band at the edges), jittered by up to `jitter` of a step.
std::vector<double> axis(Rng& rng, int n, double L, bool geometric, double jitter) {
    std::vector<double> t(std::size_t(n) + 1);
    for (int i = 0; i <= n; ++i) {
        const double u = 2.0 * i / n - 1.0;  // -1 .. 1
        t[std::size_t(i)] =
            geometric ? (u < 0 ? -1.0 : 1.0) * L * (std::pow(1e2, std::abs(u)) - 1.0) / (1e2 - 1.0) : L * u;
    }
    for (int i = 1; i < n; ++i) {
        const double lo = t[std::size_t(i - 1)], hi = t[std::size_t(i + 1)], here = t[std::size_t(i)];
        const double d = std::min(here - lo, hi - here);
        t[std::size_t(i)] = here + jitter * d * rng.uniform(-0.5, 0.5);
    }
    return t;
}

Case make_case(Rng& rng, int kind) {
    Case c;
    const int size = std::array{8, 16, 32, 48}[std::size_t(rng.below(4))];
    c.viewport = {2, 2, size, size - 2 * rng.below(3)};
    c.width = c.viewport.width + 4;
    c.height = c.viewport.height + 4;
    // clip = (x, y, s z, a x + b y + 1), scaled by lambda: w in [0.4, 1.6]
    // on the region; with L >= 2 its image contains the viewport.
    const bool huge = rng.below(4) == 0;
    const double L = huge ? std::pow(10.0, rng.uniform(4.0, 7.0)) : rng.uniform(2.0, 3.0);
    const double a = rng.uniform(-0.3, 0.3) / L, b = rng.uniform(-0.3, 0.3) / L;
    const double lambda = std::pow(2.0, rng.uniform(-20.0, 20.0));
    glm::dmat4 p(0.0);
    p[0][0] = 1.0, p[1][1] = 1.0, p[2][2] = 0.3;
    p[0][3] = a, p[1][3] = b, p[3][3] = 1.0;
    c.projection = glm::mat4(lambda * p);
    const auto z = [&] { return float(rng.uniform(-0.9, 0.9)); };
    if (kind == 0) {
        // A jittered grid; each vertex keeps its z in every triangle.
        const int n = 2 + rng.below(size / 2 + 1);
        const std::vector<double> xs = axis(rng, n, L, huge, rng.uniform(0.0, 0.9));
        const std::vector<double> ys = axis(rng, n, L, huge, rng.uniform(0.0, 0.9));
        std::vector<glm::vec3> v;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) v.push_back({float(xs[std::size_t(i)]), float(ys[std::size_t(j)]), z()});
        const auto at = [&](int i, int j) { return v[std::size_t(j * (n + 1) + i)]; };
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const glm::vec3 p00 = at(i, j), p10 = at(i + 1, j), p01 = at(i, j + 1), p11 = at(i + 1, j + 1);
                if (rng.below(2)) {
                    add_triangle(c.mesh, p00, p10, p11);
                    add_triangle(c.mesh, p00, p11, p01);
                } else {
                    add_triangle(c.mesh, p00, p10, p01);
                    add_triangle(c.mesh, p10, p11, p01);
                }
            }
    } else {
        // A fan: a centre inside the square joined to points on its boundary
        // (the corners among them), in order around it.
        std::vector<double> s = {0.0, 1.0, 2.0, 3.0};
        const int extra = rng.below(60);
        for (int i = 0; i < extra; ++i) s.push_back(4.0 * rng.uniform());
        std::sort(s.begin(), s.end());
        const auto boundary = [&](double t) {
            const int side = int(t);
            const double f = t - side;
            switch (side) {
                case 0: return glm::dvec2(-L + 2 * L * f, -L);
                case 1: return glm::dvec2(L, -L + 2 * L * f);
                case 2: return glm::dvec2(L - 2 * L * f, L);
                default: return glm::dvec2(-L, L - 2 * L * f);
            }
        };
        const glm::vec3 centre(float(rng.uniform(-0.9, 0.9) * L), float(rng.uniform(-0.9, 0.9) * L), z());
        std::vector<glm::vec3> ring;
        for (const double t : s) {
            const glm::dvec2 q = boundary(t);
            ring.push_back({float(q.x), float(q.y), z()});
        }
        for (std::size_t i = 0; i < ring.size(); ++i)
            add_triangle(c.mesh, centre, ring[i], ring[(i + 1) % ring.size()]);
    }
    return c;
}

struct Result {
    Stats stats;
    Framebuffer fb;
};

const glm::vec4 clear_colour{0.1f, 0.2f, 0.3f, 0.4f};

Result draw(const Case& c, Path path) {
    Pipeline p;
    p.lighting = false;
    p.projection = c.projection;
    p.options.path = path;
    p.options.cull = scanrast::CullMode::none;
    p.options.depth_test = false;
    p.options.shading = scanrast::Shading::flat;
    p.options.viewport = c.viewport;
    Result r{Stats{}, Framebuffer(c.width, c.height)};
    r.fb.clear(clear_colour, 0.75f);
    r.stats = scanrast::draw(r.fb, c.mesh, p);
    return r;
}

}  // namespace

TEST_CASE("property: random tilings cover every pixel exactly once, identically on both paths") {
    const std::uint64_t seed = 0x5eedb001;
    const double scale = test_scale();
    const std::uint64_t want = std::uint64_t(std::max(2000.0, 3.0e6 * scale));  // triangles
    Rng rng(seed);
    std::uint64_t triangles = 0, clipped = 0, cases = 0;
    int failures = 0;
    const Rgba8 clear = scanrast::to_rgba8(clear_colour);
    while (triangles < want && failures < 3) {
        const int kind = int(cases % 2);
        const Case c = make_case(rng, kind);
        const Result ref = draw(c, Path::reference), fast = draw(c, Path::fast);
        const std::uint64_t pixels = std::uint64_t(c.viewport.width) * std::uint64_t(c.viewport.height);
        int unwritten = 0, canary = 0, differ = 0;
        for (int y = 0; y < c.height; ++y)
            for (int x = 0; x < c.width; ++x) {
                const bool inside = x >= c.viewport.x && x < c.viewport.x + c.viewport.width && y >= c.viewport.y &&
                                    y < c.viewport.y + c.viewport.height;
                const Rgba8 a = ref.fb.colour(x, y), b = fast.fb.colour(x, y);
                differ += !(a == b);
                if (inside)
                    unwritten += (a == clear) + (b == clear);
                else
                    canary += !(a == clear) + !(b == clear);
            }
        const bool ok = ref.stats.fragments_shaded == pixels && fast.stats.fragments_shaded == pixels &&
                        unwritten == 0 && canary == 0 && differ == 0 && ref.stats == fast.stats &&
                        ref.stats.dropped_non_finite == 0 &&
                        ref.stats.outside + ref.stats.degenerate + ref.stats.rasterized == ref.stats.triangles_in;
        if (!ok) {
            ++failures;
            INFO("seed " << hex(seed) << ", case " << cases << " (" << (kind == 0 ? "grid" : "fan") << ", viewport "
                         << c.viewport.width << " x " << c.viewport.height << ", " << c.mesh.triangle_count()
                         << " triangles)");
            CHECK(ref.stats.fragments_shaded == pixels);
            CHECK(fast.stats.fragments_shaded == pixels);
            CHECK(unwritten == 0);
            CHECK(canary == 0);
            CHECK(differ == 0);
            CHECK(ref.stats == fast.stats);
        }
        triangles += c.mesh.triangle_count();
        clipped += ref.stats.clipped;
        ++cases;
    }
    MESSAGE("seed " << hex(seed) << ": " << cases << " tilings, " << triangles << " triangles on each path (" << clipped
                    << " clipped), scale " << scale);
    CHECK(failures == 0);
    CHECK(triangles >= want);
    CHECK(clipped > triangles / 200);
}
