// User programs (program.hpp) on both paths: coverage identical to the
// reference, varyings of each qualifier, discard, exact derivatives,
// primitive index and facing, blend modes, colour masks, every format and
// views over the caller's memory, blending the same for any thread count.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <scanrast/scanrast.hpp>

#include "support/check.hpp"
#include "support/random.hpp"

struct VariedUniforms {
    glm::mat4 mvp{1.0f};
    float alpha = 1.0f;
    float discard_above = 2.0f;  // no discard
};
struct ProbeUniforms {
    glm::mat4 mvp{1.0f};
    bool visibility_first = false;    // Probe::visibility_first
    std::uint64_t* shaded = nullptr;  // fragments shaded (active lanes), one thread only
};

#define SCANRAST_PROGRAM Varied
#define SCANRAST_PROGRAM_FILE "programs/varied.hpp"
#include <scanrast/program_passes.hpp>
#define SCANRAST_PROGRAM Probe
#define SCANRAST_PROGRAM_FILE "programs/probe.hpp"
#include <scanrast/program_passes.hpp>
#define SCANRAST_PROGRAM Textured
#define SCANRAST_PROGRAM_FILE "scanrast/programs/textured.hpp"  // the library's
#include <scanrast/program_passes.hpp>

using namespace scanrast;

namespace {

// A quad in the z = 0 plane with texture coordinates (0..1 across it) and
// a red channel per vertex, seen by a perspective camera at angle `tilt`
// and distance `distance` (under 0.5 it crosses the near plane).
Mesh test_quad() {
    Mesh m = quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m.colours = {{0.1f, 0, 0}, {0.4f, 0, 0}, {0.7f, 0, 0}, {1.0f, 0, 0}};
    return m;
}
glm::mat4 camera(int width, int height, float tilt, float distance) {
    return glm::perspective(glm::radians(45.0f), float(width) / float(height), 0.1f, 10.0f) *
           glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -distance)) *
           glm::rotate(glm::mat4(1.0f), tilt, glm::vec3(1, 0.3f, 0));
}

// The largest channel difference between two images (in bytes), and the
// pixels covered in one and not the other (alpha 0 marks uncovered).
struct Diff {
    int max = 0;
    int coverage = 0;
};
template <class P> Diff compare(const BasicFramebuffer<P>& a, const BasicFramebuffer<P>& b) {
    Diff d;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const glm::vec4 p = a.read(x, y), q = b.read(x, y);
            for (int c = 0; c < 4; ++c) d.max = std::max(d.max, int(std::lround(std::abs(p[c] - q[c]) * 255.0f)));
            d.coverage += (p.a == 0.0f) != (q.a == 0.0f);
        }
    return d;
}

// A pipeline's draw of `mesh` on both paths into w x h framebuffers cleared
// to transparent black: checks the Stats are the same, returns the
// reference's Stats and how the images differ.
struct BothPaths {
    Stats reference;
    Diff diff;
};
BothPaths draw_both_paths(const Mesh& mesh, Pipeline p, int w, int h) {
    Framebuffer ref(w, h), fast(w, h);
    ref.clear({0, 0, 0, 0});
    fast.clear({0, 0, 0, 0});
    p.options.path = Path::reference;
    const Stats sr = draw(ref, mesh, p);
    p.options.path = Path::fast;
    CHECK(draw(fast, mesh, p) == sr);
    return {sr, compare(ref, fast)};
}

}  // namespace

TEST_CASE("a program covers the reference's pixels on the fast path, varyings within 1/255") {
    const Mesh m = test_quad();
    for (const float distance : {2.0f, 0.45f, 0.25f})  // the last two clip at the near plane
        for (const float tilt : {0.3f, 1.0f, 1.45f, 2.6f})
            for (const Interpolation interp : {Interpolation::perspective, Interpolation::screen_linear}) {
                CAPTURE(distance);
                CAPTURE(tilt);
                VariedUniforms u;
                u.mvp = camera(97, 61, tilt, distance);
                u.discard_above = 0.8f;
                Options o;
                o.cull = CullMode::none;
                o.interpolation = interp;
                Framebuffer ref(97, 61), fast(97, 61);
                ref.clear({0, 0, 0, 0});
                fast.clear({0, 0, 0, 0});
                o.path = Path::reference;
                const Stats sr = draw(ref, m, u, o);
                o.path = Path::fast;
                const Stats sf = draw(fast, m, u, o);
                CHECK(sr == sf);
                CHECK(sr.fragments_passed > 0);
                if (distance == 2.0f) CHECK(sr.fragments_passed < sr.fragments_shaded);  // some discarded
                const Diff d = compare(ref, fast);
                CHECK(d.coverage == 0);
                CHECK(d.max <= 1);
            }
}

