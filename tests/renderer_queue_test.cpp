// Renderer's queue: clears and draws run in the order they were queued, on
// every thread count, as the same sequence does on the reference; the
// options a Renderer cannot honour are refused; a temporary mesh does not
// bind.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <variant>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <scanrast/scanrast.hpp>

namespace {

using scanrast::Framebuffer;
using scanrast::Mesh;
using scanrast::Pipeline;
using scanrast::Renderer;

// A draw keeps a Mesh pointer until flush(): a temporary must not bind. (In
// a concept, so that the deleted overload makes the requirement false
// rather than the program ill-formed.)
template <class R>
concept draws_temporary_mesh = requires(R& r, const Pipeline& p) {
    r.draw(scanrast::uv_sphere(8, 16), p);
};
template <class R>
concept draws_mesh = requires(R& r, const Mesh& m, const Pipeline& p) {
    r.draw(m, p);
};
static_assert(!draws_temporary_mesh<Renderer>);
static_assert(draws_mesh<Renderer>);

// A flat, unlit quad over [x0, x1] x [y0, y1] in NDC at depth z (NDC), in one colour.
Mesh quad(float x0, float y0, float x1, float y1, float z, glm::vec3 colour) {
    Mesh m;
    m.positions = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
    m.colours.assign(4, colour);
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

struct Clear {
    glm::vec4 colour;
    float depth;
};
struct Draw {
    const Mesh* mesh;
    scanrast::DepthFunc func = scanrast::DepthFunc::less;
};
using Op = std::variant<Clear, Draw>;

Pipeline unlit(scanrast::DepthFunc func, int threads, scanrast::Path path) {
    Pipeline p;
    p.lighting = false;
    p.options.cull = scanrast::CullMode::none;
    p.options.depth_func = func;
    p.options.threads = threads;
    p.options.path = path;
    return p;
}

// The sequence on the reference, op by op, into `fb`.
void run_reference(Framebuffer& fb, const std::vector<Op>& ops) {
    for (const Op& op : ops) {
        if (const Clear* c = std::get_if<Clear>(&op))
            fb.clear(c->colour, c->depth);
        else {
            const Draw& d = std::get<Draw>(op);
            scanrast::draw(fb, *d.mesh, unlit(d.func, 1, scanrast::Path::reference));
        }
    }
}

// The sequence queued on a Renderer of `threads` threads, one flush.
scanrast::Stats run_renderer(Framebuffer& fb, const std::vector<Op>& ops, int threads) {
    Renderer r(threads);
    for (const Op& op : ops) {
        if (const Clear* c = std::get_if<Clear>(&op))
            r.clear(c->colour, c->depth);
        else {
            const Draw& d = std::get<Draw>(op);
            r.draw(*d.mesh, unlit(d.func, threads, scanrast::Path::fast));
        }
    }
    return r.flush(fb);
}

int max_colour_difference(const Framebuffer& a, const Framebuffer& b) {
    int worst = 0;
    for (std::size_t i = 0; i < a.colour_pixels().size(); ++i) {
        const scanrast::Rgba8 p = a.colour_pixels()[i], q = b.colour_pixels()[i];
        worst = std::max({worst, std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b), std::abs(p.a - q.a)});
    }
    return worst;
}

bool same_depth(const Framebuffer& a, const Framebuffer& b) {
    return std::equal(a.depth_values().begin(), a.depth_values().end(), b.depth_values().begin(),
                      [](float x, float y) { return std::abs(x - y) <= 1e-6f; });
}

void check_sequence(const std::vector<Op>& ops, int width = 70, int height = 100) {
    Framebuffer ref(width, height);
    ref.clear({0.5f, 0.5f, 0.5f, 1.0f}, 1.0f);
    run_reference(ref, ops);
    for (const int threads : {1, 2, 3, 8}) {
        CAPTURE(threads);
        Framebuffer fast(width, height);
        fast.clear({0.5f, 0.5f, 0.5f, 1.0f}, 1.0f);
        run_renderer(fast, ops, threads);
        CHECK(max_colour_difference(fast, ref) == 0);  // flat colours: exact
        CHECK(same_depth(fast, ref));
    }
}

const glm::vec4 red{1, 0, 0, 1}, green{0, 1, 0, 1}, blue{0, 0, 1, 1}, black{0, 0, 0, 1};

}  // namespace

TEST_CASE("Renderer: a clear after a draw runs after it") {
    const Mesh red_quad = quad(-0.8f, -0.8f, 0.8f, 0.8f, 0.0f, {1, 0, 0});
    Framebuffer fb(64, 64);
    fb.clear(black);
    Renderer r(1);
    r.draw(red_quad, unlit(scanrast::DepthFunc::less, 1, scanrast::Path::fast));
    r.clear(green);
    r.flush(fb);
    CHECK(fb.colour(32, 32) == scanrast::to_rgba8(green));
    CHECK(fb.colour(0, 0) == scanrast::to_rgba8(green));
}

