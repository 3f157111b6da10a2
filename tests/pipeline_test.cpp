// The pipeline (pipeline.hpp): input that cannot be drawn is rejected with
// scanrast::error before any pixel changes; per-triangle problems drop the
// triangle and are counted in Stats; the statistics of known cases; the
// lit colour of a flat quad; every framebuffer format, owned and as a view
// over the caller's memory; what Path::fast refuses.

#include <doctest/doctest.h>

#include "support/check.hpp"
#include "support/images.hpp"
#include "support/random.hpp"
#include "support/stats.hpp"
#include "support/views.hpp"

#include <scanrast/scanrast.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using test_support::partition_holds;

using scanrast::ClipVertex;
using scanrast::CullMode;
using scanrast::DepthFunc;
using scanrast::Framebuffer;
using scanrast::Mesh;
using scanrast::Options;
using scanrast::Path;
using scanrast::Pipeline;
using scanrast::Stats;
using scanrast::Viewport;

constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();
constexpr float inf_f = std::numeric_limits<float>::infinity();

using test_support::contains;
using test_support::error_message;
using test_support::Rng;
using test_support::same_pixels;

ClipVertex cv(float x, float y, float z, float w, glm::vec4 colour = glm::vec4(1.0f)) {
    ClipVertex v;
    v.position = {x, y, z, w};
    v.colour = colour;
    return v;
}

// draw() runs on the reference or the fast path; both must behave alike.
constexpr Path paths[] = {Path::reference, Path::fast};
std::string path_name(Path p) { return p == Path::reference ? "reference path" : "fast path"; }

// A framebuffer that is not uniform, so that a change anywhere shows. Its
// depths (0.85 .. 0.95) are behind everything the tests draw into it.
Framebuffer busy_framebuffer(int w, int h) {
    Framebuffer fb(w, h);
    fb.clear({0.1f, 0.2f, 0.3f, 1.0f}, 0.95f);
    const std::vector<ClipVertex> t = {cv(-0.9f, -0.9f, 0.7f, 1, {1, 0, 0, 1}), cv(0.8f, -0.7f, 0.8f, 1, {0, 1, 0, 1}),
                                       cv(-0.2f, 0.9f, 0.75f, 1, {0, 0, 1, 1})};
    scanrast::draw_triangles(fb, std::span<const ClipVertex>(t));
    return fb;
}

// Runs f, which must throw scanrast::error (a std::invalid_argument) whose
// message contains every one of `parts`, and leave fb as it was.
void expect_error(Framebuffer& fb, const std::function<void()>& f, std::initializer_list<std::string> parts) {
    const Framebuffer before = fb;
    bool invalid_argument = false, scanrast_error = false;
    std::string what = "no exception";
    try {
        f();
    } catch (const std::invalid_argument& e) {
        invalid_argument = true;
        scanrast_error = dynamic_cast<const scanrast::error*>(&e) != nullptr;
        what = e.what();
    } catch (const std::exception& e) {
        what = std::string("another exception: ") + e.what();
    }
    INFO("message: " << what);
    CHECK(invalid_argument);
    CHECK(scanrast_error);
    CHECK(what.rfind("scanrast: ", 0) == 0);
    for (const std::string& p : parts) {
        CAPTURE(p);
        CHECK(contains(what, p));
    }
    CHECK(same_pixels(fb, before));
}

// A lit quad at eye z = -2 covering the whole view of `projection_for`.
Mesh screen_quad() { return scanrast::quad({-3, -3, -2}, {3, -3, -2}, {3, 3, -2}, {-3, 3, -2}); }

glm::mat4 projection_for(int w, int h) {
    return glm::perspective(glm::radians(90.0f), float(w) / float(h), 0.5f, 10.0f);
}

Pipeline lit_pipeline(int w, int h, Path path = Path::fast) {
    Pipeline p;
    p.options.path = path;
    p.projection = projection_for(w, h);
    p.lights = {scanrast::directional_light({0, 0, 1}, glm::vec3(1.0f)),
                scanrast::point_light({1, 2, 3}, glm::vec3(0.5f))};
    p.material = scanrast::materials::brass;
    return p;
}

// The clip-space corners of the full viewport at NDC depth z, as two triangles.
std::vector<ClipVertex> full_viewport_quad(float z = 0.0f, glm::vec4 colour = glm::vec4(1.0f)) {
    return {cv(-1, -1, z, 1, colour), cv(1, -1, z, 1, colour), cv(1, 1, z, 1, colour), cv(-1, 1, z, 1, colour)};
}
const std::vector<std::uint32_t> quad_indices = {0, 1, 2, 0, 2, 3};

// How per-triangle cases are drawn: draw_triangles with clip-space vertices,
// or draw() on either path, each triangle as the mesh of positions
// (1, 0, 0), (0, 1, 0), (0, 0, 1) under the matrix whose columns are its
// clip-space vertices (the vertex stage's exact products give those
// vertices bit for bit), unlit, in the vertices' colours.
enum class Via { draw_triangles, draw_reference, draw_fast };
constexpr Via vias[] = {Via::draw_triangles, Via::draw_reference, Via::draw_fast};
std::string via_name(Via v) {
    return v == Via::draw_triangles   ? "draw_triangles"
           : v == Via::draw_reference ? "draw, reference path"
                                      : "draw, fast path";
}

Stats draw_list(Framebuffer& fb, const std::vector<ClipVertex>& tris, const Options& o, Via via) {
    if (via == Via::draw_triangles) return scanrast::draw_triangles(fb, std::span<const ClipVertex>(tris), o);
    Stats total;
    for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
        Mesh m;
        m.positions = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (std::size_t k = 0; k < 3; ++k) m.colours.push_back(glm::vec3(tris[t + k].colour));
        m.indices = {0, 1, 2};
        Pipeline p;
        p.lighting = false;
        p.options = o;
        p.options.path = via == Via::draw_fast ? Path::fast : Path::reference;
        p.projection = glm::mat4(tris[t].position, tris[t + 1].position, tris[t + 2].position, glm::vec4(0.0f));
        total += scanrast::draw(fb, m, p);
    }
    return total;
}

}  // namespace

// ---------------------------------------------------------------------------
// Input that cannot be drawn
// ---------------------------------------------------------------------------

TEST_CASE("bad input: the valid configurations used below do draw") {
    // Without this, "unchanged" below would prove nothing.
    for (const Path path : paths) {
        INFO(path_name(path));
        Framebuffer fb = busy_framebuffer(24, 16);
        const Framebuffer before = fb;
        const Stats s = scanrast::draw(fb, screen_quad(), lit_pipeline(24, 16, path));
        CHECK(s.rasterized == 2);
        CHECK(s.fragments_passed == 24u * 16u);
        CHECK(!same_pixels(fb, before));
    }
    Framebuffer fb = busy_framebuffer(24, 16);
    const Framebuffer before = fb;
    const std::vector<ClipVertex> v = full_viewport_quad(-0.9f);
    const Stats s = scanrast::draw_indexed(fb, std::span<const ClipVertex>(v), std::span(quad_indices));
    CHECK(s.fragments_passed == 24u * 16u);
    CHECK(!same_pixels(fb, before));
}

