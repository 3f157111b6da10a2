// The fast path (fast/) against the reference:
// coverage identical pixel for pixel, colour within 1/255, depth within
// 1e-6, the same statistics; images bit-identical for any thread count.

#include <doctest/doctest.h>

#include "support/images.hpp"
#include "support/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <scanrast/scanrast.hpp>

namespace {

using scanrast::Framebuffer;
using test_support::same_pixels;

struct Comparison {
    int coverage_mismatches = 0, colour_mismatches = 0, depth_mismatches = 0, covered = 0;
};

// Covered = depth written below the clear value 1 (every test draws at depth < 1).
Comparison compare(const Framebuffer& fast, const Framebuffer& ref) {
    Comparison c;
    for (int y = 0; y < ref.height(); ++y)
        for (int x = 0; x < ref.width(); ++x) {
            const bool a = fast.depth(x, y) < 1.0f, b = ref.depth(x, y) < 1.0f;
            c.covered += b;
            c.coverage_mismatches += a != b;
            c.depth_mismatches += std::abs(fast.depth(x, y) - ref.depth(x, y)) > 1e-6f;
            const scanrast::Rgba8 p = fast.colour(x, y), q = ref.colour(x, y);
            c.colour_mismatches +=
                std::abs(p.r - q.r) > 1 || std::abs(p.g - q.g) > 1 || std::abs(p.b - q.b) > 1 || p.a != q.a;
        }
    return c;
}

// Draws m with p into two framebuffers cleared alike, on the fast path and
// the reference: the same statistics, depth within 1e-6 and colour within
// 1/255 at every pixel. Returns the reference's statistics (and the fast
// path's image in *fast_image if given).
scanrast::Stats check_fast_matches_reference(const scanrast::Mesh& m, const scanrast::Pipeline& p, int width,
                                             int height, float clear_depth, Framebuffer* fast_image = nullptr) {
    Framebuffer ref(width, height), fast(width, height);
    ref.clear({0, 0, 0, 1}, clear_depth);
    fast.clear({0, 0, 0, 1}, clear_depth);
    scanrast::Pipeline pr = p;
    pr.options.path = scanrast::Path::reference;
    const scanrast::Stats rs = scanrast::draw(ref, m, pr);
    const scanrast::Stats fs = scanrast::draw(fast, m, p);
    test_support::check_same_stats(fs, rs);
    int colour_mismatches = 0, depth_mismatches = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            depth_mismatches += std::abs(fast.depth(x, y) - ref.depth(x, y)) > 1e-6f;
            const scanrast::Rgba8 a = fast.colour(x, y), b = ref.colour(x, y);
            colour_mismatches += std::abs(a.r - b.r) > 1 || std::abs(a.g - b.g) > 1 || std::abs(a.b - b.b) > 1;
        }
    CHECK(depth_mismatches == 0);
    CHECK(colour_mismatches == 0);
    if (fast_image) *fast_image = fast;
    return rs;
}

}  // namespace

TEST_CASE("every standard scene: the fast path matches the reference") {
    for (const std::string_view name : scanrast::scene_names) {
        if (name == "textured") continue;  // its own case below: sampled in float, not double
        for (const scanrast::LightingModel model : {scanrast::LightingModel::opengl, scanrast::LightingModel::phong}) {
            CAPTURE(name);
            CAPTURE(int(model));
            const scanrast::Scene s = scanrast::make_scene(name);
            Framebuffer ref(s.width, s.height), fast(s.width, s.height);
            scanrast::Options ro;
            ro.path = scanrast::Path::reference;
            const scanrast::Stats rs = scanrast::render(s, ref, model, ro);
            const scanrast::Stats fs = scanrast::render(s, fast, model, scanrast::Options{});
            const Comparison c = compare(fast, ref);
            CHECK(c.covered > 100000);
            CHECK(c.coverage_mismatches == 0);
            CHECK(c.colour_mismatches == 0);
            CHECK(c.depth_mismatches == 0);
            test_support::check_same_stats(fs, rs);
            if (name == "dense" || name == "fill" || name == "blend") break;  // the phong run of these adds little
        }
    }
}