TEST_CASE("varyings: smooth is perspective-correct, noperspective linear in the window, flat the last vertex's") {
    // u goes to both a smooth and a noperspective varying: on a tilted quad
    // they differ, unless the draw interpolates screen-linearly.
    const Mesh m = test_quad();
    std::vector<float> provoking;  // the red of each triangle's last vertex
    for (std::size_t i = 2; i < m.indices.size(); i += 3) provoking.push_back(m.colours[m.indices[i]].r);
    VariedUniforms u;
    u.mvp = camera(48, 48, 1.2f, 2.0f);
    for (const Interpolation interp : {Interpolation::perspective, Interpolation::screen_linear})
        for (const Path path : {Path::reference, Path::fast}) {
            Options o;
            o.path = path;
            o.cull = CullMode::none;
            o.interpolation = interp;
            FramebufferF fb(48, 48);
            fb.clear({0, 0, 0, 0});
            draw(fb, m, u, o);
            int covered = 0, flat_ok = 0;
            float most = 0;
            for (int y = 0; y < 48; ++y)
                for (int x = 0; x < 48; ++x) {
                    const glm::vec4 c = fb.read(x, y);
                    if (c.a == 0.0f) continue;
                    ++covered;
                    flat_ok += std::find(provoking.begin(), provoking.end(), c.b) != provoking.end();
                    most = std::max(most, std::abs(c.r - c.g));  // u smooth against v = u noperspective
                }
            CHECK(covered > 200);
            CHECK(flat_ok == covered);
            if (interp == Interpolation::perspective)
                CHECK(most > 0.02f);
            else
                CHECK(most <= 1e-5f);
        }
}

TEST_CASE("ddx and ddy of a smooth varying on a perspective quad match the closed form") {
    // u = (x + 1) / 2 on the quad (z = 0 plane). At a pixel centre, the
    // closed form: the eye ray through it meets the plane at model x, so
    // u(px, py) is a ratio of planes in the window position; its exact
    // derivative is taken from the inverse matrix in double by the quotient
    // rule (central differences of the exact function, h = 1e-3 pixel).
    const int w = 120, h = 90;
    const Mesh m = test_quad();
    ProbeUniforms u;
    u.mvp = camera(w, h, 1.1f, 2.2f);
    const glm::dmat4 inv = glm::inverse(glm::dmat4(u.mvp));
    const auto u_at = [&](double px, double py) {
        const glm::dvec2 ndc{px / w * 2 - 1, py / h * 2 - 1};
        glm::dvec4 a = inv * glm::dvec4(ndc, -1, 1), b = inv * glm::dvec4(ndc, 1, 1);
        a /= a.w, b /= b.w;
        const double t = a.z / (a.z - b.z);  // where the ray meets z = 0
        return (a.x + t * (b.x - a.x) + 1) / 2;
    };
    for (const Path path : {Path::reference, Path::fast}) {
        CAPTURE(int(path));
        Options o;
        o.path = path;
        o.cull = CullMode::none;
        FramebufferF fb(w, h);
        fb.clear({0, 0, 0, -1});
        draw(fb, m, u, o);
        int checked = 0;
        double worst = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const glm::vec4 c = fb.read(x, y);
                if (c.a < 0) continue;
                const double cx = x + 0.5, cy = y + 0.5, d = 1e-3;
                const double dx = (u_at(cx + d, cy) - u_at(cx - d, cy)) / (2 * d);
                const double dy = (u_at(cx, cy + d) - u_at(cx, cy - d)) / (2 * d);
                const double scale = std::max(std::abs(dx), std::abs(dy));
                worst = std::max({worst, std::abs(c.g - dx) / scale, std::abs(c.b - dy) / scale});
                CHECK(std::abs(c.r - u_at(cx, cy)) <= 1e-4);
                ++checked;
            }
        CHECK(checked > 2000);
        CHECK(worst <= 2e-3);
    }
}