TEST_CASE("bad input: mesh indices and attribute counts") {
    Framebuffer fb = busy_framebuffer(24, 16);
    for (const Path path : paths) {
        INFO(path_name(path));
        const Pipeline p = lit_pipeline(24, 16, path);
        const auto draw = [&](const Mesh& m, const Pipeline& q) { return [&] { scanrast::draw(fb, m, q); }; };

        // An index at or past the vertex count: the first one, with its position.
        Mesh m = screen_quad();  // 4 vertices
        m.indices = {0, 1, 2, 0, 2, 7, 3, 9, 1};
        expect_error(fb, draw(m, p), {"index 7", "position 5", "vertex count 4"});
        CHECK(!contains(error_message(draw(m, p)), "index 9"));
        m.indices = {0, 1, 2, 0, 2, 4};  // == vertex count
        expect_error(fb, draw(m, p), {"index 4", "position 5"});
        m.indices = {4294967295u, 1, 2};
        expect_error(fb, draw(m, p), {"index 4294967295", "position 0"});

        // An index count that is not a multiple of 3.
        m.indices = {0, 1, 2, 0, 2, 3, 1};
        expect_error(fb, draw(m, p), {"index count 7", "multiple of 3"});
        m.indices = {0, 1};
        expect_error(fb, draw(m, p), {"index count 2", "multiple of 3"});

        // Normals or colours whose count differs from the positions'.
        Mesh n = screen_quad();
        n.normals.pop_back();
        expect_error(fb, draw(n, p), {"3 normals", "4 positions"});
        n.normals.clear();  // lighting needs normals
        expect_error(fb, draw(n, p), {"0 normals", "4 positions"});
        Pipeline unlit = p;
        unlit.lighting = false;
        Framebuffer copy = fb;
        CHECK_NOTHROW(scanrast::draw(copy, n, unlit));  // unlit, no normals is fine
        n.normals.assign(5, glm::vec3(0, 0, 1));        // but wrong normals are not
        expect_error(fb, draw(n, unlit), {"5 normals", "4 positions"});
        Mesh c = screen_quad();
        c.colours.assign(2, glm::vec3(1, 0, 0));
        expect_error(fb, draw(c, unlit), {"2 colours", "4 positions"});
    }
    // validate() on its own says the same.
    Mesh m = screen_quad();
    m.indices = {0, 1, 2, 3, 5, 0};
    expect_error(fb, [&] { scanrast::validate(m); }, {"index 5", "position 4", "vertex count 4"});

    // draw_indexed and draw_triangles.
    const std::vector<ClipVertex> v = full_viewport_quad();
    const std::vector<std::uint32_t> bad = {0, 1, 2, 0, 2, 4};
    expect_error(fb, [&] { scanrast::draw_indexed(fb, std::span<const ClipVertex>(v), std::span(bad)); },
                 {"index 4", "position 5", "vertex count 4"});
    const std::vector<std::uint32_t> bad2 = {0, 1, 2, 3, 3, 3, 2, 1000000, 0};
    expect_error(fb, [&] { scanrast::draw_indexed(fb, std::span<const ClipVertex>(v), std::span(bad2)); },
                 {"index 1000000", "position 7"});
    const std::vector<std::uint32_t> four = {0, 1, 2, 3};
    expect_error(fb, [&] { scanrast::draw_indexed(fb, std::span<const ClipVertex>(v), std::span(four)); },
                 {"index count 4", "multiple of 3"});
    const std::vector<ClipVertex> five = {v[0], v[1], v[2], v[0], v[2]};
    expect_error(fb, [&] { scanrast::draw_triangles(fb, std::span<const ClipVertex>(five)); },
                 {"vertex count 5", "multiple of 3"});
}

TEST_CASE("bad input: framebuffer and viewport sizes") {
    const int max = scanrast::max_framebuffer_size;
    REQUIRE(max == 16384);
    struct Size {
        int w, h;
    };
    for (const Size s :
         {Size{0, 10}, Size{10, 0}, Size{0, 0}, Size{-1, 10}, Size{10, -7}, Size{std::numeric_limits<int>::min(), 1},
          Size{max + 1, 1}, Size{1, max + 1}, Size{std::numeric_limits<int>::max(), 1}}) {
        const std::string size = std::to_string(s.w) + "x" + std::to_string(s.h);
        CAPTURE(size);
        CHECK_THROWS_AS(Framebuffer(s.w, s.h), scanrast::error);
        CHECK_THROWS_AS(scanrast::FramebufferF(s.w, s.h), std::invalid_argument);
        const std::string what = error_message([&] { Framebuffer fb(s.w, s.h); });
        CHECK(contains(what, "framebuffer size " + size));
    }
    CHECK_NOTHROW(Framebuffer(max, 1));
    CHECK_NOTHROW(Framebuffer(1, max));
    CHECK_NOTHROW(Framebuffer(1, 1));

    Framebuffer fb = busy_framebuffer(24, 16);
    const std::vector<ClipVertex> v = full_viewport_quad();
    const std::vector<ClipVertex> list = {v[0], v[1], v[2], v[0], v[2], v[3]};
    for (const Viewport vp : {Viewport{0, 0, 0, 10}, Viewport{0, 0, 10, 0}, Viewport{2, 3, -5, 10},
                              Viewport{0, 0, max + 1, 10}, Viewport{0, 0, 10, max + 1}}) {
        const std::string size = "viewport size " + std::to_string(vp.width) + "x" + std::to_string(vp.height);
        CAPTURE(size);
        Options o;
        o.viewport = vp;
        for (const Path path : paths) {
            INFO(path_name(path));
            Pipeline p = lit_pipeline(24, 16, path);
            p.options.viewport = vp;
            expect_error(fb, [&] { scanrast::draw(fb, screen_quad(), p); }, {size});
        }
        expect_error(fb,
                     [&] { scanrast::draw_indexed(fb, std::span<const ClipVertex>(v), std::span(quad_indices), o); },
                     {size});
        expect_error(fb, [&] { scanrast::draw_triangles(fb, std::span<const ClipVertex>(list), o); }, {size});
    }
    for (const Viewport vp : {Viewport{max + 1, 0, 10, 10}, Viewport{0, -max - 1, 10, 10}}) {
        const std::string corner = "viewport corner (" + std::to_string(vp.x) + ", " + std::to_string(vp.y) + ")";
        Options o;
        o.viewport = vp;
        expect_error(fb, [&] { scanrast::draw_triangles(fb, std::span<const ClipVertex>(list), o); }, {corner});
        for (const Path path : paths) {
            INFO(path_name(path));
            Pipeline p = lit_pipeline(24, 16, path);
            p.options.viewport = vp;
            expect_error(fb, [&] { scanrast::draw(fb, screen_quad(), p); }, {corner});
        }
    }
    // The largest viewport is valid; only the framebuffer's pixels are written.
    Options big;
    big.viewport = Viewport{0, 0, max, max};
    big.cull = CullMode::none;
    Framebuffer small(24, 16);
    // In a 16384-pixel viewport the framebuffer's 24 x 16 pixels are NDC
    // [-1, 2 * 24 / 16384 - 1] x [-1, 2 * 16 / 16384 - 1].
    const float x1 = 2.0f * 24.0f / float(max) - 1.0f, y1 = 2.0f * 16.0f / float(max) - 1.0f;
    const std::vector<ClipVertex> corner = {cv(-1, -1, 0, 1), cv(x1, -1, 0, 1), cv(x1, y1, 0, 1), cv(-1, y1, 0, 1)};
    const Stats s = scanrast::draw_indexed(small, std::span<const ClipVertex>(corner), std::span(quad_indices), big);
    CHECK(s.fragments_shaded == 24u * 16u);
    const Stats all = scanrast::draw_indexed(small, std::span<const ClipVertex>(v), std::span(quad_indices), big);
    CHECK(all.fragments_shaded == 24u * 16u);  // the rest of the viewport is outside the framebuffer
}