TEST_CASE("the textured scene: the fast path covers the reference's pixels, texels within 1/255 almost everywhere") {
    // At half size (a quarter of the pixels: the reference samples one at a
    // time). The fast path's footprint is computed in float where the
    // reference's is in double, so at a few pixels on a mip level's boundary
    // trilinear weights differ slightly.
    const scanrast::Scene s = scanrast::make_scene("textured");
    Framebuffer ref(s.width / 2, s.height / 2), fast(s.width / 2, s.height / 2);
    scanrast::Options ro;
    ro.path = scanrast::Path::reference;
    const scanrast::Stats rs = scanrast::render(s, ref, scanrast::LightingModel::opengl, ro);
    const scanrast::Stats fs = scanrast::render(s, fast, scanrast::LightingModel::opengl, scanrast::Options{});
    test_support::check_same_stats(fs, rs);
    int covered = 0, off = 0, far_off = 0, depth_off = 0;
    for (int y = 0; y < ref.height(); ++y)
        for (int x = 0; x < ref.width(); ++x) {
            depth_off += std::abs(fast.depth(x, y) - ref.depth(x, y)) > 1e-6f;
            if (ref.depth(x, y) == 1.0f) continue;
            ++covered;
            const scanrast::Rgba8 a = fast.colour(x, y), b = ref.colour(x, y);
            const int most = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
            off += most > 1;
            far_off += most > 8;
        }
    CHECK(covered > 200000);
    CHECK(depth_off == 0);
    CHECK(off * 1000 <= covered);
    CHECK(far_off == 0);
}

TEST_CASE("random meshes, every option: the fast path matches the reference") {
    const unsigned seed = 20261212;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int round = 0; round < 60; ++round) {
        CAPTURE(seed);
        CAPTURE(round);
        scanrast::Mesh m;
        const int n = 30;
        for (int i = 0; i < 3 * n; ++i) {
            // Some vertices behind the eye or past the far plane, so that clipping runs too.
            m.positions.push_back({3.0f * u(rng), 3.0f * u(rng), -3.0f + 2.9f * u(rng) + (i % 17 == 0 ? 4.0f : 0.0f)});
            m.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), 1.5f)));
            m.colours.push_back({0.5f + 0.5f * u(rng), 0.5f + 0.5f * u(rng), 0.5f + 0.5f * u(rng)});
            m.indices.push_back(std::uint32_t(i));
        }
        scanrast::Pipeline p;
        p.projection = glm::perspective(glm::radians(60.0f), 1.3f, 0.5f, 50.0f);
        p.lights = {scanrast::point_light({1, 2, 2}, {1, 0.9f, 0.8f}, {1, 0.1f, 0.01f}),
                    scanrast::spot_light({0, 0, 2}, {0, 0, -1}, 40.0f, 4.0f, {0.5f, 0.5f, 1.0f}),
                    scanrast::directional_light({-1, 1, 1}, {0.3f, 0.3f, 0.3f})};
        p.material = scanrast::materials::table[std::size_t(round) % scanrast::materials::table.size()].material;
        p.lighting_model = round % 2 ? scanrast::LightingModel::phong : scanrast::LightingModel::opengl;
        p.lighting = round % 5 != 4;
        scanrast::Options& o = p.options;
        o.cull = std::array{scanrast::CullMode::none, scanrast::CullMode::back, scanrast::CullMode::front}[round % 3];
        o.shading = round % 4 == 1 ? scanrast::Shading::flat : scanrast::Shading::gouraud;
        o.interpolation =
            round % 6 == 2 ? scanrast::Interpolation::screen_linear : scanrast::Interpolation::perspective;
        o.depth_func = std::array{scanrast::DepthFunc::less, scanrast::DepthFunc::lequal, scanrast::DepthFunc::greater,
                                  scanrast::DepthFunc::always}[round % 4];
        o.depth_write = round % 7 != 3;
        if (round % 8 == 5) o.viewport = scanrast::Viewport{13, -7, 90, 70};
        check_fast_matches_reference(m, p, 97, 71, o.depth_func == scanrast::DepthFunc::greater ? 0.0f : 1.0f);
    }
}

