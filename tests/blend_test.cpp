// Blending and the colour write mask (blend.hpp): each mode's equation, on
// 8-bit pixels (the clamped source blended with byte / 255 and rounded once)
// and on float pixels (nothing clamped), each channel of the mask, and
// stacks of translucent layers drawn by the reference against answers
// computed by hand.

#include <doctest/doctest.h>

#include "support/images.hpp"
#include "support/random.hpp"

#include <scanrast/blend.hpp>
#include <scanrast/framebuffer.hpp>
#include <scanrast/pipeline.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace {

using scanrast::Bgra8;
using scanrast::BlendMode;
using scanrast::ColourMask;
using scanrast::Rgba8;

const float qnan = std::numeric_limits<float>::quiet_NaN();

Rgba8 blended8(Rgba8 dst, glm::vec4 src, BlendMode m, ColourMask mask = {}) {
    scanrast::write_fragment(dst, src, m, mask);
    return dst;
}

// Two triangles covering the whole framebuffer, every pixel once, in colour c.
std::vector<scanrast::ClipVertex> full_screen(glm::vec4 c) {
    const auto v = [&](float x, float y) {
        scanrast::ClipVertex p;
        p.position = glm::vec4(x, y, 0.0f, 1.0f);
        p.colour = c;
        return p;
    };
    return {v(-1, -1), v(1, -1), v(1, 1), v(-1, -1), v(1, 1), v(-1, 1)};
}

scanrast::Options layer_options(BlendMode m, ColourMask mask = {}) {
    scanrast::Options o;
    o.path = scanrast::Path::reference;
    o.cull = scanrast::CullMode::none;
    o.depth_test = false;                 // every layer reaches the colour buffer
    o.shading = scanrast::Shading::flat;  // the vertex colour exactly, not an interpolation of three equal ones
    o.blend = m;
    o.colour_mask = mask;
    return o;
}

template <class Target> void draw_layer(Target& fb, glm::vec4 c, BlendMode m, ColourMask mask = {}) {
    const std::vector<scanrast::ClipVertex> v = full_screen(c);
    const scanrast::Stats s =
        scanrast::draw_triangles(fb, std::span<const scanrast::ClipVertex>(v), layer_options(m, mask));
    REQUIRE(s.fragments_passed == std::uint64_t(4 * 3));
}

}  // namespace

TEST_CASE("blend(): each mode's equation, the same factors for alpha (exact dyadic values)") {
    const glm::vec4 src(0.5f, 0.25f, 1.0f, 0.5f), dst(0.25f, 0.5f, 0.75f, 1.0f);
    CHECK(scanrast::blend(BlendMode::none, src, dst) == src);
    // src x src.a + dst x (1 - src.a)
    CHECK(scanrast::blend(BlendMode::alpha, src, dst) == glm::vec4(0.375f, 0.375f, 0.875f, 0.75f));
    // src + dst x (1 - src.a)
    CHECK(scanrast::blend(BlendMode::premultiplied, src, dst) == glm::vec4(0.625f, 0.5f, 1.375f, 1.0f));
    CHECK(scanrast::blend(BlendMode::additive, src, dst) == glm::vec4(0.75f, 0.75f, 1.75f, 1.5f));
    CHECK(scanrast::blend(BlendMode::multiply, src, dst) == glm::vec4(0.125f, 0.125f, 0.75f, 0.5f));
    CHECK(scanrast::blend_name(BlendMode::premultiplied) == "premultiplied");
    // The defaults draw as before: no blending, every channel.
    const scanrast::Options o;
    CHECK(o.blend == BlendMode::none);
    CHECK(o.colour_mask == ColourMask{true, true, true, true});
    CHECK(o.raster_state().blend == BlendMode::none);
    CHECK(o.raster_state().colour_mask.all());
    scanrast::Options p;
    p.blend = BlendMode::multiply;
    p.colour_mask.g = false;
    CHECK(p.raster_state().blend == BlendMode::multiply);
    CHECK_FALSE(p.raster_state().colour_mask.g);
    CHECK_FALSE(p.raster_state().colour_mask.all());
}