TEST_CASE("Renderer: clears and draws in queue order match the reference on 1, 2, 3 and 8 threads") {
    // Tall enough for several bands; the quads cross band borders.
    const Mesh a = quad(-0.9f, -0.7f, 0.5f, 0.9f, 0.2f, {1, 0, 0});
    const Mesh b = quad(-0.3f, -0.95f, 0.95f, 0.4f, -0.1f, {0, 0, 1});
    const Mesh far_quad = quad(-0.6f, -0.6f, 0.6f, 0.6f, 0.6f, {1, 1, 0});  // window depth 0.8
    SUBCASE("draw; clear; draw; clear") { check_sequence({Draw{&a}, Clear{green, 1.0f}, Draw{&b}, Clear{blue, 1.0f}}); }
    SUBCASE("draw; clear; draw") { check_sequence({Draw{&a}, Clear{green, 1.0f}, Draw{&b}}); }
    SUBCASE("several clears in a row, between draws") {
        check_sequence({Clear{red, 0.5f}, Clear{blue, 1.0f}, Draw{&a}, Clear{green, 1.0f}, Clear{black, 0.9f},
                        Clear{blue, 1.0f}, Draw{&b}, Draw{&far_quad}});
    }
    SUBCASE("clears of different depth, then a depth-tested draw") {
        // Cleared to 0.5 the far quad (0.8) fails LESS; cleared to 1 it passes.
        check_sequence({Clear{green, 0.5f}, Draw{&far_quad}, Clear{blue, 1.0f}, Draw{&far_quad}, Clear{red, 0.5f},
                        Draw{&far_quad}, Draw{&b}});
        check_sequence(
            {Clear{green, 0.9f}, Draw{&far_quad}, Clear{blue, 0.7f}, Draw{&far_quad, scanrast::DepthFunc::greater}});
    }
    SUBCASE("only clears") { check_sequence({Clear{red, 0.25f}, Clear{green, 0.75f}}); }
    SUBCASE("a clear first, as a frame starts") { check_sequence({Clear{black, 1.0f}, Draw{&a}, Draw{&b}}); }
}

TEST_CASE("Renderer: the queue is dropped with an error, clears included") {
    Mesh bad = quad(-0.5f, -0.5f, 0.5f, 0.5f, 0.0f, {1, 0, 0});
    bad.indices.back() = 99;
    Framebuffer fb(16, 16);
    fb.clear(black);
    const Framebuffer before = fb;
    Renderer r(2);
    r.clear(green);
    r.draw(bad, unlit(scanrast::DepthFunc::less, 2, scanrast::Path::fast));
    r.clear(blue);
    CHECK_THROWS_AS(r.flush(fb), scanrast::error);
    CHECK(std::equal(fb.colour_pixels().begin(), fb.colour_pixels().end(), before.colour_pixels().begin()));
    CHECK(r.flush(fb).triangles_in == 0);
    CHECK(fb.colour(3, 3) == before.colour(3, 3));
}

TEST_CASE("Renderer: options it cannot honour are refused, naming the option") {
    const Mesh m = quad(-0.5f, -0.5f, 0.5f, 0.5f, 0.0f, {1, 0, 0});
    Renderer r(2);
    CHECK_THROWS_WITH_AS(r.draw(m, unlit(scanrast::DepthFunc::less, 2, scanrast::Path::reference)),
                         doctest::Contains("Path::reference"), scanrast::error);
    CHECK_THROWS_WITH_AS(r.draw(m, unlit(scanrast::DepthFunc::less, 1, scanrast::Path::fast)),
                         doctest::Contains("Options::threads is 1 but this Renderer has 2 threads"), scanrast::error);
    CHECK_THROWS_AS(r.draw(m, unlit(scanrast::DepthFunc::less, -1, scanrast::Path::fast)), scanrast::error);
    CHECK_THROWS_AS(Renderer(-1), scanrast::error);
    // Refused draws queue nothing.
    Framebuffer fb(8, 8);
    CHECK(r.flush(fb).triangles_in == 0);
    // 0 means one per hardware thread, for the Renderer and the options alike.
    Renderer all(0);
    CHECK_NOTHROW(all.draw(m, unlit(scanrast::DepthFunc::less, 0, scanrast::Path::fast)));
    CHECK_NOTHROW(all.draw(m, unlit(scanrast::DepthFunc::less, all.threads(), scanrast::Path::fast)));
    CHECK(all.flush(fb).triangles_in == 4);
}

TEST_CASE("draw(): Options::threads takes effect, the same image for every count, reused across calls") {
    const Mesh sphere = scanrast::uv_sphere(24, 48);
    Pipeline p;
    p.view = glm::lookAt(glm::vec3(0, 0, 3), glm::vec3(0), glm::vec3(0, 1, 0));
    p.projection = glm::perspective(glm::radians(45.0f), 1.0f, 0.1f, 10.0f);
    p.lights = {scanrast::point_light({2, 3, 4}, glm::vec3(1))};
    Framebuffer one(96, 96);
    one.clear(black);
    scanrast::draw(one, sphere, p);
    for (const int threads : {2, 3, 1, 8, 2}) {
        CAPTURE(threads);
        p.options.threads = threads;
        Framebuffer fb(96, 96);
        fb.clear(black);
        scanrast::draw(fb, sphere, p);
        scanrast::draw(fb, sphere, p);  // a second draw over the first: depth LESS keeps the first's pixels
        CHECK(std::equal(fb.colour_pixels().begin(), fb.colour_pixels().end(), one.colour_pixels().begin()));
    }
    p.options.threads = -1;
    Framebuffer fb(8, 8);
    CHECK_THROWS_AS(scanrast::draw(fb, sphere, p), scanrast::error);
}