TEST_CASE("bad input: matrices, lights, material") {
    Framebuffer fb = busy_framebuffer(24, 16);
    const Mesh m = screen_quad();
    const auto draw = [&](const Pipeline& q) { return [&] { scanrast::draw(fb, m, q); }; };
    for (const Path path : paths) {
        INFO(path_name(path));
        // NaN or infinity in a matrix.
        for (const float bad : {nan_f, inf_f, -inf_f}) {
            for (const std::pair<int, int>& at : {std::pair{0, 0}, std::pair{2, 1}, std::pair{3, 3}, std::pair{1, 3}}) {
                const int col = at.first, row = at.second;
                CAPTURE(bad);
                CAPTURE(col);
                CAPTURE(row);
                Pipeline p = lit_pipeline(24, 16, path);
                p.model[col][row] = bad;
                expect_error(fb, draw(p), {"model matrix"});
                p = lit_pipeline(24, 16, path);
                p.view[col][row] = bad;
                expect_error(fb, draw(p), {"view matrix"});
                p = lit_pipeline(24, 16, path);
                p.projection[col][row] = bad;
                expect_error(fb, draw(p), {"projection matrix"});
            }
        }
        // NaN or infinity in a light, named with the light's index and field.
        using LightEdit = std::function<void(scanrast::Light&, float)>;
        const std::vector<std::pair<std::string, LightEdit>> light_fields = {
            {".position", [](scanrast::Light& l, float x) { l.position.y = x; }},
            {".position", [](scanrast::Light& l, float x) { l.position.w = x; }},
            {".ambient", [](scanrast::Light& l, float x) { l.ambient.g = x; }},
            {".diffuse", [](scanrast::Light& l, float x) { l.diffuse.b = x; }},
            {".specular", [](scanrast::Light& l, float x) { l.specular.r = x; }},
            {".attenuation", [](scanrast::Light& l, float x) { l.attenuation.quadratic = x; }},
            {".spot_direction", [](scanrast::Light& l, float x) { l.spot_direction.x = x; }},
            {".spot_exponent", [](scanrast::Light& l, float x) { l.spot_exponent = x; }},
            {".spot_cutoff", [](scanrast::Light& l, float x) { l.spot_cutoff = x; }},
        };
        for (const float bad : {nan_f, inf_f}) {
            for (const auto& entry : light_fields) {
                for (const std::size_t which : {std::size_t(0), std::size_t(1)}) {
                    const std::string want = "light " + std::to_string(which) + entry.first;
                    CAPTURE(bad);
                    CAPTURE(want);
                    Pipeline p = lit_pipeline(24, 16, path);
                    entry.second(p.lights[which], bad);
                    expect_error(fb, draw(p), {want});
                }
            }
        }
        Pipeline p = lit_pipeline(24, 16, path);
        p.lights[1].position.w = 0.5f;
        expect_error(fb, draw(p), {"light 1.position.w"});
        p = lit_pipeline(24, 16, path);
        p.global_ambient.r = nan_f;
        expect_error(fb, draw(p), {"global ambient"});

        // NaN or infinity in the material, and negative shininess.
        using MaterialEdit = std::function<void(scanrast::Material&, float)>;
        const std::vector<std::pair<std::string, MaterialEdit>> material_fields = {
            {"material.ambient", [](scanrast::Material& mt, float x) { mt.ambient.r = x; }},
            {"material.diffuse", [](scanrast::Material& mt, float x) { mt.diffuse.g = x; }},
            {"material.specular", [](scanrast::Material& mt, float x) { mt.specular.b = x; }},
            {"material.emission", [](scanrast::Material& mt, float x) { mt.emission.r = x; }},
            {"material.shininess", [](scanrast::Material& mt, float x) { mt.shininess = x; }},
        };
        for (const float bad : {nan_f, inf_f, -inf_f}) {
            for (const auto& entry : material_fields) {
                const std::string& field = entry.first;
                CAPTURE(bad);
                CAPTURE(field);
                Pipeline q = lit_pipeline(24, 16, path);
                entry.second(q.material, bad);
                expect_error(fb, draw(q), {field});
            }
        }
        p = lit_pipeline(24, 16, path);
        p.material.shininess = -1.0f;
        expect_error(fb, draw(p), {"material.shininess", "negative"});
        p.material.shininess = 0.0f;  // zero is allowed
        Framebuffer copy = fb;
        CHECK_NOTHROW(scanrast::draw(copy, m, p));
    }
}

// ---------------------------------------------------------------------------
// Per triangle: dropped, outside, degenerate, culled
// ---------------------------------------------------------------------------

TEST_CASE("per triangle: a NaN or infinite coordinate drops only that triangle") {
    // The good triangle (-1, -1), (1, -1), (1, 1) on 16 x 16 pixels: the
    // pixels with px > py, and px == py (centres on the diagonal, which is a
    // left edge: the interior is on its +x side): 16 * 17 / 2 = 136.
    const std::vector<ClipVertex> good = {cv(-1, -1, 0, 1, {1, 0, 0, 1}), cv(1, -1, 0, 1, {1, 0, 0, 1}),
                                          cv(1, 1, 0, 1, {1, 0, 0, 1})};
    Options o;
    o.cull = CullMode::none;
    Framebuffer reference = busy_framebuffer(16, 16);
    const Stats ref = scanrast::draw_triangles(reference, std::span<const ClipVertex>(good), o);
    REQUIRE(ref.fragments_shaded == 136u);

    for (int component = 0; component < 4; ++component) {
        for (const float bad : {nan_f, inf_f, -inf_f}) {
            for (int vertex = 0; vertex < 3; ++vertex) {
                for (const bool bad_first : {true, false}) {
                    CAPTURE(component);
                    CAPTURE(bad);
                    CAPTURE(vertex);
                    CAPTURE(bad_first);
                    // A triangle over the whole screen but for one coordinate.
                    std::vector<ClipVertex> broken = {cv(-1, -1, 0.5f, 1, {0, 1, 0, 1}),
                                                      cv(3, -1, 0.5f, 1, {0, 1, 0, 1}),
                                                      cv(-1, 3, 0.5f, 1, {0, 1, 0, 1})};
                    broken[std::size_t(vertex)].position[component] = bad;
                    std::vector<ClipVertex> tris = bad_first ? broken : good;
                    const std::vector<ClipVertex>& second = bad_first ? good : broken;
                    tris.insert(tris.end(), second.begin(), second.end());
                    Framebuffer fb = busy_framebuffer(16, 16);
                    const Stats s = scanrast::draw_triangles(fb, std::span<const ClipVertex>(tris), o);
                    CHECK(s.triangles_in == 2);
                    CHECK(s.dropped_non_finite == 1);
                    CHECK(s.rasterized == 1);
                    CHECK(s.fragments_shaded == 136u);
                    CHECK(partition_holds(s));
                    CHECK(same_pixels(fb, reference));
                }
            }
        }
    }

    // Through draw(): NaN and infinite mesh positions.
    for (const Path path : paths) {
        for (const float bad : {nan_f, inf_f, -inf_f}) {
            for (int component = 0; component < 3; ++component) {
                INFO(path_name(path) << ", component " << component << " = " << bad);
                Mesh m = screen_quad();
                glm::vec3 q(1, 1, -2);
                q[component] = bad;
                m.positions.push_back(q);
                m.normals.push_back({0, 0, 1});
                m.indices.insert(m.indices.end(), {0, 1, 4, 4, 2, 3});
                Framebuffer fb(24, 16);
                Framebuffer alone(24, 16);
                const Stats s = scanrast::draw(fb, m, lit_pipeline(24, 16, path));
                const Stats a = scanrast::draw(alone, screen_quad(), lit_pipeline(24, 16, path));
                CHECK(s.triangles_in == 4);
                CHECK(s.dropped_non_finite == 2);
                CHECK(s.rasterized == 2);
                CHECK(s.fragments_passed == 24u * 16u);
                CHECK(partition_holds(s));
                CHECK(a.fragments_passed == 24u * 16u);
                CHECK(same_pixels(fb, alone));  // the dropped triangles left no trace
            }
        }
    }
}