TEST_CASE("8-bit pixels: the clamped float source blended with byte / 255 in float, rounded once") {
    const Rgba8 dst{64, 128, 5, 255};
    // none: the source as store_colour stores it.
    CHECK(blended8(dst, glm::vec4(0.2f, 1.5f, -1.0f, 0.5f), BlendMode::none) == Rgba8{51, 255, 0, 128});
    // alpha, src a = 0.75: r = 0.3 x 0.75 x 255 + 64 x 0.25 = 57.375 + 16 = 73.375 -> 73;
    // g = 0 + 32 = 32; b = 57.375 + 1.25 = 58.625 -> 59 (rounding the two products apart gives 57 + 1 = 58);
    // a = 0.75 x 0.75 x 255 + 255 x 0.25 = 143.4375 + 63.75 = 207.1875 -> 207.
    CHECK(blended8(dst, glm::vec4(0.3f, 0.0f, 0.3f, 0.75f), BlendMode::alpha) == Rgba8{73, 32, 59, 207});
    // premultiplied, src a = 0.5: r = 0.25 x 255 + 32 = 95.75 -> 96; g = 0 + 64 = 64; b = 127.5 + 2.5 = 130;
    // a = 127.5 + 127.5 = 255.
    CHECK(blended8(dst, glm::vec4(0.25f, 0.0f, 0.5f, 0.5f), BlendMode::premultiplied) == Rgba8{96, 64, 130, 255});
    // additive: r = 0.25 x 255 + 64 = 127.75 -> 128; g = 255 + 128, clamped; b = 0 + 5; a clamped.
    CHECK(blended8(dst, glm::vec4(0.25f, 1.0f, 0.0f, 0.25f), BlendMode::additive) == Rgba8{128, 255, 5, 255});
    // multiply: r = 64 x 0.5 = 32; g = 128 x 0.25 = 32; b = 5 x 1 = 5; a = 255 x 0.2 = 51.
    CHECK(blended8(dst, glm::vec4(0.5f, 0.25f, 1.0f, 0.2f), BlendMode::multiply) == Rgba8{32, 32, 5, 51});
    // The source is clamped to [0, 1] before blending, NaN as 0 (as OpenGL clamps for unorm buffers):
    // alpha 2 acts as 1 (the source alone), -1 as 0 (the destination alone).
    CHECK(blended8(dst, glm::vec4(1.5f, -0.5f, qnan, 2.0f), BlendMode::alpha) == Rgba8{255, 0, 0, 255});
    CHECK(blended8(dst, glm::vec4(1.5f, -0.5f, qnan, -1.0f), BlendMode::alpha) == dst);
    CHECK(blended8(dst, glm::vec4(qnan, qnan, qnan, qnan), BlendMode::alpha) == dst);
    CHECK(blended8(dst, glm::vec4(-3.0f, 9.0f, qnan, 0.0f), BlendMode::additive) == Rgba8{64, 255, 5, 255});
    // BGRA8: the same values, in its byte order.
    Bgra8 b{5, 128, 64, 255};
    scanrast::write_fragment(b, glm::vec4(0.3f, 0.0f, 0.3f, 0.75f), BlendMode::alpha, {});
    CHECK(b == Bgra8{59, 32, 73, 207});
}

TEST_CASE("float pixels: the blend in float, nothing clamped; NaN stored as 0") {
    const auto f = [](glm::vec4 dst, glm::vec4 src, BlendMode m, ColourMask mask = {}) {
        scanrast::write_fragment(dst, src, m, mask);
        return dst;
    };
    const glm::vec4 one(1.0f);
    CHECK(f(one, glm::vec4(1.5f, -0.5f, 2.0f, 0.5f), BlendMode::alpha) == glm::vec4(1.25f, 0.25f, 1.5f, 0.75f));
    CHECK(f(one, glm::vec4(4.0f, -2.0f, 0.0f, 3.0f), BlendMode::none) == glm::vec4(4.0f, -2.0f, 0.0f, 3.0f));
    CHECK(f(glm::vec4(2.0f, 3.0f, -1.0f, 1.0f), glm::vec4(8.0f, 0.5f, 0.5f, 0.5f), BlendMode::additive) ==
          glm::vec4(10.0f, 3.5f, -0.5f, 1.5f));
    CHECK(f(glm::vec4(2.0f, 3.0f, -1.0f, 1.0f), glm::vec4(8.0f, 0.5f, 0.5f, 0.5f), BlendMode::multiply) ==
          glm::vec4(16.0f, 1.5f, -0.5f, 0.5f));
    CHECK(f(glm::vec4(2.0f), glm::vec4(1.0f, 2.0f, 3.0f, 2.0f), BlendMode::premultiplied) ==
          glm::vec4(-1.0f, 0.0f, 1.0f, 0.0f));  // 1 - src.a = -1: not clamped either
    // NaN in, 0 out, in the channel it reaches; a NaN alpha reaches every channel under alpha blending.
    CHECK(f(one, glm::vec4(qnan, 0.5f, 0.5f, 1.0f), BlendMode::additive) == glm::vec4(0.0f, 1.5f, 1.5f, 2.0f));
    CHECK(f(one, glm::vec4(0.5f, 0.5f, 0.5f, qnan), BlendMode::alpha) == glm::vec4(0.0f));
    const float inf = std::numeric_limits<float>::infinity();
    CHECK(f(one, glm::vec4(inf, 0.0f, 0.0f, 1.0f), BlendMode::none) == glm::vec4(inf, 0.0f, 0.0f, 1.0f));
}