TEST_CASE("a fragment sees its triangle's index in the draw and whether it faces the viewer") {
    // Two triangles side by side: the first counter-clockwise, the second clockwise.
    Mesh m;
    m.positions = {{-0.9f, -0.5f, 0}, {-0.1f, -0.5f, 0}, {-0.5f, 0.5f, 0},
                   {0.1f, -0.5f, 0},  {0.5f, 0.5f, 0},   {0.9f, -0.5f, 0}};
    m.indices = {0, 1, 2, 3, 4, 5};
    ProbeUniforms u;
    for (const FrontFace front : {FrontFace::ccw, FrontFace::cw})
        for (const Path path : {Path::reference, Path::fast}) {
            Options o;
            o.path = path;
            o.cull = CullMode::none;
            o.front_face = front;
            FramebufferF fb(64, 32);
            fb.clear({0, 0, 0, -1});
            draw(fb, m, u, o);
            const float first = fb.read(16, 14).a, second = fb.read(48, 14).a;
            CHECK(first == (front == FrontFace::ccw ? 1000.0f : 0.0f));
            CHECK(second == (front == FrontFace::cw ? 1001.0f : 1.0f));
        }
}

TEST_CASE("visibility first: each pixel shaded once, the image, depth and counts of shading every fragment") {
    // Random overlapping triangles inside the view volume (no clipping),
    // both facings, drawn by Probe (which writes its varying, derivatives,
    // primitive and facing) fragment by fragment and visibility first.
    const unsigned seed = 20261224;
    CAPTURE(seed);
    std::mt19937 rng(seed);
    Mesh m;
    for (int i = 0; i < 300; ++i) {
        for (int k = 0; k < 3; ++k) {
            m.positions.push_back({float(test_support::rand_real(rng, -1.0, 1.0)), float(test_support::rand_real(rng, -1.0, 1.0)),
                                   float(test_support::rand_real(rng, -0.9, 0.9))});
            m.texcoords.push_back({float(test_support::rand_real(rng, 0.0, 4.0)), 0.0f});
        }
        for (int k = 0; k < 3; ++k) m.indices.push_back(std::uint32_t(3 * i + k));
    }
    // A w per vertex: perspective-correct interpolation sees different q's.
    ProbeUniforms u;
    u.mvp = glm::perspective(glm::radians(50.0f), 1.0f, 0.5f, 10.0f) * glm::translate(glm::mat4(1.0f), {0, 0, -3.0f});
    for (const bool depth_test : {true, false})
        for (const BlendMode blend : {BlendMode::none, BlendMode::additive}) {
            CAPTURE(depth_test);
            CAPTURE(int(blend));
            Options o;
            o.path = Path::fast;
            o.threads = 1;
            o.cull = CullMode::none;
            o.depth_test = depth_test;
            o.blend = blend;
            FramebufferF fb[2] = {FramebufferF(97, 83), FramebufferF(97, 83)};
            std::uint64_t shaded[2] = {0, 0};
            Stats stats[2];
            for (int k = 0; k < 2; ++k) {
                fb[k].clear({0, 0, 0, -1});
                u.visibility_first = k == 1;
                u.shaded = &shaded[k];
                stats[k] = draw(fb[k], m, u, o);
            }
            CHECK(stats[1].fragments_shaded == stats[0].fragments_shaded);
            CHECK(stats[1].fragments_passed == stats[0].fragments_passed);
            int covered = 0, differs = 0;
            for (int y = 0; y < 83; ++y)
                for (int x = 0; x < 97; ++x) {
                    const glm::vec4 a = fb[0].read(x, y), b = fb[1].read(x, y);
                    covered += a.a >= 0.0f;
                    // The same triangle shows, its values within float rounding.
                    differs += a.a != b.a || std::abs(a.r - b.r) > 1e-5f * (1.0f + std::abs(a.r)) ||
                               std::abs(a.g - b.g) > 1e-4f * (1.0f + std::abs(a.g)) ||
                               std::abs(a.b - b.b) > 1e-4f * (1.0f + std::abs(a.b)) ||
                               fb[0].depth(x, y) != fb[1].depth(x, y);
                }
            CHECK(covered > 5000);
            CHECK(differs == 0);
            // Fragment by fragment every passing fragment is shaded; visibility
            // first (unblended only) each covered pixel once.
            CHECK(shaded[0] == stats[0].fragments_passed);
            if (blend == BlendMode::none) {
                CHECK(shaded[1] == std::uint64_t(covered));
                CHECK(shaded[1] * 2 < shaded[0]);
            } else {
                CHECK(shaded[1] == shaded[0]);
            }
        }
}