TEST_CASE("tiny overlapping triangles keep submission order, also drawn 16 at a time") {
    // Hundreds of triangles of a few pixels (boxes up to 4 x 4 or, every
    // other pair of rounds, up to 8 x 8) piled on a 12 x 12 pixel patch
    // across a band boundary (row 32), with few distinct depths: every pixel
    // is covered many times and depth ties are common, so any change of
    // order shows (with DepthFunc::always the last triangle must win).
    const unsigned seed = 20261217;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const int width = 40, height = 64;
    for (int round = 0; round < 32; ++round) {
        CAPTURE(seed);
        CAPTURE(round);
        scanrast::Mesh m;
        const float spread = round / 2 % 2 ? 7.6f : 3.8f;  // vertex extent below 4 or 8 pixels
        for (int t = 0; t < 400; ++t) {
            const float cx = 14.0f + 12.0f * u(rng), cy = 26.0f + 12.0f * u(rng);
            const float z = -0.5f + 0.25f * float(int(4.0f * u(rng)));
            for (int k = 0; k < 3; ++k) {
                const float x = cx + spread * (u(rng) - 0.5f), y = cy + spread * (u(rng) - 0.5f);
                m.positions.push_back({2.0f * x / float(width) - 1.0f, 2.0f * y / float(height) - 1.0f, z});
                m.colours.push_back({u(rng), u(rng), u(rng)});
                m.indices.push_back(std::uint32_t(m.indices.size()));
            }
        }
        scanrast::Pipeline p;
        p.lighting = false;
        scanrast::Options& o = p.options;
        o.cull = scanrast::CullMode::none;
        o.shading = round % 3 == 1 ? scanrast::Shading::flat : scanrast::Shading::gouraud;
        o.depth_func =
            std::array{scanrast::DepthFunc::always,   scanrast::DepthFunc::less,    scanrast::DepthFunc::lequal,
                       scanrast::DepthFunc::equal,    scanrast::DepthFunc::greater, scanrast::DepthFunc::gequal,
                       scanrast::DepthFunc::notequal, scanrast::DepthFunc::never}[round % 8];
        o.depth_write = round % 16 < 12;
        o.depth_test = round % 16 != 15;
        const scanrast::Stats rs = check_fast_matches_reference(m, p, width, height, round % 2 ? 0.5f : 1.0f);
        CHECK(rs.fragments_shaded > 300);  // each pixel of the patch about three times
    }
}

TEST_CASE("the image is bit-identical for 1, 2, 3 and 8 threads") {
    for (const char* name : {"field", "fill", "sphere"}) {
        CAPTURE(name);
        const scanrast::Scene s = scanrast::make_scene(name);
        Framebuffer one(s.width, s.height);
        scanrast::Renderer r1(1);
        scanrast::render(s, one, r1);
        for (const int threads : {2, 3, 8}) {
            CAPTURE(threads);
            Framebuffer many(s.width, s.height);
            scanrast::Renderer r(threads);
            CHECK(r.threads() == threads);
            scanrast::Options o;
            o.threads = threads;
            scanrast::render(s, many, r, scanrast::LightingModel::opengl, o);
            CHECK(same_pixels(one, many));
            // A renderer reused for a second frame gives the same frame again.
            scanrast::render(s, many, r, scanrast::LightingModel::opengl, o);
            CHECK(same_pixels(one, many));
        }
    }
}