TEST_CASE("colour mask: a masked channel keeps its stored value exactly, in every mode and format") {
    for (const BlendMode m :
         {BlendMode::none, BlendMode::alpha, BlendMode::premultiplied, BlendMode::additive, BlendMode::multiply}) {
        CAPTURE(scanrast::blend_name(m));
        for (int c = 0; c < 4; ++c) {
            CAPTURE(c);
            ColourMask only{c == 0, c == 1, c == 2, c == 3}, all_but{c != 0, c != 1, c != 2, c != 3};
            const glm::vec4 src(0.9f, 0.1f, 0.7f, 0.6f);
            const Rgba8 dst{10, 20, 30, 40};
            const Rgba8 full = blended8(dst, src, m);
            const Rgba8 one = blended8(dst, src, m, only), rest = blended8(dst, src, m, all_but);
            for (int k = 0; k < 4; ++k) {
                const auto ch = [k](Rgba8 p) { return std::array<int, 4>{p.r, p.g, p.b, p.a}[std::size_t(k)]; };
                CHECK(ch(one) == (k == c ? ch(full) : ch(dst)));
                CHECK(ch(rest) == (k == c ? ch(dst) : ch(full)));
            }
            // Float: the stored bits themselves (here -0.0 and a value no blend gives back).
            const glm::vec4 fdst(-0.0f, 0.123456789f, 7.0f, 1e-30f);
            glm::vec4 ffull = fdst, fone = fdst;
            scanrast::write_fragment(ffull, src, m, {});
            scanrast::write_fragment(fone, src, m, only);
            for (int k = 0; k < 4; ++k) {
                const float want = k == c ? ffull[k] : fdst[k];
                CHECK(std::memcmp(&fone[k], &want, 4) == 0);
            }
        }
    }
    // Nothing written at all.
    CHECK(blended8(Rgba8{1, 2, 3, 4}, glm::vec4(1.0f), BlendMode::none, {false, false, false, false}) ==
          Rgba8{1, 2, 3, 4});
}