TEST_CASE("Options::shading flat makes a shading_from_options program's varyings flat, derivatives 0") {
    const Mesh m = test_quad();
    std::vector<float> provoking;  // u of each triangle's last vertex
    for (std::size_t i = 2; i < m.indices.size(); i += 3) provoking.push_back(m.texcoords[m.indices[i]].x);
    ProbeUniforms u;
    u.mvp = camera(40, 40, 0.8f, 2.0f);
    for (const Path path : {Path::reference, Path::fast})
        for (const Shading shading : {Shading::flat, Shading::gouraud}) {
            CAPTURE(int(path));
            CAPTURE(int(shading));
            Options o;
            o.path = path;
            o.cull = CullMode::none;
            o.shading = shading;
            FramebufferF fb(40, 40);
            fb.clear({0, 0, 0, -1});
            draw(fb, m, u, o);
            int covered = 0, flat = 0, zero_derivatives = 0;
            for (int y = 0; y < 40; ++y)
                for (int x = 0; x < 40; ++x) {
                    const glm::vec4 c = fb.read(x, y);
                    if (c.a < 0.0f) continue;
                    ++covered;
                    const auto tri = std::size_t(std::lround(c.a - 1000.0f));
                    flat += tri < provoking.size() && c.r == provoking[tri];
                    zero_derivatives += c.g == 0.0f && c.b == 0.0f;
                }
            CHECK(covered > 300);
            if (shading == Shading::flat) {
                CHECK(flat == covered);
                CHECK(zero_derivatives == covered);
            } else {
                CHECK(flat < covered / 2);
                CHECK(zero_derivatives == 0);
            }
        }
}

TEST_CASE("a discarded fragment writes neither colour nor depth") {
    const Mesh m = test_quad();
    VariedUniforms front;
    front.mvp = camera(64, 64, 0.0f, 2.0f);
    front.discard_above = 0.5f;  // the right half of the quad is discarded
    VariedUniforms behind = front;
    behind.mvp = camera(64, 64, 0.0f, 2.5f);
    behind.discard_above = 2.0f;
    for (const Path path : {Path::reference, Path::fast}) {
        Options o;
        o.path = path;
        FramebufferF fb(64, 64);
        fb.clear({0, 0, 0, 0});
        draw(fb, m, front, o);
        draw(fb, m, behind, o);  // farther: shows only where the first was discarded
        const glm::vec4 left = fb.read(24, 32), right = fb.read(40, 32);
        CHECK(left.r < 0.5f);
        CHECK(right.r >= 0.5f);
        CHECK(fb.depth(40, 32) > fb.depth(24, 32));
    }
}

namespace {
// Layers of one colour each drawn over a cleared pixel with `mode`: the
// exact blend of blend.hpp in float, rounded once to 8 bits (by hand).
glm::vec4 exact_stack(BlendMode mode, glm::vec4 dst, const std::vector<glm::vec4>& layers) {
    for (const glm::vec4& s : layers) {
        const glm::vec4 c = glm::clamp(blend(mode, glm::clamp(s, 0.0f, 1.0f), dst), 0.0f, 1.0f);
        for (int i = 0; i < 4; ++i) dst[i] = std::nearbyint(c[i] * 255.0f) / 255.0f;  // stored in 8 bits, half to even
    }
    return dst;
}
}  // namespace