TEST_CASE("large draws: vertices lit as their triangles reach them, in any index order") {
    // A draw of more vertices than one task lights and bins is lit chunk by
    // chunk by the binning tasks that index each chunk first. Scrambled
    // vertex labels and triangle order make every task reach across the
    // whole mesh; a near plane through the sphere and a few NaN vertices
    // put outcodes in some chunks only.
    const unsigned seed = 20261217;
    std::mt19937 rng(seed);
    for (const bool scrambled : {false, true}) {
        for (const scanrast::Shading shading : {scanrast::Shading::gouraud, scanrast::Shading::phong}) {
            CAPTURE(seed);
            CAPTURE(scrambled);
            CAPTURE(int(shading));
            scanrast::Mesh m = scanrast::uv_sphere(96, 192);
            REQUIRE(m.positions.size() > scanrast::fast::small_draw_vertices);
            if (scrambled) {
                std::vector<std::uint32_t> label(m.positions.size());
                for (std::uint32_t i = 0; i < label.size(); ++i) label[i] = i;
                std::shuffle(label.begin(), label.end(), rng);
                scanrast::Mesh s = m;
                for (std::size_t i = 0; i < label.size(); ++i) {
                    s.positions[label[i]] = m.positions[i];
                    s.normals[label[i]] = m.normals[i];
                }
                std::vector<std::size_t> order(m.triangle_count());
                for (std::size_t t = 0; t < order.size(); ++t) order[t] = t;
                std::shuffle(order.begin(), order.end(), rng);
                for (std::size_t t = 0; t < order.size(); ++t)
                    for (int k = 0; k < 3; ++k)
                        s.indices[3 * t + std::size_t(k)] = label[m.indices[3 * order[t] + std::size_t(k)]];
                m = std::move(s);
            }
            for (const std::size_t i : {std::size_t(5), std::size_t(9000), m.positions.size() - 7})
                m.positions[i].x = std::nanf("");
            scanrast::Pipeline p;
            p.view = glm::lookAt(glm::vec3(0.3f, 0.2f, 1.6f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
            p.projection = glm::perspective(glm::radians(70.0f), 1.5f, 0.7f, 10.0f);  // the near plane cuts the sphere
            p.lights = {scanrast::point_light({1.0f, 2.0f, 3.0f}, {1.0f, 1.0f, 1.0f})};
            p.options.shading = shading;
            Framebuffer first(192, 128), fb(192, 128);
            for (const int threads : {1, 2, 3, 8}) {
                CAPTURE(threads);
                p.options.threads = threads;
                const scanrast::Stats rs = check_fast_matches_reference(m, p, 192, 128, 1.0f, &fb);
                CHECK(rs.clipped > 10);
                CHECK(rs.dropped_non_finite >= 3);
                CHECK(rs.rasterized > 1000);
                if (threads == 1)
                    first = fb;
                else
                    CHECK(same_pixels(fb, first));
            }
        }
    }
}

TEST_CASE("Renderer: bad input is refused before anything is drawn") {
    scanrast::Renderer r(2);
    scanrast::Mesh m = scanrast::uv_sphere(4, 8);
    m.indices.push_back(9999);
    m.indices.push_back(0);
    m.indices.push_back(1);
    scanrast::Pipeline p;
    p.options.threads = 2;
    Framebuffer fb(8, 8);
    fb.clear({0.25f, 0.5f, 0.75f, 1.0f});
    const Framebuffer before = fb;
    // Index values are checked by flush(), which reads them anyway, before any pixel changes,
    // with the reference's message: the first bad index and its position.
    scanrast::Mesh good = scanrast::uv_sphere(4, 8);
    r.clear({0, 0, 0, 1});
    r.draw(good, p);
    r.draw(m, p);
    const std::string expected = "mesh index 9999 at position " + std::to_string(good.indices.size());
    CHECK_THROWS_WITH_AS(r.flush(fb), doctest::Contains(expected.c_str()), scanrast::error);
    CHECK(same_pixels(fb, before));
    // The queue is dropped with the error: the next flush draws only what is queued after it.
    CHECK(r.flush(fb).triangles_in == 0);
    CHECK(same_pixels(fb, before));
    p.options.viewport = scanrast::Viewport{0, 0, 0, 10};
    r.draw(good, p);
    CHECK_THROWS_AS(r.flush(fb), scanrast::error);
    CHECK(same_pixels(fb, before));
    CHECK(r.flush(fb).triangles_in == 0);
    // A large draw (lit chunk by chunk as binning reaches it): one chunk of
    // triangles all out of range, a later one with one bad index; the first
    // bad index is named.
    scanrast::Mesh big = scanrast::uv_sphere(96, 192);
    REQUIRE(big.positions.size() > scanrast::fast::small_draw_vertices);
    const std::size_t from = 3 * scanrast::fast::triangle_chunk, to = 6 * scanrast::fast::triangle_chunk;
    REQUIRE(big.indices.size() > to + 3);
    for (std::size_t k = from; k < to; ++k) big.indices[k] = std::uint32_t(big.positions.size() + k);
    big.indices[to + 1] = 4000000000u;
    for (const int threads : {1, 2}) {
        scanrast::Renderer rt(threads);
        scanrast::Pipeline pt;
        pt.options.threads = threads;
        rt.draw(big, pt);
        const std::string first =
            "mesh index " + std::to_string(big.positions.size() + from) + " at position " + std::to_string(from);
        CHECK_THROWS_WITH_AS(rt.flush(fb), doctest::Contains(first.c_str()), scanrast::error);
        CHECK(same_pixels(fb, before));
    }
}

TEST_CASE("per-pixel Phong in lanes matches the reference's per-fragment lighting") {
    for (const scanrast::LightingModel model : {scanrast::LightingModel::phong, scanrast::LightingModel::opengl}) {
        for (const bool clipped : {false, true}) {
            CAPTURE(int(model));
            CAPTURE(clipped);
            const scanrast::Scene s = scanrast::make_scene("field");
            scanrast::Options fo;
            fo.shading = scanrast::Shading::phong;
            scanrast::Options ro = fo;
            ro.path = scanrast::Path::reference;
            Framebuffer ref(480, 270), fast(480, 270);
            scanrast::Scene scene = s;
            if (clipped)
                scene.eye = {0.85f, 0.0f, 0.85f};  // 0.095 from the sphere at (0.5, 0, 0.5): the near plane cuts it
            const scanrast::Stats rs = scanrast::render(scene, ref, model, ro);
            const scanrast::Stats fs = scanrast::render(scene, fast, model, fo);
            test_support::check_same_stats(fs, rs);
            const Comparison c = compare(fast, ref);
            CHECK(c.covered > 1000);
            CHECK(c.coverage_mismatches == 0);
            CHECK(c.colour_mismatches == 0);
            CHECK(c.depth_mismatches == 0);
            if (clipped) CHECK(rs.clipped > 0);
            // Per-pixel shading differs from Gouraud: the test compares what it means to.
            Framebuffer gouraud(480, 270);
            scanrast::render(scene, gouraud, model, scanrast::Options{});
            CHECK_FALSE(same_pixels(gouraud, fast));
        }
    }
}

TEST_CASE("per-pixel Phong lights each pixel's last passing fragment: layers, exact depth ties, a clipped polygon") {
    // The fast path records which triangle each pixel shows and lights it
    // once (fast/raster.hpp, DeferredPixels). Quads facing the eye at a few
    // depths, each twice at exactly the same depth with another normal (so
    // which one wins a tie shows in the colour), one large and one cut into
    // small triangles, and between them a triangle through the near plane
    // (clipped: drawn from the chunk's pool of clipped triangles, in
    // submission order as the others).
    scanrast::Mesh m;
    const auto quad = [&](float z, float half, int cells, glm::vec3 normal) {
        const std::uint32_t base = std::uint32_t(m.positions.size());
        for (int j = 0; j <= cells; ++j)
            for (int i = 0; i <= cells; ++i) {
                const float u = float(i) / float(cells), v = float(j) / float(cells);
                m.positions.push_back({half * (2.0f * u - 1.0f), half * (2.0f * v - 1.0f), z});
                m.normals.push_back(normal + glm::vec3(0.3f * u, 0.2f * v, 0.0f));
            }
        for (int j = 0; j < cells; ++j)
            for (int i = 0; i < cells; ++i) {
                const std::uint32_t a = base + std::uint32_t(j * (cells + 1) + i), b = a + std::uint32_t(cells + 1);
                m.indices.insert(m.indices.end(), {a, a + 1, b + 1, a, b + 1, b});
            }
    };
    quad(-3.0f, 2.0f, 1, {0.0f, 0.0f, 1.0f});
    quad(-3.0f, 2.0f, 1, {0.6f, 0.0f, 0.8f});  // ties the one before at every pixel
    {                                          // through the near plane
        const std::uint32_t base = std::uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {{-1.0f, -1.0f, -0.1f}, {1.5f, -0.5f, -4.0f}, {0.0f, 1.5f, -4.0f}});
        m.normals.insert(m.normals.end(), 3, {0.0f, 0.3f, 1.0f});
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
    }
    quad(-2.0f, 0.8f, 12, {0.0f, -0.5f, 1.0f});
    quad(-2.0f, 0.8f, 12, {-0.5f, 0.0f, 1.0f});  // ties the one before
    quad(-2.5f, 1.5f, 1, {0.2f, 0.2f, 1.0f});    // behind the small quads: fails the depth test there
    scanrast::Pipeline p;
    p.projection = glm::perspective(glm::radians(60.0f), 4.0f / 3.0f, 0.5f, 10.0f);
    p.lights = {scanrast::point_light({1.0f, 2.0f, 1.0f}, {1.0f, 1.0f, 1.0f})};
    p.material.shininess = 40.0f;
    p.options.shading = scanrast::Shading::phong;
    for (const scanrast::LightingModel model : {scanrast::LightingModel::opengl, scanrast::LightingModel::phong}) {
        CAPTURE(int(model));
        p.lighting_model = model;
        Framebuffer images[2]{Framebuffer(160, 120), Framebuffer(160, 120)};
        int k = 0;
        for (const scanrast::DepthFunc f : {scanrast::DepthFunc::less, scanrast::DepthFunc::lequal}) {
            CAPTURE(int(f));
            p.options.depth_func = f;
            for (const int threads : {1, 2}) {
                p.options.threads = threads;
                const scanrast::Stats rs = check_fast_matches_reference(m, p, 160, 120, 1.0f, &images[k]);
                CHECK(rs.clipped > 0);
            }
            ++k;
        }
        CHECK_FALSE(same_pixels(images[0], images[1]));  // the ties went the other way
    }
}
