// Comparison with Mesa's llvmpipe: raw clip-space triangles and the `sphere`
// scene rendered by the reference program (tests/data/gl-anchor, see its
// README), against scanrast's reference pipeline. Coverage must be identical
// (every raw vertex lies on the 1/256 window grid) and colour within 2/255.

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <scanrast/io/image.hpp>
#include <scanrast/io/raw.hpp>
#include <scanrast/scanrast.hpp>

namespace {

const std::string data_dir = std::string(SCANRAST_TEST_DATA_DIR) + "/gl-anchor/";

int max_channel_difference(scanrast::Rgba8 a, scanrast::Rgba8 b) {
    return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

}  // namespace

TEST_CASE("raw triangles: coverage and depth identical to llvmpipe, colour within 2/255") {
    for (const char* name : {"shared-edge", "fan", "ties", "grid-jitter", "gradient", "perspective", "depth-order"}) {
        CAPTURE(name);
        const scanrast::RawTriangles raw = scanrast::read_raw_triangles(data_dir + name + ".txt");
        scanrast::Framebuffer fb(raw.width, raw.height);
        scanrast::render_raw(raw, fb);
        const scanrast::Framebuffer ref = scanrast::read_image_rgba8(data_dir + name + ".png");
        REQUIRE(ref.width() == fb.width());
        REQUIRE(ref.height() == fb.height());
        // llvmpipe's 24-bit depth read back as float: covered where below 1.
        const std::vector<float> ref_depth = scanrast::read_depth_f32(data_dir + name + ".f32", raw.width, raw.height);
        int covered = 0, coverage_mismatches = 0, colour_mismatches = 0, depth_mismatches = 0;
        for (int y = 0; y < fb.height(); ++y)
            for (int x = 0; x < fb.width(); ++x) {
                const float rd = ref_depth[std::size_t(y) * std::size_t(raw.width) + std::size_t(x)];
                const float d = fb.depth(x, y);
                const bool ref_covered = rd < 1.0f, ours_covered = d < 1.0f;
                covered += ours_covered;
                coverage_mismatches += ref_covered != ours_covered;
                // 24-bit unorm quantization: half a step is 2^-25.
                depth_mismatches += std::abs(rd - d) > 1.0f / (1 << 23);
                colour_mismatches += max_channel_difference(fb.colour(x, y), ref.colour(x, y)) > 2;
            }
        CHECK(covered > 0);
        CHECK(coverage_mismatches == 0);
        CHECK(depth_mismatches == 0);
        CHECK(colour_mismatches == 0);
    }
}

TEST_CASE("sphere scene, opengl lighting: coverage identical to llvmpipe, colour within 2/255") {
    const scanrast::Scene s = scanrast::make_scene("sphere");
    scanrast::Framebuffer fb(s.width, s.height);
    scanrast::render(s, fb, scanrast::LightingModel::opengl);
    const scanrast::Framebuffer ref = scanrast::read_image_rgba8(data_dir + "sphere-opengl.png");
    REQUIRE(ref.width() == fb.width());
    REQUIRE(ref.height() == fb.height());
    const auto lit = [](scanrast::Rgba8 c) { return c.r != 0 || c.g != 0 || c.b != 0; };
    int covered = 0, coverage_mismatches = 0, colour_mismatches = 0;
    for (int y = 0; y < fb.height(); ++y)
        for (int x = 0; x < fb.width(); ++x) {
            covered += lit(fb.colour(x, y));
            coverage_mismatches += lit(fb.colour(x, y)) != lit(ref.colour(x, y));
            colour_mismatches += max_channel_difference(fb.colour(x, y), ref.colour(x, y)) > 2;
        }
    // The unit sphere at distance 3 under a 45 degree field of view covers
    // pi (1024 / 2 / (tan(22.5 deg) sqrt(8)))^2 ~ 473,000 pixels... within a few percent.
    const double r_px = 512.0 / (std::tan(3.14159265358979 / 8.0) * std::sqrt(8.0));
    CHECK(std::abs(covered - 3.14159265358979 * r_px * r_px) < 0.03 * 3.14159265358979 * r_px * r_px);
    CHECK(coverage_mismatches == 0);
    CHECK(colour_mismatches == 0);
}

TEST_CASE("textured raw triangles: within 2/255 of llvmpipe on 99.9 % of pixels without mipmaps, 99 % with") {
    struct Case {
        const char* input;
        const char* image;
        scanrast::Filter min, mag;
        scanrast::Wrap wrap;
    };
    using scanrast::Filter;
    using scanrast::Wrap;
    const Case cases[] = {
        {"textured-quad", "textured-quad-repeat-nearest", Filter::nearest, Filter::nearest, Wrap::repeat},
        {"textured-quad", "textured-quad-clamp", Filter::linear, Filter::linear, Wrap::clamp_to_edge},
        {"textured-quad", "textured-quad-mirror", Filter::linear, Filter::linear, Wrap::mirrored_repeat},
        {"textured-perspective", "textured-perspective-nearest", Filter::nearest, Filter::nearest, Wrap::repeat},
        {"textured-perspective", "textured-perspective-linear", Filter::linear, Filter::linear, Wrap::repeat},
        {"textured-perspective", "textured-perspective-nearest_mipmap_nearest", Filter::nearest_mipmap_nearest,
         Filter::linear, Wrap::repeat},
        {"textured-perspective", "textured-perspective-linear_mipmap_nearest", Filter::linear_mipmap_nearest,
         Filter::linear, Wrap::repeat},
        {"textured-perspective", "textured-perspective-nearest_mipmap_linear", Filter::nearest_mipmap_linear,
         Filter::linear, Wrap::repeat},
        {"textured-perspective", "textured-perspective-linear_mipmap_linear", Filter::linear_mipmap_linear,
         Filter::linear, Wrap::repeat},
    };
    const scanrast::Texture checker = scanrast::read_texture(data_dir + "checker.png");
    for (const Case& c : cases)
        for (const scanrast::Path path : {scanrast::Path::reference, scanrast::Path::fast}) {
            CAPTURE(c.image);
            CAPTURE(int(path));
            const scanrast::RawTriangles raw =
                scanrast::read_raw_triangles(data_dir + c.input + ".txt", scanrast::RawFormat::xyzwrgbauv);
            scanrast::RawOptions o;
            o.texture = &checker;
            o.sampler = {.min_filter = c.min, .mag_filter = c.mag, .wrap_s = c.wrap, .wrap_t = c.wrap};
            o.path = path;
            scanrast::Framebuffer fb(raw.width, raw.height);
            scanrast::render_raw(raw, fb, o);
            const scanrast::Framebuffer ref = scanrast::read_image_rgba8(data_dir + c.image + ".png");
            REQUIRE(ref.width() == fb.width());
            int covered = 0, within = 0;
            for (int y = 0; y < fb.height(); ++y)
                for (int x = 0; x < fb.width(); ++x) {
                    const bool lit = ref.colour(x, y).r + ref.colour(x, y).g + ref.colour(x, y).b > 0;
                    covered += lit;
                    within += lit && max_channel_difference(fb.colour(x, y), ref.colour(x, y)) <= 2;
                }
            CHECK(covered > 3000);
            const bool mipmapped = c.min != Filter::nearest && c.min != Filter::linear;
            const double agreement = double(within) / double(covered);
            const std::string report = std::string(c.image) +
                                       (path == scanrast::Path::fast ? " fast: " : " reference: ") +
                                       std::to_string(100.0 * agreement) + " % of " + std::to_string(covered) +
                                       " pixels within 2/255 of llvmpipe";
            MESSAGE(report);
            // Mip-mapped: llvmpipe takes lambda from 2 x 2 quad differences and
            // filters with 8-bit weights; scanrast from the exact derivatives.
            CHECK(agreement >= (mipmapped ? 0.99 : 0.999));  // measured: 99.49-99.70 % mip-mapped
        }
}