TEST_CASE("blend modes and colour masks on every format: fast path as the reference, stacks as computed by hand") {
    const Mesh m = test_quad();
    const glm::vec4 clear{0.25f, 0.5f, 0.75f, 1.0f};
    std::mt19937 rng(1234);
    for (const BlendMode mode :
         {BlendMode::none, BlendMode::alpha, BlendMode::premultiplied, BlendMode::additive, BlendMode::multiply})
        for (const bool masked : {false, true}) {
            CAPTURE(blend_name(mode));
            CAPTURE(masked);
            Options o;
            o.blend = mode;
            o.depth_test = false;
            o.cull = CullMode::none;
            if (masked) o.colour_mask = {true, false, true, false};
            std::vector<VariedUniforms> layers(6);
            for (VariedUniforms& l : layers) {
                l.mvp = camera(40, 30, std::uniform_real_distribution<float>(0.0f, 0.6f)(rng), 2.0f);
                l.alpha = std::uniform_real_distribution<float>(0.1f, 0.9f)(rng);
            }
            const auto render = [&]<class P>(BasicFramebuffer<P>& fb, Path path) {
                fb.clear(clear);
                o.path = path;
                for (const VariedUniforms& l : layers) draw(fb, m, l, o);
            };
            Framebuffer a(40, 30), b(40, 30);
            FramebufferBgra8 c(40, 30);
            FramebufferF fa(40, 30), fbf(40, 30);
            render(a, Path::reference);
            render(b, Path::fast);
            render(c, Path::fast);
            render(fa, Path::reference);
            render(fbf, Path::fast);
            CHECK(compare(a, b).max <= 1);
            int bgra_differs = 0;
            float float_differs = 0;
            for (int y = 0; y < 30; ++y)
                for (int x = 0; x < 40; ++x) {
                    const Rgba8 p = b.colour(x, y);
                    const Bgra8 q = c.colour(x, y);
                    bgra_differs += p.r != q.r || p.g != q.g || p.b != q.b || p.a != q.a;
                    float_differs = std::max(float_differs, glm::length(fa.read(x, y) - fbf.read(x, y)));
                }
            CHECK(bgra_differs == 0);       // the same bytes, in another order
            CHECK(float_differs <= 1e-5f);  // float targets: within float rounding
            if (masked) {
                const glm::vec4 p = a.read(20, 15);
                CHECK(p.g == doctest::Approx(0.5f).epsilon(0.003));  // masked off: as cleared
            }
        }
    // A stack of known colours over one pixel, against the exact answer by hand.
    for (const BlendMode mode :
         {BlendMode::alpha, BlendMode::premultiplied, BlendMode::additive, BlendMode::multiply}) {
        CAPTURE(blend_name(mode));
        std::vector<glm::vec4> colours;
        std::vector<VariedUniforms> layers;
        for (int i = 0; i < 8; ++i) {
            VariedUniforms l;  // the quad fills the view: texcoords give the colour at the centre
            l.mvp = glm::scale(glm::mat4(1.0f), glm::vec3(4.0f));
            l.alpha = 0.1f + 0.1f * float(i);
            layers.push_back(l);
        }
        for (const Path path : {Path::reference, Path::fast}) {
            Framebuffer fb(8, 8);
            fb.clear(clear);
            Options o;
            o.path = path;
            o.blend = mode;
            o.depth_test = false;
            o.cull = CullMode::none;
            for (const VariedUniforms& l : layers) draw(fb, m, l, o);
            // The varyings at pixel (4, 4): u, v at the centre of the 8 x 8 view of the quad.
            FramebufferF probe(8, 8);
            probe.clear({0, 0, 0, 0});
            Options po = o;
            po.blend = BlendMode::none;
            draw(probe, m, layers[0], po);
            const glm::vec4 src = probe.read(4, 4);
            colours.clear();
            for (const VariedUniforms& l : layers) colours.push_back({src.r, src.g, src.b, l.alpha});
            const glm::vec4 want = exact_stack(mode, load_colour(to_rgba8(clear)), colours);
            CHECK_NEAR4(fb.read(4, 4), want, 0.5 / 255.0);
        }
    }
}

TEST_CASE("blending is the same for 1, 2, 3 and 8 threads, in submission order across bands and draws") {
    Mesh m = test_quad();
    std::vector<VariedUniforms> layers(12);
    std::mt19937 rng(99);
    for (VariedUniforms& l : layers) {
        l.mvp = camera(300, 200, std::uniform_real_distribution<float>(0.0f, 2.5f)(rng), 1.5f);
        l.alpha = 0.3f;
    }
    std::vector<Rgba8> first;
    for (const int threads : {1, 2, 3, 8}) {
        Renderer r(threads);
        Framebuffer fb(300, 200);
        r.clear({0, 0, 0, 1});
        Options o;
        o.threads = threads;
        o.blend = BlendMode::alpha;
        o.depth_test = false;
        o.cull = CullMode::none;
        for (const VariedUniforms& l : layers) r.draw(m, l, o);
        r.flush(fb);
        const auto px = fb.colour_pixels();
        if (first.empty())
            first.assign(px.begin(), px.end());
        else
            CHECK(std::memcmp(first.data(), px.data(), first.size() * sizeof(Rgba8)) == 0);
    }
}