TEST_CASE("per triangle: zero area is degenerate, wholly outside is outside") {
    Options o;
    o.cull = CullMode::none;
    const std::vector<std::pair<std::string, std::vector<ClipVertex>>> degenerate = {
        {"repeated vertex", {cv(-0.5f, -0.5f, 0, 1), cv(0.5f, 0.2f, 0, 1), cv(-0.5f, -0.5f, 0, 1)}},
        {"collinear", {cv(-0.5f, -0.5f, 0, 1), cv(0, 0, 0, 1), cv(0.5f, 0.5f, 0, 1)}},
        {"all one point", {cv(0.3f, 0.3f, 0, 1), cv(0.3f, 0.3f, 0, 1), cv(0.3f, 0.3f, 0, 1)}},
        // 1e-6 NDC is 8e-6 pixels on 16 pixels: the three snap to one point.
        {"smaller than the snapping grid",
         {cv(0.1f, 0.1f, 0, 1), cv(0.100001f, 0.1f, 0, 1), cv(0.1f, 0.100001f, 0, 1)}},
        {"collinear, crossing the near plane", {cv(-0.5f, -0.5f, -3, 1), cv(0, 0, 0, 1), cv(0.5f, 0.5f, 0.5f, 1)}},
    };
    const std::vector<std::pair<std::string, std::vector<ClipVertex>>> outside = {
        {"behind the eye", {cv(-0.5f, -0.5f, 0, -1), cv(0.5f, -0.5f, 0, -1), cv(0, 0.5f, 0, -2)}},
        {"w = 0", {cv(-0.5f, -0.5f, 0, 0), cv(0.5f, -0.5f, 0, 0), cv(0, 0.5f, 0, 0)}},
        {"in front of the near plane", {cv(-0.5f, -0.5f, -1.5f, 1), cv(0.5f, -0.5f, -2, 1), cv(0, 0.5f, -1.01f, 1)}},
        {"beyond the far plane", {cv(-0.5f, -0.5f, 1.5f, 1), cv(0.5f, -0.5f, 2, 1), cv(0, 0.5f, 1.01f, 1)}},
        {"left of the view", {cv(-1.5f, -0.5f, 0, 1), cv(-1.1f, -0.5f, 0, 1), cv(-3, 0.5f, 0, 1)}},
        {"right of the view", {cv(1.5f, -0.5f, 0, 1), cv(1.1f, -0.5f, 0, 1), cv(3, 0.5f, 0, 1)}},
        {"below the view", {cv(-0.5f, -1.5f, 0, 1), cv(0.5f, -1.1f, 0, 1), cv(0, -3, 0, 1)}},
        {"above the view", {cv(-0.5f, 1.5f, 0, 1), cv(0.5f, 1.1f, 0, 1), cv(0, 3, 0, 1)}},
    };
    // A is behind the eye and beyond the far plane, B and C in front of the
    // near plane. With A = (., ., 1, -0.6), B = (., ., -2, 1), C = (., ., -3, 1),
    // a combination a A + b B + c C (a, b, c >= 0) has z + w = 0.4 a - b - 2 c
    // and w - z = -1.6 a + 3 b + 4 c; both >= 0 needs 3 (0.4 a - 2 c) >=
    // 1.6 a - 4 c, i.e. 0 >= 0.4 a + 2 c, so a = c = 0 and then b = 0: no
    // point is inside. No plane has all three outside: the clipper finds it.
    const std::vector<ClipVertex> clipped_away = {cv(0.2f, 0.1f, 1, -0.6f), cv(-0.3f, 0.2f, -2, 1),
                                                  cv(0.1f, -0.4f, -3, 1)};
    const std::vector<ClipVertex> crossing = {cv(-0.5f, -0.5f, -3, 1), cv(0.5f, -0.5f, 0, 1), cv(0, 0.5f, 0, 1)};
    for (const Via via : vias) {
        for (const auto& c : degenerate) {
            INFO(via_name(via) << ": " << c.first);
            Framebuffer fb = busy_framebuffer(16, 16);
            const Framebuffer before = fb;
            const Stats s = draw_list(fb, c.second, o, via);
            CHECK(s.triangles_in == 1);
            CHECK(s.degenerate == 1);
            CHECK(s.fragments_shaded == 0);
            CHECK(partition_holds(s));
            CHECK(same_pixels(fb, before));
        }
        for (const auto& c : outside) {
            INFO(via_name(via) << ": " << c.first);
            Framebuffer fb = busy_framebuffer(16, 16);
            const Framebuffer before = fb;
            const Stats s = draw_list(fb, c.second, o, via);
            CHECK(s.triangles_in == 1);
            CHECK(s.outside == 1);
            CHECK(s.clipped == 0);
            CHECK(s.fragments_shaded == 0);
            CHECK(partition_holds(s));
            CHECK(same_pixels(fb, before));
        }
        INFO(via_name(via));
        Framebuffer fb = busy_framebuffer(16, 16);
        const Framebuffer before = fb;
        const Stats away = draw_list(fb, clipped_away, o, via);
        CHECK(away.clipped == 1);
        CHECK(away.outside == 1);
        CHECK(partition_holds(away));
        CHECK(same_pixels(fb, before));
        const Stats drawn = draw_list(fb, crossing, o, via);
        CHECK(drawn.clipped == 1);
        CHECK(drawn.rasterized == 1);
        CHECK(drawn.fragments_shaded > 0);
        CHECK(partition_holds(drawn));
    }
    for (const Path path : paths) {
        INFO(path_name(path) << ": a quad behind the camera");
        Mesh m = scanrast::quad({-3, -3, 2}, {3, -3, 2}, {3, 3, 2}, {-3, 3, 2});
        Framebuffer fb = busy_framebuffer(24, 16);
        const Framebuffer before = fb;
        const Stats s = scanrast::draw(fb, m, lit_pipeline(24, 16, path));
        CHECK(s.outside == 2);
        CHECK(partition_holds(s));
        CHECK(same_pixels(fb, before));
    }
}

TEST_CASE("per triangle: facing and CullMode") {
    // A counter-clockwise (in window coordinates) red triangle on the left
    // half, a clockwise green one on the right half of 32 x 16 pixels.
    const glm::vec4 red{1, 0, 0, 1}, green{0, 1, 0, 1};
    const std::vector<ClipVertex> tris = {cv(-0.9f, -0.8f, 0, 1, red), cv(-0.1f, -0.8f, 0, 1, red),
                                          cv(-0.5f, 0.8f, 0, 1, red),  cv(0.1f, -0.8f, 0, 1, green),
                                          cv(0.5f, 0.8f, 0, 1, green), cv(0.9f, -0.8f, 0, 1, green)};
    struct Case {
        CullMode cull;
        scanrast::FrontFace front;
        bool red_drawn, green_drawn;
    };
    using FF = scanrast::FrontFace;
    const Case cases[] = {
        {CullMode::back, FF::ccw, true, false}, {CullMode::front, FF::ccw, false, true},
        {CullMode::none, FF::ccw, true, true},  {CullMode::back, FF::cw, false, true},
        {CullMode::front, FF::cw, true, false}, {CullMode::none, FF::cw, true, true},
    };
    for (const Via via : vias) {
        for (const Case& c : cases) {
            INFO(via_name(via) << ", cull " << int(c.cull) << ", front face " << int(c.front));
            Framebuffer fb(32, 16);
            fb.clear({0, 0, 0, 1});
            Options o;
            o.cull = c.cull;
            o.front_face = c.front;
            const Stats s = draw_list(fb, tris, o, via);
            const int drawn = int(c.red_drawn) + int(c.green_drawn);
            CHECK(s.triangles_in == 2);
            CHECK(s.rasterized == std::uint64_t(drawn));
            CHECK(s.culled == std::uint64_t(2 - drawn));
            CHECK(partition_holds(s));
            int reds = 0, greens = 0;
            for (int y = 0; y < 16; ++y)
                for (int x = 0; x < 32; ++x) {
                    const scanrast::Rgba8 px = fb.colour(x, y);
                    reds += (px == scanrast::Rgba8{255, 0, 0, 255}) && x < 16;
                    greens += (px == scanrast::Rgba8{0, 255, 0, 255}) && x >= 16;
                }
            CHECK((reds > 0) == c.red_drawn);
            CHECK((greens > 0) == c.green_drawn);
        }
        // A clockwise triangle crossing the near plane is culled after clipping.
        INFO(via_name(via));
        const std::vector<ClipVertex> t = {cv(-0.5f, -0.5f, -3, 1), cv(0, 0.5f, 0, 1), cv(0.5f, -0.5f, 0, 1)};
        Framebuffer fb = busy_framebuffer(16, 16);
        const Framebuffer before = fb;
        const Stats s = draw_list(fb, t, Options{}, via);  // cull back
        CHECK(s.clipped == 1);
        CHECK(s.culled == 1);
        CHECK(same_pixels(fb, before));
    }
    for (const Path path : paths) {
        INFO(path_name(path) << ": a quad seen from behind");
        // Its normal points away from the camera: clockwise on the screen.
        const Mesh m = scanrast::quad({-3, -3, -2}, {-3, 3, -2}, {3, 3, -2}, {3, -3, -2});
        Framebuffer fb = busy_framebuffer(24, 16);
        const Framebuffer before = fb;
        const Stats s = scanrast::draw(fb, m, lit_pipeline(24, 16, path));
        CHECK(s.culled == 2);
        CHECK(same_pixels(fb, before));
    }
}

namespace {

// The clip-space planes a triangle must be wholly outside of, with a
// margin, to be rejected whatever the rounding: w > 0, |x|, |y|, |z| <= w.
bool surely_outside(const std::array<glm::dvec4, 3>& v) {
    const auto all = [&](auto outside) { return outside(v[0]) && outside(v[1]) && outside(v[2]); };
    const auto m = [](const glm::dvec4& p) {
        return 1e-3 * std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), std::abs(p.w)});
    };
    return all([&](const glm::dvec4& p) { return p.w < -m(p); }) ||
           all([&](const glm::dvec4& p) { return p.z + p.w < -m(p); }) ||
           all([&](const glm::dvec4& p) { return p.w - p.z < -m(p); }) ||
           all([&](const glm::dvec4& p) { return p.x + p.w < -m(p); }) ||
           all([&](const glm::dvec4& p) { return p.w - p.x < -m(p); }) ||
           all([&](const glm::dvec4& p) { return p.y + p.w < -m(p); }) ||
           all([&](const glm::dvec4& p) { return p.w - p.y < -m(p); });
}

bool finite(const glm::vec4& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w);
}