TEST_CASE("a stack of translucent layers on 8-bit targets: each layer rounded once, as computed by hand") {
    // Layer k (colour, alpha) over black with alpha 1, alpha blending; the
    // stored byte after each layer: round(255 (c a + d (1 - a))) with d the
    // byte before / 255. E.g. layer 0: r = 255 x 0.2 = 51, a = 255 (0.04 +
    // 0.8) = 214.2 -> 214; layer 1: r = 51 x 0.6 = 30.6 -> 31, g = 102,
    // a = 40.8 + 214 x 0.6 = 169.2 -> 169. No value is within 0.1 of a tie.
    struct Layer {
        glm::vec4 colour;
        Rgba8 after;
    };
    const Layer layers[] = {
        {{1, 0, 0, 0.2f}, {51, 0, 0, 214}},     {{0, 1, 0, 0.4f}, {31, 102, 0, 169}},
        {{0, 0, 1, 0.6f}, {12, 41, 153, 159}},  {{1, 1, 1, 0.2f}, {61, 84, 173, 137}},
        {{1, 0, 1, 0.8f}, {216, 17, 239, 191}}, {{0, 1, 1, 0.4f}, {130, 112, 245, 155}},
        {{1, 1, 0, 0.6f}, {205, 198, 98, 154}}, {{0, 0, 0, 0.2f}, {164, 158, 78, 133}},
    };
    scanrast::Framebuffer rgba(4, 3);
    scanrast::FramebufferBgra8 bgra(4, 3);
    // A view with an odd stride over the caller's memory, no depth buffer.
    std::vector<std::byte> memory(3 * 21 + 1);
    const scanrast::FramebufferView view{{memory.data() + 1, 4, 3, 21, scanrast::PixelFormat::rgba8}};
    rgba.clear({0, 0, 0, 1});
    bgra.clear({0, 0, 0, 1});
    view.clear({0, 0, 0, 1});
    for (const Layer& l : layers) {
        draw_layer(rgba, l.colour, BlendMode::alpha);
        draw_layer(bgra, l.colour, BlendMode::alpha);
        draw_layer(view, l.colour, BlendMode::alpha);
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) {
                CHECK(rgba.colour(x, y) == l.after);
                CHECK(bgra.colour(x, y) == Bgra8{l.after.b, l.after.g, l.after.r, l.after.a});
                CHECK(view.colour.read(x, y) == scanrast::load_colour(l.after));
            }
    }
    // White at alpha 0.2, ten times: d <- round(51 + 0.8 d). The exact
    // (unrounded) stack is 255 (1 - 0.8^n); one rounding per layer keeps
    // within the sum of half a unit times 0.8^k of it, below 2.5.
    const int white[] = {51, 92, 125, 151, 172, 189, 202, 213, 221, 228};
    scanrast::Framebuffer fb(4, 3);
    fb.clear({0, 0, 0, 1});
    for (int n = 1; n <= 10; ++n) {
        CAPTURE(n);
        draw_layer(fb, {1, 1, 1, 0.2f}, BlendMode::alpha);
        CHECK(int(fb.colour(1, 2).r) == white[n - 1]);
        CHECK(int(fb.colour(3, 0).g) == white[n - 1]);
        CHECK(std::abs(white[n - 1] - 255.0 * (1.0 - std::pow(0.8, n))) < 2.5);
    }
    // Additive: the bytes add exactly, clamped at 255: 10 layers of (10, 20, 30, 40) / 255 from 0.
    fb.clear({0, 0, 0, 0});
    for (int n = 0; n < 10; ++n) draw_layer(fb, glm::vec4(10, 20, 30, 40) / 255.0f, BlendMode::additive);
    CHECK(fb.colour(0, 0) == Rgba8{100, 200, 255, 255});
    // Premultiplied, from transparent black: r = 51; 51 x 0.6 = 30.6 -> 31; 102 + 31 x 0.6 = 120.6 -> 121.
    fb.clear({0, 0, 0, 0});
    draw_layer(fb, {0.2f, 0.4f, 0, 0.4f}, BlendMode::premultiplied);
    CHECK(fb.colour(2, 1) == Rgba8{51, 102, 0, 102});
    draw_layer(fb, {0, 0.2f, 0.4f, 0.4f}, BlendMode::premultiplied);
    CHECK(fb.colour(2, 1) == Rgba8{31, 112, 102, 163});
    draw_layer(fb, {0.4f, 0, 0.2f, 0.4f}, BlendMode::premultiplied);
    CHECK(fb.colour(2, 1) == Rgba8{121, 67, 112, 200});
    // Multiply, twice by (128, 64, 255, 51) / 255 from (255, 200, 100, 255):
    // 128, 200 x 64 / 255 = 50.2 -> 50, 100, 51; then 128 x 128 / 255 = 64.25 -> 64, 50 x 64 / 255 = 12.55 -> 13,
    // 100, 51 x 51 / 255 = 10.2 -> 10.
    fb.clear(glm::vec4(255, 200, 100, 255) / 255.0f);
    draw_layer(fb, glm::vec4(128, 64, 255, 51) / 255.0f, BlendMode::multiply);
    CHECK(fb.colour(0, 2) == Rgba8{128, 50, 100, 51});
    draw_layer(fb, glm::vec4(128, 64, 255, 51) / 255.0f, BlendMode::multiply);
    CHECK(fb.colour(0, 2) == Rgba8{64, 13, 100, 10});
}