TEST_CASE("a view over the caller's memory with an odd row stride: drawn in place, guard bytes untouched") {
    const Mesh m = test_quad();
    VariedUniforms u;
    u.mvp = camera(37, 23, 0.7f, 2.0f);
    u.alpha = 0.6f;
    for (const PixelFormat format : {PixelFormat::rgba8, PixelFormat::bgra8, PixelFormat::rgba32f})
        for (const Path path : {Path::reference, Path::fast}) {
            CAPTURE(format_name(format));
            const int w = 37, h = 23, bytes = pixel_bytes(format);
            const std::ptrdiff_t stride = std::ptrdiff_t(w) * bytes + 5, depth_stride = w * 4 + 3;
            const std::size_t guard = 64;
            std::vector<std::byte> colour(guard + std::size_t(stride) * h + guard, std::byte{0xa5});
            std::vector<std::byte> depth(guard + 1 + std::size_t(depth_stride) * h + guard, std::byte{0x5a});
            FramebufferView view{{colour.data() + guard, w, h, stride, format},
                                 {depth.data() + guard + 1, w, h, depth_stride}};
            view.clear({0.1f, 0.2f, 0.3f, 1.0f});
            // The bytes between rows are left as they are, like the guards.
            Options o;
            o.path = path;
            o.blend = BlendMode::alpha;
            o.cull = CullMode::none;
            const Stats s = draw(view, m, u, o);
            CHECK(s.fragments_passed > 0);
            for (std::size_t i = 0; i < guard; ++i) {
                CHECK(colour[i] == std::byte{0xa5});
                CHECK(colour[colour.size() - 1 - i] == std::byte{0xa5});
                CHECK(depth[i] == std::byte{0x5a});
                CHECK(depth[depth.size() - 1 - i] == std::byte{0x5a});
            }
            for (int r = 0; r < h; ++r)
                for (std::ptrdiff_t i = std::ptrdiff_t(w) * bytes; i < stride; ++i)
                    CHECK(colour[guard + std::size_t(r * stride + i)] == std::byte{0xa5});
            // The same as an owned framebuffer of that format.
            const auto same_as_owned = [&]<class P>(BasicFramebuffer<P>& fb) {
                fb.clear({0.1f, 0.2f, 0.3f, 1.0f});
                draw(fb, m, u, o);
                int differs = 0;
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) differs += glm::length(fb.read(x, y) - view.colour.read(x, y)) > 1e-6f;
                CHECK(differs == 0);
            };
            if (format == PixelFormat::rgba8) {
                Framebuffer fb(w, h);
                same_as_owned(fb);
            } else if (format == PixelFormat::bgra8) {
                FramebufferBgra8 fb(w, h);
                same_as_owned(fb);
            } else {
                FramebufferF fb(w, h);
                same_as_owned(fb);
            }
        }
}