// Stats of one draw under the three cull modes (no depth test, so fragment
// counts add up), with the checks that relate them.
void check_cull_modes(const std::function<Stats(CullMode)>& draw_with, std::uint64_t triangles,
                      std::uint64_t expected_dropped, std::uint64_t surely_outside_count) {
    const Stats none = draw_with(CullMode::none), back = draw_with(CullMode::back), front = draw_with(CullMode::front);
    for (const Stats* s : {&none, &back, &front}) {
        CHECK(s->triangles_in == triangles);
        CHECK(partition_holds(*s));
        CHECK(s->dropped_non_finite == expected_dropped);
        CHECK(s->outside >= surely_outside_count);
        CHECK(s->clipped + s->dropped_non_finite + surely_outside_count <= s->triangles_in);
        CHECK(s->fragments_passed == s->fragments_shaded);
        // Facing does not change what is dropped, outside, clipped or degenerate.
        CHECK(s->dropped_non_finite == none.dropped_non_finite);
        CHECK(s->outside == none.outside);
        CHECK(s->clipped == none.clipped);
        CHECK(s->degenerate == none.degenerate);
    }
    CHECK(none.culled == 0);
    // Every visible triangle faces one way: culled by one mode, drawn by the other.
    CHECK(back.culled == front.rasterized);
    CHECK(front.culled == back.rasterized);
    CHECK(none.rasterized == back.rasterized + front.rasterized);
    CHECK(none.fragments_shaded == back.fragments_shaded + front.fragments_shaded);
    // The mix is a real one.
    CHECK(none.rasterized > 0);
    CHECK(back.culled > 0);
    CHECK(front.culled > 0);
    CHECK(none.degenerate > 0);
    CHECK(none.outside > 0);
    CHECK(none.clipped > 0);
}

}  // namespace

TEST_CASE("per triangle: the Stats partition on random triangle lists") {
    const std::uint64_t seed = 0x5eed0101;
    Rng rng(seed);
    for (int round = 0; round < 4; ++round) {
        INFO("seed " << seed << " round " << round);
        // Clip-space vertices: mostly in view, some behind the eye, beyond
        // the planes, far beyond the guard band, or not finite.
        std::vector<ClipVertex> vertices(300);
        for (ClipVertex& v : vertices) {
            const int kind = rng.below(20);
            if (kind == 0) {
                const int c = rng.below(4);
                const int which = rng.below(3);
                v.position = glm::vec4(0.1f, 0.2f, 0.3f, 1.0f);
                v.position[c] = which == 0 ? nan_f : which == 1 ? inf_f : -inf_f;
            } else if (kind == 1) {
                v.position = glm::vec4(rng.box({-1e6f, -1e6f, -0.5f, 1}, {1e6f, 1e6f, 0.5f, 1}));
            } else {
                const float w = float(rng.uniform(-0.5, 2.0));
                v.position = w * glm::vec4(rng.box({-1.5f, -1.5f, -1.3f, 1}, {1.5f, 1.5f, 1.3f, 1}));
            }
        }
        std::vector<std::uint32_t> indices;
        std::uint64_t dropped = 0, surely_out = 0;
        for (int t = 0; t < 500; ++t) {
            std::uint32_t i[3];
            for (std::uint32_t& k : i) k = std::uint32_t(rng.below(int(vertices.size())));
            if (rng.below(10) == 0) i[2] = i[0];  // degenerate
            indices.insert(indices.end(), {i[0], i[1], i[2]});
            if (!finite(vertices[i[0]].position) || !finite(vertices[i[1]].position) ||
                !finite(vertices[i[2]].position))
                ++dropped;
            else if (surely_outside({glm::dvec4(vertices[i[0]].position), glm::dvec4(vertices[i[1]].position),
                                     glm::dvec4(vertices[i[2]].position)}))
                ++surely_out;
        }
        check_cull_modes(
            [&](CullMode cull) {
                Framebuffer fb(40, 30);
                Options o;
                o.cull = cull;
                o.depth_test = false;
                return scanrast::draw_indexed(fb, std::span<const ClipVertex>(vertices), std::span(indices), o);
            },
            500, dropped, surely_out);
    }
}

TEST_CASE("per triangle: the Stats partition on random meshes through draw()") {
    const std::uint64_t seed = 0x5eed0102;
    Rng rng(seed);
    for (int round = 0; round < 3; ++round) {
        INFO("seed " << seed << " round " << round);
        Mesh m;
        for (int i = 0; i < 200; ++i) {
            glm::vec3 q = glm::vec3(glm::vec4(rng.box({-3, -3, -7, 0}, {3, 3, 1.5f, 0})));
            if (rng.below(40) == 0) {
                const int c = rng.below(3);
                const bool nan = rng.below(2) == 0;
                q[c] = nan ? nan_f : inf_f;
            }
            m.positions.push_back(q);
            m.normals.push_back(glm::vec3(glm::vec4(rng.box({-1, -1, -1, 0}, {1, 1, 1, 0}))));
        }
        Pipeline p = lit_pipeline(40, 30);
        p.model = glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(0, 1, 0));
        p.options.depth_test = false;
        const glm::dmat4 mvp = glm::dmat4(p.projection) * glm::dmat4(p.view) * glm::dmat4(p.model);
        std::uint64_t dropped = 0, surely_out = 0;
        for (int t = 0; t < 400; ++t) {
            std::uint32_t i[3];
            for (std::uint32_t& k : i) k = std::uint32_t(rng.below(int(m.positions.size())));
            if (rng.below(10) == 0) i[1] = i[2];
            m.indices.insert(m.indices.end(), {i[0], i[1], i[2]});
            std::array<glm::dvec4, 3> clip;
            bool all_finite = true;
            for (std::size_t k = 0; k < 3; ++k) {
                const glm::vec3 q = m.positions[i[k]];
                all_finite = all_finite && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
                clip[k] = mvp * glm::dvec4(glm::dvec3(q), 1.0);
            }
            if (!all_finite)
                ++dropped;
            else if (surely_outside(clip))
                ++surely_out;
        }
        Stats by_path[2][3];
        for (int k = 0; k < 2; ++k) {
            const Path path = paths[k];
            INFO(path_name(path));
            int mode = 0;
            check_cull_modes(
                [&](CullMode cull) {
                    Framebuffer fb(40, 30);
                    Pipeline q = p;
                    q.options.path = path;
                    q.options.cull = cull;
                    const Stats s = scanrast::draw(fb, m, q);
                    by_path[k][mode++] = s;
                    return s;
                },
                400, dropped, surely_out);
        }
        // The fast path's coverage and classification are the reference's.
        for (int mode = 0; mode < 3; ++mode) {
            CAPTURE(mode);
            CHECK(by_path[0][mode] == by_path[1][mode]);
        }
    }
}

TEST_CASE("per triangle: the Stats of the sphere scene") {
    const scanrast::Scene scene = scanrast::make_scene("sphere");
    // 64 stacks x 128 slices, two triangles per quad.
    REQUIRE(scene.triangle_count() == 64u * 128u * 2u);
    std::vector<Stats> all;
    for (const Path path : paths) {
        for (const int threads : {1, 2}) {
            if (path == Path::reference && threads > 1) continue;
            INFO(path_name(path) << ", " << threads << " threads");
            Options o;
            o.path = path;
            o.threads = threads;
            Framebuffer fb(128, 128);
            const Stats s = scanrast::render(scene, fb, scanrast::LightingModel::opengl, o);
            all.push_back(s);
            CHECK(s.triangles_in == 64u * 128u * 2u);
            CHECK(partition_holds(s));
            CHECK(s.dropped_non_finite == 0);
            CHECK(s.outside == 0);  // the whole unit sphere is in view from distance 3
            CHECK(s.clipped == 0);
            // The 128 triangles at each pole have two vertices at the pole.
            CHECK(s.degenerate >= 256u);
            // Back faces: the far side of the sphere, more than half of it seen from distance 3.
            CHECK(s.culled > s.rasterized);
            CHECK(s.rasterized > 16384u / 5u);
            // The silhouette: sin(a) = 1/3, so tan(a) = 1/sqrt(8); with
            // f = 1/tan(22.5 deg) the disc has radius f tan(a) in NDC, 64 f tan(a)
            // pixels, area about 9375 pixels.
            const double r = 64.0 / std::tan(std::acos(-1.0) / 8.0) / std::sqrt(8.0);
            const double area = std::acos(-1.0) * r * r;
            CAPTURE(area);
            CHECK(double(s.fragments_shaded) > 0.99 * area);
            CHECK(double(s.fragments_shaded) < 1.01 * area);
            // Front faces of a convex mesh do not overlap: every fragment passes.
            CHECK(s.fragments_passed == s.fragments_shaded);
            // Every lit pixel has at least the global ambient: red 0.2 x 0.329412 x 255 = 16.8.
            std::uint64_t lit = 0;
            for (int y = 0; y < 128; ++y)
                for (int x = 0; x < 128; ++x) lit += fb.colour(x, y).r >= 16 ? 1 : 0;
            CHECK(lit == s.fragments_passed);
        }
    }
    // Every path and thread count classifies and covers the same.
    for (const Stats& s : all) CHECK(s == all.front());
}