TEST_CASE("a stack of translucent layers on RGBA32F: the closed form, bit for bit, and HDR kept") {
    // Alpha blending of layers (c_k, a_k), k = 1..n, over b:
    //   rgb = sum_k c_k a_k prod_{j > k} (1 - a_j) + b prod_j (1 - a_j)
    //   a   = sum_k a_k^2  prod_{j > k} (1 - a_j) + b.a prod_j (1 - a_j)
    // With colours and alphas multiples of 1/4 every value fits a float: exact.
    const glm::vec4 layers[] = {{1, 0, 0.5f, 0.5f}, {0, 1, 0, 0.25f}, {0.5f, 0.5f, 1, 0.75f},
                                {1, 1, 1, 0.25f},   {0, 0, 0, 0.5f},  {0.25f, 0.75f, 0.5f, 0.75f},
                                {2, 4, 0.5f, 0.5f}};  // an HDR layer last: not clamped
    const glm::dvec4 background(0.25, 0.5, 0.75, 1.0);
    scanrast::FramebufferF fb(4, 3);
    fb.clear(glm::vec4(background));
    const std::size_t n = std::size(layers);
    for (std::size_t top = 1; top <= n; ++top) {
        CAPTURE(top);
        draw_layer(fb, layers[top - 1], BlendMode::alpha);
        glm::dvec4 want(0.0);
        for (std::size_t k = 0; k < top; ++k) {
            double keep = 1.0;
            for (std::size_t j = k + 1; j < top; ++j) keep *= 1.0 - layers[j].a;
            const glm::dvec4 c(layers[k]);
            want += glm::dvec4(glm::dvec3(c) * c.a, c.a * c.a) * keep;
        }
        double keep = 1.0;
        for (std::size_t j = 0; j < top; ++j) keep *= 1.0 - layers[j].a;
        want += background * keep;
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) CHECK(glm::dvec4(fb.colour(x, y)) == want);
    }
    CHECK(fb.colour(0, 0).g > 1.0f);  // the HDR layer shows
    // A mask without alpha keeps the background's alpha through the whole stack.
    fb.clear(glm::vec4(background));
    for (const glm::vec4& l : layers) draw_layer(fb, l, BlendMode::alpha, {true, true, true, false});
    CHECK(fb.colour(1, 1).a == 1.0f);
    // Additive and multiply in float: sums and products as they are.
    fb.clear(glm::vec4(0.0f));
    for (int i = 0; i < 6; ++i) draw_layer(fb, glm::vec4(0.5f, 1.0f, 2.0f, 0.25f), BlendMode::additive);
    CHECK(fb.colour(2, 2) == glm::vec4(3.0f, 6.0f, 12.0f, 1.5f));
    for (int i = 0; i < 3; ++i) draw_layer(fb, glm::vec4(0.5f, 2.0f, 0.25f, 4.0f), BlendMode::multiply);
    CHECK(fb.colour(2, 2) == glm::vec4(0.375f, 48.0f, 0.1875f, 96.0f));
}

TEST_CASE("8-bit pixels, random values: every mode is the exact blend in double, rounded once (fixed seed)") {
    // The oracle: the source clamped, dst = byte / 255, the equation in
    // double, round half to even of x 255. Cases within 1e-3 of a tie are
    // left out (float and double may round them apart).
    const std::uint64_t seed = 1300;
    CAPTURE(seed);
    test_support::Rng rng(seed);
    int compared = 0, skipped = 0;
    for (int i = 0; i < 200000; ++i) {
        const BlendMode m = BlendMode(rng.below(5));
        glm::vec4 src;
        for (int c = 0; c < 4; ++c) src[c] = float(rng.uniform(-0.25, 1.25));
        const Rgba8 dst{std::uint8_t(rng.below(256)), std::uint8_t(rng.below(256)), std::uint8_t(rng.below(256)),
                        std::uint8_t(rng.below(256))};
        const Rgba8 got = blended8(dst, src, m);
        const std::array<int, 4> d{dst.r, dst.g, dst.b, dst.a}, g{got.r, got.g, got.b, got.a};
        const double sa = std::clamp(double(src.a), 0.0, 1.0);
        for (int c = 0; c < 4; ++c) {
            const double s = std::clamp(double(src[c]), 0.0, 1.0), dd = d[std::size_t(c)] / 255.0;
            const double r = m == BlendMode::none            ? s
                             : m == BlendMode::alpha         ? s * sa + dd * (1.0 - sa)
                             : m == BlendMode::premultiplied ? s + dd * (1.0 - sa)
                             : m == BlendMode::additive      ? s + dd
                                                             : s * dd;
            const double units = std::clamp(r, 0.0, 1.0) * 255.0;
            if (std::abs(units - std::floor(units) - 0.5) < 1e-3) {
                ++skipped;
                continue;
            }
            ++compared;
            if (g[std::size_t(c)] != int(std::lround(units))) {
                CAPTURE(i);
                CAPTURE(c);
                CAPTURE(scanrast::blend_name(m));
                CAPTURE(units);
                CHECK(g[std::size_t(c)] == int(std::lround(units)));
            }
        }
    }
    CHECK(compared > 790000);
    CHECK(skipped < 2000);
}