TEST_CASE("texture sampling in a program: the fast path's lanes sample as the reference, every filter and wrap") {
    // A receding quad (minified far away, magnified near), its coordinates
    // scaled past [0, 1] so that every wrap mode shows, over an odd-sized
    // mip-mapped texture of random texels.
    const unsigned seed = 20261222;
    CAPTURE(seed);
    std::mt19937 rng(seed);
    // Odd sizes, and powers of two (whose repeat the lanes reduce by a mask),
    // translucent and opaque (whose alpha they do not unpack).
    for (const glm::ivec2 size : {glm::ivec2(37, 23), glm::ivec2(32, 16)}) {
    const int tw = size.x, th = size.y;
    CAPTURE(tw);
    std::vector<Rgba8> texels(std::size_t(tw * th));
    for (Rgba8& t : texels)
        t = {std::uint8_t(rng() & 255u), std::uint8_t(rng() & 255u), std::uint8_t(rng() & 255u),
             std::uint8_t(tw == 32 ? 255u : rng() & 255u)};
    const Texture tex(tw, th, texels);
    const Mesh m = test_quad();
    TexturedUniforms u;
    u.texture = &tex;
    u.scale = 2.5f;
    u.mvp = glm::perspective(glm::radians(60.0f), 1.0f, 0.1f, 20.0f) * glm::translate(glm::mat4(1.0f), {0, 0, -1.2f}) *
            glm::rotate(glm::mat4(1.0f), -1.25f, glm::vec3(1, 0, 0)) * glm::scale(glm::mat4(1.0f), glm::vec3(2.0f));
    for (const Filter min :
         {Filter::nearest, Filter::linear, Filter::nearest_mipmap_nearest, Filter::linear_mipmap_nearest,
          Filter::nearest_mipmap_linear, Filter::linear_mipmap_linear})
        for (const Filter mag : {Filter::nearest, Filter::linear})
            for (const Wrap wrap : {Wrap::repeat, Wrap::clamp_to_edge, Wrap::mirrored_repeat, Wrap::clamp_to_border}) {
                CAPTURE(filter_name(min));
                CAPTURE(filter_name(mag));
                CAPTURE(wrap_name(wrap));
                u.sampler = {.min_filter = min,
                             .mag_filter = mag,
                             .wrap_s = wrap,
                             .wrap_t = wrap,
                             .border_colour = {1.0f, 0.0f, 0.5f, 1.0f}};
                Options o;
                o.cull = CullMode::none;
                Framebuffer ref(64, 64), fast(64, 64);
                ref.clear({0, 0, 0, 0});
                fast.clear({0, 0, 0, 0});
                o.path = Path::reference;
                draw(ref, m, u, o);
                o.path = Path::fast;
                draw(fast, m, u, o);
                int covered = 0, off = 0, far_off = 0;
                for (int y = 0; y < 64; ++y)
                    for (int x = 0; x < 64; ++x) {
                        const glm::vec4 p = ref.read(x, y), q = fast.read(x, y);
                        if (p.a == 0.0f && q.a == 0.0f) continue;
                        ++covered;
                        int most = 0;
                        for (int c = 0; c < 4; ++c)
                            most = std::max(most, int(std::lround(std::abs(p[c] - q[c]) * 255.0f)));
                        off += most > 1;
                        far_off += most > 64;
                    }
                CHECK(covered > 1500);
                // The footprint in float against the reference's double moves a
                // mip level or a nearest texel at a few pixels on their boundaries.
                CHECK(off * 200 <= covered);
                if (min == Filter::linear || min == Filter::nearest || min == Filter::linear_mipmap_linear)
                    CHECK(far_off * 500 <= covered);
            }
    }
}

TEST_CASE("the library's textured program without a texture draws opaque black on both paths") {
    Mesh m = quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    TexturedUniforms u;  // texture null
    for (const Path path : {Path::reference, Path::fast}) {
        CAPTURE(int(path));
        Options o;
        o.path = path;
        Framebuffer fb(16, 16);
        fb.clear({0.5f, 0.5f, 0.5f, 0.0f});
        CHECK(draw(fb, m, u, o).fragments_passed == 256u);
        int wrong = 0;
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) wrong += fb.read(x, y) != glm::vec4(0, 0, 0, 1);
        CHECK(wrong == 0);
    }
}