// ---------------------------------------------------------------------------
// Known statistics and colours
// ---------------------------------------------------------------------------

TEST_CASE("stats: a full-viewport quad") {
    const int w = 37, h = 23;
    const std::uint64_t n = std::uint64_t(w) * std::uint64_t(h);
    const std::vector<ClipVertex> v = full_viewport_quad(0.0f, {0.2f, 0.4f, 0.6f, 1});
    Framebuffer fb(w, h);
    fb.clear({0, 0, 0, 1}, 1.0f);
    const Stats first = scanrast::draw_indexed(fb, std::span<const ClipVertex>(v), std::span(quad_indices));
    CHECK(first.triangles_in == 2);
    CHECK(first.rasterized == 2);
    CHECK(first.clipped == 0);
    CHECK(first.fragments_shaded == n);
    CHECK(first.fragments_passed == n);
    int wrong_depth = 0, wrong_colour = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            wrong_depth += fb.depth(x, y) != 0.5f;
            wrong_colour += fb.colour(x, y) != scanrast::Rgba8{51, 102, 153, 255};
        }
    CHECK(wrong_depth == 0);
    CHECK(wrong_colour == 0);

    // Again at the same depth.
    struct Case {
        DepthFunc f;
        std::uint64_t passed;
    };
    const Case cases[] = {{DepthFunc::less, 0},     {DepthFunc::greater, 0}, {DepthFunc::never, 0},
                          {DepthFunc::notequal, 0}, {DepthFunc::lequal, n},  {DepthFunc::equal, n},
                          {DepthFunc::gequal, n},   {DepthFunc::always, n}};
    for (const Case c : cases) {
        CAPTURE(int(c.f));
        Framebuffer again = fb;
        Options o;
        o.depth_func = c.f;
        const Stats s = scanrast::draw_indexed(again, std::span<const ClipVertex>(v), std::span(quad_indices), o);
        CHECK(s.fragments_shaded == n);
        CHECK(s.fragments_passed == c.passed);
    }
    Options off;
    off.depth_test = false;
    Framebuffer again = fb;
    CHECK(
        scanrast::draw_indexed(again, std::span<const ClipVertex>(v), std::span(quad_indices), off).fragments_passed ==
        n);

    // Through draw() with identity matrices (clip = the mesh's positions, w = 1).
    const Mesh m = scanrast::quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    for (const Path path : paths) {
        INFO(path_name(path));
        Pipeline p;
        p.lighting = false;
        p.options.path = path;
        Framebuffer f2(w, h);
        const Stats s = scanrast::draw(f2, m, p);
        CHECK(s.rasterized == 2);
        CHECK(s.fragments_shaded == n);
        CHECK(s.fragments_passed == n);
        for (const Case c : cases) {
            CAPTURE(int(c.f));
            Framebuffer f3 = f2;
            p.options.depth_func = c.f;
            const Stats t = scanrast::draw(f3, m, p);
            CHECK(t.fragments_shaded == n);
            CHECK(t.fragments_passed == c.passed);
        }
    }

    // Viewports: only the viewport within the framebuffer is covered.
    struct VCase {
        Viewport vp;
        std::uint64_t pixels;
    };
    for (const VCase c : {VCase{{5, 3, 20, 10}, 200}, VCase{{30, 20, 20, 10}, 7 * 3}, VCase{{-5, -3, 10, 10}, 5 * 7},
                          VCase{{-100, 0, 10, 10}, 0}}) {
        for (const Via via : vias) {
            INFO(via_name(via) << ", viewport " << c.vp.x << ", " << c.vp.y);
            Framebuffer f2(w, h);
            Options o;
            o.viewport = c.vp;
            const Stats s = draw_list(f2, {v[0], v[1], v[2], v[0], v[2], v[3]}, o, via);
            CHECK(s.fragments_shaded == c.pixels);
            std::uint64_t written = 0;
            int wrong = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const bool inside =
                        x >= c.vp.x && x < c.vp.x + c.vp.width && y >= c.vp.y && y < c.vp.y + c.vp.height;
                    const bool drawn = f2.depth(x, y) == 0.5f;
                    written += drawn;
                    wrong += drawn != inside;
                }
            CHECK(wrong == 0);
            CHECK(written == c.pixels);
        }
    }
}

TEST_CASE("stats: edges through pixel centres belong to exactly one triangle") {
    // A 4 x 4 grid of rectangles on 16 x 16 pixels with their edges at window
    // x, y = 0, 4.5, 8.5, 12.5, 16: the inner edges pass through pixel
    // centres. The fill rule gives a centre on a vertical edge to the
    // rectangle on its right (that edge is a left edge of it) and on a
    // horizontal edge to the rectangle above (a bottom edge); so rectangle
    // (i, j) owns columns [4 i, 4 i + 4) and rows [4 j, 4 j + 4).
    const float at[5] = {-1.0f, 4.5f / 8.0f - 1.0f, 8.5f / 8.0f - 1.0f, 12.5f / 8.0f - 1.0f, 1.0f};
    std::vector<ClipVertex> tris;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const glm::vec4 colour(float(i) / 4.0f, float(j) / 4.0f, 0.5f, 1.0f);
            const ClipVertex a = cv(at[i], at[j], 0, 1, colour), b = cv(at[i + 1], at[j], 0, 1, colour),
                             c = cv(at[i + 1], at[j + 1], 0, 1, colour), d = cv(at[i], at[j + 1], 0, 1, colour);
            // Alternate the diagonal, so that both diagonals are exercised.
            if ((i + j) % 2 == 0)
                tris.insert(tris.end(), {a, b, c, a, c, d});
            else
                tris.insert(tris.end(), {a, b, d, b, c, d});
        }
    for (const Via via : vias) {
        INFO(via_name(via));
        Framebuffer fb(16, 16);
        fb.clear({0, 0, 0, 0});
        const Stats s = draw_list(fb, tris, Options{}, via);  // depth LESS, one depth: a second cover fails
        CHECK(s.rasterized == 32);
        CHECK(s.fragments_shaded == 256u);
        CHECK(s.fragments_passed == 256u);
        int wrong = 0;
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                const scanrast::Rgba8 want =
                    scanrast::to_rgba8(glm::vec4(float(x / 4) / 4.0f, float(y / 4) / 4.0f, 0.5f, 1.0f));
                const scanrast::Rgba8 got = fb.colour(x, y);
                wrong += std::abs(got.r - want.r) > 1 || std::abs(got.g - want.g) > 1 || got.a != 255;
            }
        CHECK(wrong == 0);
    }
}