TEST_CASE("the built-in lighting's diffuse texture: GL_MODULATE, the alpha test, both paths alike") {
    // An 8 x 8 texture over a quad filling an 8 x 8 framebuffer (clip space =
    // the quad's plane): with nearest sampling pixel (x, y) is texel (x, y),
    // so unlit its colour is the material's diffuse times that texel.
    const int n = 8;
    std::vector<Rgba8> texels(std::size_t(n * n));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            texels[std::size_t(j * n + i)] = {std::uint8_t(30 * i), std::uint8_t(255 - 20 * j), std::uint8_t(i * j),
                                              std::uint8_t((i + j) % 2 ? 255 : 0)};
    const Texture tex(n, n, texels);
    Mesh m = quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    m.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    Pipeline p;
    p.lighting = false;
    p.material.diffuse = {0.5f, 1.0f, 0.25f};
    p.texture = &tex;
    p.sampler.min_filter = p.sampler.mag_filter = Filter::nearest;
    for (const Path path : {Path::reference, Path::fast}) {
        CAPTURE(int(path));
        p.options.path = path;
        p.alpha_cutoff = 0.0f;
        Framebuffer fb(n, n);
        fb.clear({0, 0, 0, 0});
        const Stats s = draw(fb, m, p);
        CHECK(s.fragments_passed == std::uint64_t(n * n));
        int off = 0;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const glm::vec4 t = tex.texel(0, x, y), c = fb.read(x, y);
                const glm::vec4 want(0.5f * t.r, t.g, 0.25f * t.b, t.a);
                for (int k = 0; k < 4; ++k) off += std::abs(c[k] - want[k]) > 0.6f / 255.0f;
            }
        CHECK(off == 0);
        // The alpha test: the texels of alpha 0 are discarded, colour and depth untouched.
        p.alpha_cutoff = 0.5f;
        fb.clear({0.2f, 0.2f, 0.2f, 1.0f}, 1.0f);
        CHECK(draw(fb, m, p).fragments_passed == std::uint64_t(n * n / 2));
        int kept = 0, wrong = 0;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const bool opaque = (x + y) % 2 != 0;
                kept += opaque;
                wrong += opaque != (fb.depth(x, y) < 1.0f);
                if (!opaque) wrong += std::abs(fb.read(x, y).r - 0.2f) > 0.5f / 255.0f;
            }
        CHECK(kept == n * n / 2);
        CHECK(wrong == 0);
    }

    // Lit, trilinear, on a receding quad: per vertex (flat and Gouraud) and
    // per pixel, the fast path covers the reference's pixels, colours within 1/255.
    const Texture big(37, 23, [] {
        std::mt19937 rng(20261224);
        std::vector<Rgba8> t(37 * 23);
        for (Rgba8& c : t) c = {std::uint8_t(rng() & 255u), std::uint8_t(rng() & 255u), std::uint8_t(rng() & 255u), 255};
        return t;
    }());
    Mesh lit = m;
    lit.normals.assign(4, glm::vec3(0, 0, 1));
    lit.texcoords = {{0, 0}, {3, 0}, {3, 3}, {0, 3}};
    Pipeline q;
    q.projection = camera(1, 1, -1.1f, 2.0f);
    q.lights.push_back(point_light({1, 2, 3}, glm::vec3(1.0f)));
    q.material = materials::brass;
    q.texture = &big;
    q.sampler.min_filter = Filter::linear_mipmap_linear;
    for (const Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
        CAPTURE(int(shading));
        q.options.shading = shading;
        const BothPaths b = draw_both_paths(lit, q, 80, 80);
        CHECK(b.reference.fragments_passed > 2000);
        CHECK(b.diff.coverage == 0);
        CHECK(b.diff.max <= 1);
    }

    // A texture needs texture coordinates, a finite cutoff and a valid
    // sampler: the same errors on both paths.
    Mesh bare = quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    for (const Path path : {Path::reference, Path::fast}) {
        p.options.path = path;
        Framebuffer fb(n, n);
        CHECK_THROWS_WITH_AS(draw(fb, bare, p),
                             doctest::Contains("Pipeline::texture is set but the mesh has no texture coordinates"),
                             scanrast::error);
        Pipeline bad = p;
        bad.alpha_cutoff = std::nanf("");
        CHECK_THROWS_WITH_AS(draw(fb, m, bad), doctest::Contains("alpha_cutoff"), scanrast::error);
        bad = p;
        bad.sampler.min_lod = 2.0f, bad.sampler.max_lod = 1.0f;
        CHECK_THROWS_WITH_AS(draw(fb, m, bad), doctest::Contains("min_lod"), scanrast::error);
    }

    // NaN and huge texture coordinates at a vertex (so NaN or huge
    // derivatives): both paths sample them as documented (texture.hpp), the
    // same texels. (An infinite one interpolates to infinities or NaN, in
    // float planes on one path and in double on the other: which of the two
    // a pixel gets may differ.)
    for (const glm::vec2 odd : {glm::vec2(std::nanf(""), 0.5f), glm::vec2(3e38f, 1e30f), glm::vec2(-2e7f, 5e6f)}) {
        Mesh weird = lit;
        weird.texcoords[2] = odd;
        CAPTURE(odd.x);
        for (const Wrap wrap : {Wrap::repeat, Wrap::clamp_to_edge, Wrap::mirrored_repeat, Wrap::clamp_to_border}) {
            CAPTURE(wrap_name(wrap));
            q.sampler.wrap_s = q.sampler.wrap_t = wrap;
            q.options.shading = Shading::gouraud;
            const Diff d = draw_both_paths(weird, q, 40, 40).diff;
            CHECK(d.coverage == 0);
            CHECK(d.max <= 1);
        }
    }
}