TEST_CASE("lighting: a flat quad facing a directional light along the view axis") {
    const int w = 24, h = 20;
    const Mesh m = screen_quad();  // normal +z, eye z = -2, covering the view
    scanrast::Material mat;
    mat.ambient = {0.2f, 0.3f, 0.1f};
    mat.diffuse = {0.5f, 0.4f, 0.6f};
    mat.specular = {0.0f, 0.0f, 0.0f};
    mat.emission = {0.05f, 0.0f, 0.1f};
    mat.shininess = 10.0f;
    scanrast::Light light = scanrast::directional_light({0, 0, 1}, {0.8f, 0.9f, 0.7f});
    light.ambient = {0.1f, 0.2f, 0.05f};
    // By hand: emission + global ambient ka + ka Ia + kd Id (n.l = 1, no
    // attenuation, no specular), the same in both models.
    const glm::dvec3 want(0.05 + 0.2 * 0.2 + 0.2 * 0.1 + 0.5 * 0.8, 0.0 + 0.2 * 0.3 + 0.3 * 0.2 + 0.4 * 0.9,
                          0.1 + 0.2 * 0.1 + 0.1 * 0.05 + 0.6 * 0.7);  // (0.51, 0.48, 0.545)
    for (const scanrast::LightingModel model : {scanrast::LightingModel::opengl, scanrast::LightingModel::phong}) {
        for (const Path path : paths) {
            for (const scanrast::Shading shading :
                 {scanrast::Shading::gouraud, scanrast::Shading::flat, scanrast::Shading::phong}) {
                INFO(path_name(path) << ", model " << int(model) << ", shading " << int(shading));
                Pipeline p;
                p.projection = projection_for(w, h);
                p.lights = {light};
                p.material = mat;
                p.lighting_model = model;
                p.options.path = path;
                p.options.shading = shading;
                // illuminate() at the quad's normal and a vertex's eye position agrees.
                const scanrast::LightingEnvironment env{std::span<const scanrast::Light>(p.lights), p.global_ambient,
                                                        model};
                const glm::vec3 at_vertex = scanrast::illuminate(env, mat, {-3, -3, -2}, {0, 0, 1});
                for (int i = 0; i < 3; ++i) CHECK(std::abs(double(at_vertex[i]) - want[i]) < 1e-6);
                Framebuffer fb(w, h);
                fb.clear({0, 0, 0, 1});
                const Stats s = scanrast::draw(fb, m, p);
                CHECK(s.fragments_passed == std::uint64_t(w * h));
                double worst = 0.0;
                int alpha = 0;
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const scanrast::Rgba8 px = fb.colour(x, y);
                        worst = std::max({worst, std::abs(px.r - 255.0 * want.r), std::abs(px.g - 255.0 * want.g),
                                          std::abs(px.b - 255.0 * want.b)});
                        alpha += px.a != 255;
                    }
                CAPTURE(worst);
                CHECK(worst <= 2.0);
                CHECK(alpha == 0);
            }
        }
    }
    // With a point light off the axis and specular, the four vertex colours
    // differ; Gouraud shading gives every pixel a convex combination of them.
    for (const Path path : paths) {
        INFO(path_name(path) << ", specular");
        Pipeline p;
        p.projection = projection_for(w, h);
        p.lights = {scanrast::point_light({1.0f, 0.5f, 0.0f}, {0.8f, 0.9f, 0.7f})};
        p.material = mat;
        p.material.specular = {0.6f, 0.5f, 0.4f};
        p.options.path = path;
        const scanrast::LightingEnvironment env{std::span<const scanrast::Light>(p.lights), p.global_ambient,
                                                p.lighting_model};
        glm::vec3 lo(1.0f), hi(0.0f);
        for (const glm::vec3& q : m.positions) {
            const glm::vec3 c = scanrast::illuminate(env, p.material, q, {0, 0, 1});
            lo = glm::min(lo, c);
            hi = glm::max(hi, c);
        }
        CHECK(hi.r - lo.r > 0.01f);  // the vertex colours really differ
        Framebuffer fb(w, h);
        const Stats s = scanrast::draw(fb, m, p);
        CHECK(s.fragments_passed == std::uint64_t(w * h));
        int outside = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const glm::vec4 c = fb.read(x, y);
                for (int i = 0; i < 3; ++i)
                    outside += (c[i] < lo[i] - 1.0f / 255.0f || c[i] > hi[i] + 1.0f / 255.0f) ? 1 : 0;
            }
        CHECK(outside == 0);
    }
}

// ---------------------------------------------------------------------------
// Framebuffer formats and views
// ---------------------------------------------------------------------------

namespace {

// The lower-left half of an 8 x 8 framebuffer: (-1, -1), (1, -1), (-1, 1) at
// z = 0. Its hypotenuse runs through pixel centres x + y = 7 and is a right
// (top) edge, so it covers exactly the 28 pixels with x + y < 7.
const std::vector<ClipVertex> lower_left = {cv(-1, -1, 0, 1, {0.2f, 0.6f, 1.0f, 0.8f}),
                                            cv(1, -1, 0, 1, {0.2f, 0.6f, 1.0f, 0.8f}),
                                            cv(-1, 1, 0, 1, {0.2f, 0.6f, 1.0f, 0.8f})};
bool in_lower_left(int x, int y) { return x + y < 7; }

Options reference_flat() {
    Options o;
    o.path = Path::reference;
    o.shading = scanrast::Shading::flat;
    return o;
}

// The same memory, row by row: a view's pixel bytes against an owned framebuffer's.
template <class Colour>
bool same_bytes(const scanrast::ColourView& v, const scanrast::DepthView& d,
                const scanrast::BasicFramebuffer<Colour>& fb) {
    const std::size_t row = std::size_t(fb.width()) * sizeof(Colour);
    for (int r = 0; r < fb.height(); ++r) {
        const auto* p = static_cast<const std::byte*>(v.data) + std::ptrdiff_t(r) * v.stride_bytes;
        const auto* q = reinterpret_cast<const std::byte*>(fb.colour_pixels().data()) + std::size_t(r) * row;
        const auto* pd = static_cast<const std::byte*>(d.data) + std::ptrdiff_t(r) * d.stride_bytes;
        const auto* qd =
            reinterpret_cast<const std::byte*>(fb.depth_values().data()) + std::size_t(r) * 4 * std::size_t(fb.width());
        if (!std::equal(p, p + row, q) || !std::equal(pd, pd + 4 * fb.width(), qd)) return false;
    }
    return true;
}

template <class Colour> void check_format(scanrast::PixelFormat format, glm::vec4 want_inside) {
    CAPTURE(scanrast::format_name(format));
    const glm::vec4 clear(0.0f, 0.0f, 0.0f, 1.0f);
    scanrast::BasicFramebuffer<Colour> owned(8, 8);
    owned.clear(clear);
    const Stats s = scanrast::draw_triangles(owned, std::span<const ClipVertex>(lower_left), reference_flat());
    CHECK(s.fragments_passed == 28);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            CAPTURE(x);
            CAPTURE(y);
            CHECK(owned.read(x, y) == (in_lower_left(x, y) ? want_inside : clear));
            CHECK(owned.depth(x, y) == (in_lower_left(x, y) ? 0.5f : 1.0f));
        }
    // The same triangle into a view with an odd stride at an odd address: the
    // same bytes, and not one guard byte changed.
    const int bytes = scanrast::pixel_bytes(format);
    test_support::GuardedView g(8, 8, format, 8 * bytes + 5, 8 * 4 + 1);
    g.view().clear(clear);
    CHECK(scanrast::draw_triangles(g.view(), std::span<const ClipVertex>(lower_left), reference_flat()) == s);
    CHECK(g.touched_guard_bytes() == 0);
    CHECK(same_bytes(g.colour, g.depth, owned));
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) CHECK(g.colour.read(x, y) == owned.read(x, y));
    // A lit mesh through draw(): the view gets what the owned framebuffer gets.
    Pipeline p = lit_pipeline(8, 8, Path::reference);
    const Mesh quad = screen_quad();
    owned.clear(clear);
    g.view().clear(clear);
    const Stats lit = scanrast::draw(owned, quad, p);
    CHECK(lit.fragments_passed == 64);
    CHECK(scanrast::draw(g.view(), quad, p) == lit);
    CHECK(g.touched_guard_bytes() == 0);
    CHECK(same_bytes(g.colour, g.depth, owned));
}

}  // namespace

TEST_CASE("formats: a known triangle into RGBA8, BGRA8 and RGBA32F, owned and as views with guard bytes") {
    const glm::vec4 c(0.2f, 0.6f, 1.0f, 0.8f);
    check_format<scanrast::Rgba8>(scanrast::PixelFormat::rgba8, scanrast::load_colour(scanrast::to_rgba8(c)));
    check_format<scanrast::Bgra8>(scanrast::PixelFormat::bgra8, scanrast::load_colour(scanrast::to_rgba8(c)));
    check_format<glm::vec4>(scanrast::PixelFormat::rgba32f, c);
    // BGRA8's bytes: B, G, R, A.
    scanrast::FramebufferBgra8 bgra(8, 8);
    scanrast::draw_triangles(bgra, std::span<const ClipVertex>(lower_left), reference_flat());
    unsigned char b[4];
    std::memcpy(b, &bgra.colour(0, 0), 4);
    CHECK(int(b[0]) == 255);
    CHECK(int(b[1]) == 153);
    CHECK(int(b[2]) == 51);
    CHECK(int(b[3]) == 204);
    // RGBA32F keeps values outside [0, 1] (the reference interpolates vertex colours as given).
    std::vector<ClipVertex> hdr = lower_left;
    for (ClipVertex& v : hdr) v.colour = {4.0f, -1.0f, 0.5f, 2.0f};
    scanrast::FramebufferF f(8, 8);
    scanrast::draw_triangles(f, std::span<const ClipVertex>(hdr), reference_flat());
    CHECK(f.colour(2, 3) == glm::vec4(4.0f, -1.0f, 0.5f, 2.0f));
    // A view without a depth buffer: every fragment passes, later ones on top.
    std::vector<scanrast::Rgba8> pixels(64);
    const scanrast::FramebufferView no_depth{{pixels.data(), 8, 8, 32, scanrast::PixelFormat::rgba8}};
    std::vector<ClipVertex> behind = lower_left;
    for (ClipVertex& v : behind) v.position.z = 0.9f;
    CHECK(scanrast::draw_triangles(no_depth, std::span<const ClipVertex>(lower_left), reference_flat())
              .fragments_passed == 28);
    for (ClipVertex& v : behind) v.colour = {1, 0, 0, 1};
    CHECK(scanrast::draw_triangles(no_depth, std::span<const ClipVertex>(behind), reference_flat()).fragments_passed ==
          28);
    CHECK(pixels[7 * 8 + 0] == scanrast::Rgba8{255, 0, 0, 255});  // window (0, 0): the later, farther one
}

TEST_CASE("views: a bad view is refused on both paths, naming what is wrong, nothing drawn") {
    std::vector<scanrast::Rgba8> pixels(64, scanrast::Rgba8{1, 2, 3, 4});
    const std::vector<scanrast::Rgba8> before = pixels;
    const Mesh quad = screen_quad();
    const struct {
        scanrast::FramebufferView view;
        const char* message;
    } cases[] = {
        {{{nullptr, 8, 8, 32, scanrast::PixelFormat::rgba8}}, "colour view pointer is null"},
        {{{pixels.data(), 8, 8, 31, scanrast::PixelFormat::rgba8}}, "colour view row stride 31 bytes is less than"},
        {{{pixels.data(), 8, 0, 32, scanrast::PixelFormat::rgba8}}, "colour view size 8x0 is outside"},
        {{{pixels.data(), 8, 8, 32, scanrast::PixelFormat(9)}}, "colour view format unknown (9)"},
        {{{pixels.data(), 4, 4, 32, scanrast::PixelFormat::rgba8}, {pixels.data(), 8, 8, 32}},
         "depth view size 8x8 differs from the colour view's 4x4"},
    };
    for (const auto& c : cases)
        for (const Path path : paths) {
            CAPTURE(c.message);
            CAPTURE(path_name(path));
            Options o = reference_flat();
            o.path = path;
            CHECK_THROWS_WITH_AS(scanrast::draw_triangles(c.view, std::span<const ClipVertex>(lower_left), o),
                                 doctest::Contains(c.message), scanrast::error);
            CHECK_THROWS_WITH_AS(scanrast::draw_indexed(c.view, std::span<const ClipVertex>(lower_left),
                                                        std::span<const std::uint32_t>(quad_indices.data(), 3), o),
                                 doctest::Contains(c.message), scanrast::error);
            Pipeline p = lit_pipeline(8, 8, path);
            CHECK_THROWS_WITH_AS(scanrast::draw(c.view, quad, p), doctest::Contains(c.message), scanrast::error);
            CHECK(pixels == before);
        }
}

TEST_CASE(
    "the built-in lighting on Path::fast with blending, a mask, material alpha, BGRA8 and views: as the reference") {
    const Mesh sphere = scanrast::uv_sphere(12, 24);
    Pipeline p = lit_pipeline(40, 30, Path::fast);
    p.view = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -3));
    p.material.alpha = 0.4f;
    for (const scanrast::Shading shading :
         {scanrast::Shading::flat, scanrast::Shading::gouraud, scanrast::Shading::phong})
        for (const scanrast::BlendMode mode :
             {scanrast::BlendMode::none, scanrast::BlendMode::alpha, scanrast::BlendMode::premultiplied,
              scanrast::BlendMode::additive, scanrast::BlendMode::multiply})
            for (const bool masked : {false, true}) {
                CAPTURE(int(shading));
                CAPTURE(scanrast::blend_name(mode));
                CAPTURE(masked);
                p.options.shading = shading;
                p.options.blend = mode;
                p.options.colour_mask = {};
                if (masked) p.options.colour_mask.b = false;
                Framebuffer fast = busy_framebuffer(40, 30), ref = fast, viewed = fast;
                scanrast::FramebufferBgra8 bgra(40, 30);
                bgra.clear({0.3f, 0.6f, 0.1f, 1.0f});
                scanrast::FramebufferBgra8 bgra_ref = bgra;
                p.options.path = Path::fast;
                const Stats sf = scanrast::draw(fast, sphere, p);
                scanrast::draw(bgra, sphere, p);
                scanrast::draw(viewed.view(), sphere, p);
                p.options.path = Path::reference;
                const Stats sr = scanrast::draw(ref, sphere, p);
                scanrast::draw(bgra_ref, sphere, p);
                CHECK(sf == sr);
                CHECK(sr.fragments_passed > 0);
                int far = 0;
                for (int y = 0; y < 30; ++y)
                    for (int x = 0; x < 40; ++x) {
                        const glm::vec4 d = glm::abs(fast.read(x, y) - ref.read(x, y));
                        const glm::vec4 e = glm::abs(bgra.read(x, y) - bgra_ref.read(x, y));
                        far += std::max({d.r, d.g, d.b, d.a, e.r, e.g, e.b, e.a}) > 1.5f / 255.0f;
                    }
                CHECK(far == 0);
                CHECK(same_pixels(fast, viewed));
            }
    // A Renderer queues them as draw() draws them.
    scanrast::Renderer r(2);
    p.options.path = Path::fast;
    p.options.threads = 2;
    p.options.blend = scanrast::BlendMode::alpha;
    Framebuffer a = busy_framebuffer(40, 30), b = a;
    r.draw(sphere, p);
    r.flush(a);
    p.options.path = Path::reference;
    scanrast::draw(b, sphere, p);
    int far = 0;
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) {
            const glm::vec4 d = glm::abs(a.read(x, y) - b.read(x, y));
            far += std::max({d.r, d.g, d.b, d.a}) > 1.5f / 255.0f;
        }
    CHECK(far == 0);
}

TEST_CASE("clip-space input on Path::fast with blending, a mask, BGRA8, views or alpha: as the reference draws it") {
    const std::vector<ClipVertex> v = full_viewport_quad(0.0f);
    std::vector<ClipVertex> translucent = v;
    for (std::size_t i = 0; i < translucent.size(); ++i)
        translucent[i].colour = {0.9f, 0.2f * float(i), 0.5f, 0.25f + 0.2f * float(i)};
    const auto corners = std::span<const ClipVertex>(translucent);
    const auto indices = std::span<const std::uint32_t>(quad_indices);
    for (const scanrast::BlendMode mode : {scanrast::BlendMode::none, scanrast::BlendMode::alpha,
                                           scanrast::BlendMode::additive, scanrast::BlendMode::multiply})
        for (const bool masked : {false, true}) {
            CAPTURE(scanrast::blend_name(mode));
            CAPTURE(masked);
            Options o;
            o.blend = mode;
            if (masked) o.colour_mask.g = false;
            Framebuffer fast = busy_framebuffer(16, 16), ref = fast;
            scanrast::FramebufferBgra8 bgra(16, 16);
            bgra.clear({0.3f, 0.6f, 0.1f, 1.0f});
            scanrast::FramebufferBgra8 bgra_ref = bgra;
            Framebuffer viewed = fast;
            scanrast::draw_indexed(fast, corners, indices, o);
            scanrast::draw_triangles(bgra, std::span<const ClipVertex>(translucent).first(3), o);
            scanrast::draw_indexed(viewed.view(), corners, indices, o);
            o.path = Path::reference;
            scanrast::draw_indexed(ref, corners, indices, o);
            scanrast::draw_triangles(bgra_ref, std::span<const ClipVertex>(translucent).first(3), o);
            int far = 0;
            for (int y = 0; y < 16; ++y)
                for (int x = 0; x < 16; ++x) {
                    const glm::vec4 d = glm::abs(fast.read(x, y) - ref.read(x, y));
                    const glm::vec4 e = glm::abs(bgra.read(x, y) - bgra_ref.read(x, y));
                    far += std::max({d.r, d.g, d.b, d.a, e.r, e.g, e.b, e.a}) > 1.5f / 255.0f;
                }
            CHECK(far == 0);
            CHECK(same_pixels(fast, viewed));
        }
}
