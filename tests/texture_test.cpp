// Textures and the reference sampler (texture.hpp): the mip chain's sizes
// and its box filter (even sizes rounded in two steps as SCENES.md states,
// odd sizes the overlap-weighted box, sRGB levels in linear), every wrap mode
// and filter against texel blends computed by hand, GL's level selection, the
// level of detail against its closed form with bias and clamps, the border
// colour, sRGB decoding, anisotropic sampling of a grazing footprint, and bad
// input: sizes and texel counts refused, NaN and infinite coordinates and
// derivatives sampled as the header documents.

#include <doctest/doctest.h>

#include "support/random.hpp"

#include <scanrast/error.hpp>
#include <scanrast/texture.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace doctest {
template <> struct StringMaker<glm::vec2> {
    static String convert(const glm::vec2& v) {
        return ("vec2{" + std::to_string(v.x) + ", " + std::to_string(v.y) + "}").c_str();
    }
};
template <> struct StringMaker<glm::vec4> {
    static String convert(const glm::vec4& v) {
        return ("vec4{" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ", " +
                std::to_string(v.w) + "}")
            .c_str();
    }
};
}  // namespace doctest

namespace {

using scanrast::Filter;
using scanrast::Rgba8;
using scanrast::Sampler;
using scanrast::Texture;
using scanrast::Wrap;

const float qnan = std::numeric_limits<float>::quiet_NaN();
const float inf = std::numeric_limits<float>::infinity();
const float flt_max = std::numeric_limits<float>::max();

std::vector<Rgba8> random_texels(test_support::Rng& rng, int w, int h) {
    std::vector<Rgba8> t(std::size_t(w) * std::size_t(h));
    for (Rgba8& p : t) {
        const std::uint64_t bits = rng.next();
        p = {std::uint8_t(bits), std::uint8_t(bits >> 8), std::uint8_t(bits >> 16), std::uint8_t(bits >> 24)};
    }
    return t;
}

int channel(const Rgba8& p, int c) { return c == 0 ? p.r : c == 1 ? p.g : c == 2 ? p.b : p.a; }

// The weight of source texel k in destination texel i of a level of size m
// made from size n, by the overlap of [k, k + 1) with the destination
// texel's footprint [i n / m, (i + 1) n / m) (in double: the oracle of the
// box, computed as geometry, not as the header's taps).
double overlap_weight(int n, int m, int i, int k) {
    const double lo = double(i) * n / m, hi = double(i + 1) * n / m;
    const double a = std::max(lo, double(k)), b = std::min(hi, double(k + 1));
    return b > a ? (b - a) / (hi - lo) : 0.0;
}

// A level's channel c at (i, j) as the overlap-weighted mean of the level above.
double box_oracle(const std::vector<Rgba8>& src, int w, int h, int i, int j, int c) {
    const int m = std::max(1, w / 2), mh = std::max(1, h / 2);
    double sum = 0.0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            sum += overlap_weight(w, m, i, x) * overlap_weight(h, mh, j, y) *
                   channel(src[std::size_t(y) * std::size_t(w) + std::size_t(x)], c);
    return sum;
}

std::vector<Rgba8> level_texels(const Texture& t, int level) {
    const auto s = t.texels_rgba8(level);
    return {s.begin(), s.end()};
}

// A 4 x 1 RGBA8 texture, red bytes 0, 100, 200, 255 (the others 0, alpha 255).
Texture row4() {
    const std::vector<Rgba8> t{{0, 0, 0, 255}, {100, 0, 0, 255}, {200, 0, 0, 255}, {255, 0, 0, 255}};
    return Texture(4, 1, t);
}

Sampler with(Filter f, Wrap ws, Wrap wt = Wrap::repeat) {
    return Sampler{.min_filter = f, .mag_filter = f, .wrap_s = ws, .wrap_t = wt};
}

// An 8 x 8 RGBA32F texture whose red is i^2 along s (every row alike), so
// that each level differs: level 1 texel i is 4i^2 + 2i + 1/2, level 2 16i^2
// + 12i + 7/2, level 3 the mean of 0^2 .. 7^2, 17.5.
Texture squares8() {
    std::vector<glm::vec4> t;
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) t.emplace_back(float(i * i), 0.0f, 0.0f, 1.0f);
    return Texture(8, 8, t);
}

}  // namespace

TEST_CASE("a texture of size 0, beyond the framebuffer limit, or with the wrong texel count is refused, named") {
    const std::vector<Rgba8> none;
    CHECK_THROWS_WITH_AS(Texture(0, 4, none), doctest::Contains("texture size 0x4 is outside 1x1 .. 16384x16384"),
                         scanrast::error);
    CHECK_THROWS_WITH_AS(Texture(3, -1, none), doctest::Contains("texture size 3x-1"), scanrast::error);
    const int big = scanrast::max_framebuffer_size + 1;
    CHECK_THROWS_WITH_AS(Texture(big, 1, none), doctest::Contains("texture size 16385x1 is outside"), scanrast::error);
    const std::vector<Rgba8> fifteen(15);
    CHECK_THROWS_WITH_AS(Texture(4, 4, fifteen),
                         doctest::Contains("texture texel count 15 does not match its size 4x4 (16 texels)"),
                         scanrast::error);
    const std::vector<glm::vec4> floats(17);
    CHECK_THROWS_WITH_AS(Texture(4, 4, floats), doctest::Contains("texel count 17"), scanrast::error);
    const std::vector<glm::vec4> sixteen(16);
    CHECK_THROWS_WITH_AS(Texture(4, 4, sixteen, {.srgb = true}), doctest::Contains("sRGB decoding is for rgba8"),
                         scanrast::error);
    // The limit itself is taken (one row: 64 KiB).
    const std::vector<Rgba8> row(static_cast<std::size_t>(scanrast::max_framebuffer_size));
    const Texture widest(scanrast::max_framebuffer_size, 1, row);
    CHECK(widest.levels() == 15);
}

TEST_CASE("the mip chain has GL's sizes: each level max(1, floor(size / 2)) per axis, down to 1 x 1") {
    struct Case {
        int w, h, levels;
    };
    for (const Case c : {Case{1024, 1024, 11}, Case{5, 3, 3}, Case{1, 1, 1}, Case{1, 7, 3}, Case{640, 480, 10},
                         Case{2, 1, 2}, Case{3, 3, 2}}) {
        CAPTURE(c.w);
        CAPTURE(c.h);
        CHECK(scanrast::mip_level_count(c.w, c.h) == c.levels);
        const Texture t(c.w, c.h, std::vector<Rgba8>(std::size_t(c.w) * std::size_t(c.h)));
        REQUIRE(t.levels() == c.levels);
        CHECK(t.has_mipmaps());
        int w = c.w, h = c.h;
        for (int l = 0; l < c.levels; ++l) {
            CHECK(t.width(l) == w);
            CHECK(t.height(l) == h);
            CHECK(t.texels_rgba8(l).size() == std::size_t(w) * std::size_t(h));
            w = std::max(1, w / 2);
            h = std::max(1, h / 2);
        }
        CHECK(t.width(c.levels - 1) == 1);
        CHECK(t.height(c.levels - 1) == 1);
    }
    // 5 x 3 -> 2 x 1 -> 1 x 1, spelled out.
    const Texture t(5, 3, std::vector<Rgba8>(15));
    CHECK(t.width(1) == 2);
    CHECK(t.height(1) == 1);
    // Without the chain: level 0 only, until generate_mipmaps (once).
    Texture lazy(8, 2, std::vector<Rgba8>(16), {.mipmaps = false});
    CHECK(lazy.levels() == 1);
    CHECK_FALSE(lazy.has_mipmaps());
    CHECK(lazy.width(3) == 8);  // a level beyond the last is the last
    lazy.generate_mipmaps();
    CHECK(lazy.levels() == 4);
    lazy.generate_mipmaps();
    CHECK(lazy.levels() == 4);
}

TEST_CASE("set_level replaces one level's texels (glTexImage2D at a level); wrong level, count or format refused") {
    Texture t(4, 2, std::vector<Rgba8>(8, Rgba8{10, 20, 30, 255}), {.mipmaps = false});
    t.set_level(1, std::vector<Rgba8>(2, Rgba8{255, 0, 0, 255}));  // builds the chain first
    REQUIRE(t.levels() == 3);
    CHECK(t.texel(0, 3, 1) == glm::vec4(10, 20, 30, 255) / 255.0f);
    CHECK(t.texel(1, 1, 0) == glm::vec4(1, 0, 0, 1));
    CHECK(t.texel(2, 0, 0) == glm::vec4(10, 20, 30, 255) / 255.0f);  // the others are left as they were
    // A sample at level 1 (lambda 1, nearest_mipmap_nearest) reads the new texels.
    const Sampler s{.min_filter = Filter::nearest_mipmap_nearest};
    CHECK(scanrast::sample(t, s, {0.3f, 0.6f}, 1.0f) == glm::vec4(1, 0, 0, 1));
    CHECK_THROWS_WITH_AS(t.set_level(3, std::vector<Rgba8>(1)), doctest::Contains("level 3 is outside 0 .. 2"),
                         scanrast::error);
    CHECK_THROWS_WITH_AS(t.set_level(-1, std::vector<Rgba8>(1)), doctest::Contains("outside"), scanrast::error);
    CHECK_THROWS_WITH_AS(t.set_level(1, std::vector<Rgba8>(3)), doctest::Contains("texel count 3"), scanrast::error);
    CHECK_THROWS_WITH_AS(t.set_level(2, std::vector<glm::vec4>(1)), doctest::Contains("rgba32f texels"),
                         scanrast::error);
    Texture f(2, 2, std::vector<glm::vec4>(4, glm::vec4(0.5f)));
    f.set_level(1, std::vector<glm::vec4>(1, glm::vec4(2.0f)));
    CHECK(f.texel(1, 0, 0) == glm::vec4(2.0f));
}

TEST_CASE("even sizes: the 2x2 box rounded in two steps, avg(avg(P00, P10), avg(P01, P11)), as SCENES.md states") {
    // By hand: 0, 0 / 0, 1 gives avg(0, avg(0, 1) = 1) = 1, where a singly rounded (0 + 0 + 0 + 1 + 2) >> 2 is 0.
    const std::vector<Rgba8> quad{{0, 10, 255, 255}, {0, 20, 254, 255}, {0, 31, 0, 0}, {1, 40, 1, 1}};
    const Texture t(2, 2, quad);
    REQUIRE(t.levels() == 2);
    const Rgba8 p = t.texels_rgba8(1)[0];
    CHECK(int(p.r) == 1);
    CHECK(int(p.g) == 26);   // avg(15, 36) = (15 + 36 + 1) >> 1: avg(10, 20) = 15, avg(31, 40) = 36
    CHECK(int(p.b) == 128);  // avg(255, 1) = 128: avg(255, 254) = 255, avg(0, 1) = 1
    CHECK(int(p.a) == 128);  // avg(255, 1)
    // Random textures of even (and 1) sizes, every level, every channel.
    const std::uint64_t seed = 1400;
    CAPTURE(seed);
    test_support::Rng rng(seed);
    for (const auto& size : {std::pair{16, 8}, std::pair{8, 8}, std::pair{1, 8}, std::pair{4, 1}}) {
        const int w = size.first, h = size.second;
        CAPTURE(w);
        CAPTURE(h);
        const Texture tex(w, h, random_texels(rng, w, h));
        for (int l = 0; l + 1 < tex.levels(); ++l) {
            CAPTURE(l);
            const std::vector<Rgba8> src = level_texels(tex, l), dst = level_texels(tex, l + 1);
            const int sw = tex.width(l), sh = tex.height(l), dw = tex.width(l + 1);
            const auto at = [&](int i, int j) {
                return src[std::size_t(std::min(j, sh - 1) * sw + std::min(i, sw - 1))];
            };
            const auto avg = [](int x, int y) { return (x + y + 1) >> 1; };
            for (std::size_t k = 0; k < dst.size(); ++k) {
                const int i = int(k) % dw, j = int(k) / dw;
                const int i0 = 2 * i, i1 = sw == 1 ? 0 : 2 * i + 1, j0 = 2 * j, j1 = sh == 1 ? 0 : 2 * j + 1;
                for (int c = 0; c < 4; ++c) {
                    const int expected = avg(avg(channel(at(i0, j0), c), channel(at(i1, j0), c)),
                                             avg(channel(at(i0, j1), c), channel(at(i1, j1), c)));
                    CHECK(channel(dst[k], c) == expected);
                }
            }
        }
    }
}

TEST_CASE("odd sizes: the box weighted by overlap, taps (m - i, m, i + 1) / n, rounded once (RGBA8) or in float") {
    // By hand, 3 x 1 -> 1 x 1: each texel weighs 1/3: (0 + 30 + 61) / 3 = 30.33 -> 30; (0 + 1 + 1) / 3 -> 1.
    {
        const std::vector<Rgba8> t{{0, 0, 7, 255}, {30, 1, 8, 255}, {61, 1, 9, 255}};
        const Texture tex(3, 1, t);
        const Rgba8 p = tex.texels_rgba8(1)[0];
        CHECK(int(p.r) == 30);
        CHECK(int(p.g) == 1);
        CHECK(int(p.b) == 8);
        CHECK(int(p.a) == 255);
    }
    // 5 x 1 -> 2 x 1 (m = 2): texel 0 = (2 P0 + 2 P1 + 1 P2) / 5, texel 1 = (1 P2 + 2 P3 + 2 P4) / 5.
    {
        const std::vector<glm::vec4> t{glm::vec4(10), glm::vec4(20), glm::vec4(35), glm::vec4(40), glm::vec4(50)};
        const Texture tex(5, 1, t);
        CHECK(tex.texels_rgba32f(1)[0].x == doctest::Approx((20.0 + 40.0 + 35.0) / 5.0));
        CHECK(tex.texels_rgba32f(1)[1].x == doctest::Approx((35.0 + 80.0 + 100.0) / 5.0));
        CHECK(tex.texels_rgba32f(2)[0].x == doctest::Approx((19.0 + 43.0) / 2.0));  // then even: 2 -> 1
    }
    // Random odd, mixed and 1 x N sizes against the overlap oracle: the nearest byte of the exact mean.
    const std::uint64_t seed = 1401;
    CAPTURE(seed);
    test_support::Rng rng(seed);
    for (const auto& size : {std::pair{5, 3}, std::pair{7, 7}, std::pair{6, 3}, std::pair{3, 8}, std::pair{1, 9},
                             std::pair{11, 1}, std::pair{9, 5}}) {
        const int w = size.first, h = size.second;
        CAPTURE(w);
        CAPTURE(h);
        const Texture tex(w, h, random_texels(rng, w, h));
        for (int l = 0; l + 1 < tex.levels(); ++l) {
            CAPTURE(l);
            const int sw = tex.width(l), sh = tex.height(l), dw = tex.width(l + 1);
            if (sw % 2 == 0 && sh % 2 == 0) continue;  // the two-step rule (tested above)
            const std::vector<Rgba8> src = level_texels(tex, l), dst = level_texels(tex, l + 1);
            for (std::size_t k = 0; k < dst.size(); ++k) {
                CAPTURE(k);
                for (int c = 0; c < 4; ++c) {
                    const double mean = box_oracle(src, sw, sh, int(k) % dw, int(k) / dw, c);
                    CHECK(std::abs(channel(dst[k], c) - mean) <= 0.5 + 1e-9);
                }
            }
        }
    }
}

TEST_CASE("sRGB: texels decoded by the exact EOTF; levels averaged in linear and encoded back; alpha linear") {
    const std::vector<Rgba8> t{{0, 255, 188, 188}, {255, 255, 188, 0}};
    const Texture tex(2, 1, t, {.srgb = true});
    CHECK(tex.srgb());
    const glm::vec4 c = tex.texel(0, 0, 0);
    CHECK(c.r == 0.0f);
    CHECK(c.g == 1.0f);
    CHECK(c.b == doctest::Approx(std::pow((188.0 / 255.0 + 0.055) / 1.055, 2.4)).epsilon(1e-6));
    CHECK(c.b == doctest::Approx(0.5).epsilon(0.01));
    CHECK(c.a == doctest::Approx(188.0 / 255.0));  // alpha is not decoded
    // Low values are on the linear segment: byte 10 -> (10 / 255) / 12.92.
    const Texture low(1, 1, std::vector<Rgba8>{{10, 0, 0, 0}}, {.srgb = true});
    CHECK(low.texel(0, 0, 0).r == doctest::Approx(10.0 / 255.0 / 12.92));
    // Level 1 of (0, 255): linear mean 0.5 -> sRGB 0.7354 -> byte 188 (128 without sRGB); alpha avg(188, 0) = 94.
    const Rgba8 p = tex.texels_rgba8(1)[0];
    CHECK(int(p.r) == 188);
    CHECK(int(p.g) == 255);
    CHECK(int(p.b) == 188);
    CHECK(int(p.a) == 94);
    const Texture plain(2, 1, t);
    CHECK(int(plain.texels_rgba8(1)[0].r) == 128);
    // A sample blends decoded texels: half way between 0 and 255 is linear 0.5 (not sRGB 0.5 = linear 0.214).
    const Sampler s = with(Filter::linear, Wrap::clamp_to_edge);
    CHECK(scanrast::sample(tex, s, {0.5f, 0.5f}, -1.0f).r == doctest::Approx(0.5));
    // The encoding rounds to the nearest byte of the exact inverse.
    for (int b = 0; b < 256; ++b) {
        CAPTURE(b);
        CHECK(int(scanrast::linear_to_srgb8(scanrast::srgb_to_linear(b / 255.0))) == b);
    }
}

TEST_CASE("nearest: each wrap mode's texel for coordinates on every side of the texture") {
    // Texel k's centre is s = (k + 0.5) / 4; k from -6 to 9.
    const Texture tex = row4();
    const std::vector<int> ks{-6, -5, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    const std::vector<int> repeat{2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1};
    const std::vector<int> mirrored{2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1};
    const std::vector<int> edge{0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3, 3};
    const std::vector<int> border{-1, -1, -1, -1, -1, -1, 0, 1, 2, 3, -1, -1, -1, -1, -1, -1};
    const float red[4] = {0.0f, 100.0f / 255.0f, 200.0f / 255.0f, 1.0f};
    for (std::size_t n = 0; n < ks.size(); ++n) {
        const float s = (float(ks[n]) + 0.5f) / 4.0f;
        CAPTURE(ks[n]);
        const auto at = [&](Wrap w) { return scanrast::sample(tex, with(Filter::nearest, w), {s, 0.5f}, 0.0f); };
        CHECK(at(Wrap::repeat).r == red[repeat[n]]);
        CHECK(at(Wrap::mirrored_repeat).r == red[mirrored[n]]);
        CHECK(at(Wrap::clamp_to_edge).r == red[edge[n]]);
        Sampler b = with(Filter::nearest, Wrap::clamp_to_border);
        b.border_colour = {0.25f, 0.5f, 0.75f, 0.125f};
        const glm::vec4 c = scanrast::sample(tex, b, {s, 0.5f}, 0.0f);
        if (border[n] < 0)
            CHECK(c == b.border_colour);
        else
            CHECK(c == glm::vec4(red[border[n]], 0.0f, 0.0f, 1.0f));
    }
}

TEST_CASE("linear: GL's i0 = wrap(floor(u - 1/2)), i1 = wrap(i0 + 1), alpha = frac(u - 1/2), per wrap mode") {
    const Texture tex = row4();  // red 0, 100, 200, 255
    struct Case {
        Wrap wrap;
        float s;
        float expected;  // in bytes
    };
    const glm::vec4 border{0.6f, 0.0f, 0.0f, 1.0f};
    for (const Case c : {
             Case{Wrap::repeat, 0.0f, 127.5f},               // u - 1/2 = -1/2: texels 3 and 0, half each
             Case{Wrap::clamp_to_edge, 0.0f, 0.0f},          // texels 0 and 0
             Case{Wrap::mirrored_repeat, 0.0f, 0.0f},        // -1 mirrors to 0
             Case{Wrap::clamp_to_border, 0.0f, 76.5f},       // border 0.6 x 255 = 153 and texel 0, half each
             Case{Wrap::repeat, 1.0f, 127.5f},               // texels 3 and 4 = 0
             Case{Wrap::clamp_to_edge, 1.0f, 255.0f},        // texels 3 and 3
             Case{Wrap::clamp_to_border, 1.0f, 204.0f},      // texel 3 and the border
             Case{Wrap::repeat, 0.375f, 100.0f},             // u = 1.5: texel 1 exactly
             Case{Wrap::repeat, 0.4375f, 125.0f},            // u = 1.75: 0.75 x 100 + 0.25 x 200
             Case{Wrap::mirrored_repeat, 1.125f, 255.0f},    // u - 1/2 = 4: texel 4 mirrors to 3
             Case{Wrap::mirrored_repeat, 1.1875f, 241.25f},  // 0.75 x texel 3 + 0.25 x texel 5 -> 2
             Case{Wrap::repeat, -0.25f, 227.5f},             // u - 1/2 = -1.5: texels -2 -> 2 and -1 -> 3
             Case{Wrap::mirrored_repeat, -0.25f, 50.0f},     // -2 -> 1, -1 -> 0
         }) {
        CAPTURE(scanrast::wrap_name(c.wrap));
        CAPTURE(c.s);
        Sampler s = with(Filter::linear, c.wrap);
        s.border_colour = border;
        CHECK(scanrast::sample(tex, s, {c.s, 0.5f}, 0.0f).r == doctest::Approx(c.expected / 255.0f));
        // Minified without mipmaps (min filter linear) it is the same.
        CHECK(scanrast::sample(tex, s, {c.s, 0.5f}, 3.0f).r == doctest::Approx(c.expected / 255.0f));
    }
}

TEST_CASE("bilinear in 2D: GL's four weights, wrap per axis") {
    // 4 x 4 RGBA32F: texel (i, j) = (10 i + j, i j, 0, 1).
    std::vector<glm::vec4> t;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) t.emplace_back(float(10 * i + j), float(i * j), 0.0f, 1.0f);
    const Texture tex(4, 4, t);
    // (s, t) = (0.4375, 0.8125): u - 1/2 = 1.25, v - 1/2 = 2.75: i0 = 1, alpha = 0.25, j0 = 2, beta = 0.75.
    const Sampler s = with(Filter::linear, Wrap::repeat);
    const glm::vec4 c = scanrast::sample(tex, s, {0.4375f, 0.8125f}, 0.0f);
    CHECK(c.r == doctest::Approx(0.75 * 0.25 * 12 + 0.25 * 0.25 * 22 + 0.75 * 0.75 * 13 + 0.25 * 0.75 * 23));
    CHECK(c.g == doctest::Approx(0.75 * 0.25 * 2 + 0.25 * 0.25 * 4 + 0.75 * 0.75 * 3 + 0.25 * 0.75 * 6));
    // s repeats, t clamps: (s, t) = (-0.0625, 1.5): u - 1/2 = -0.75 -> texels 3 and 0, alpha 0.25; v clamps to row 3.
    const Sampler mixed = with(Filter::linear, Wrap::repeat, Wrap::clamp_to_edge);
    const glm::vec4 e = scanrast::sample(tex, mixed, {-0.0625f, 1.5f}, 0.0f);
    CHECK(e.r == doctest::Approx(0.75 * 33 + 0.25 * 3));
    CHECK(e.g == doctest::Approx(0.75 * 9 + 0.25 * 0));
    // RGBA8 weights are float, not 8-bit: 1/3 of the way from 0 to 255 is 85, not a multiple of 1/256 steps.
    const Texture two(2, 1, std::vector<Rgba8>{{0, 0, 0, 0}, {255, 0, 0, 0}});
    const float u = (0.5f + 1.0f / 3.0f) / 2.0f;
    CHECK(scanrast::sample(two, with(Filter::linear, Wrap::clamp_to_edge), {u, 0.5f}, 0.0f).r ==
          doctest::Approx(1.0 / 3.0).epsilon(1e-6));
}

TEST_CASE("filters: magnification at lambda <= 0, GL's level selection for each min filter") {
    const Texture tex = squares8();
    REQUIRE(tex.levels() == 4);
    CHECK(tex.texel(1, 1, 0).r == 6.5f);
    CHECK(tex.texel(2, 1, 0).r == 31.5f);
    CHECK(tex.texel(3, 0, 0).r == 17.5f);
    // At s = 19/64: nearest reads texel 2 of level 0 (4), 1 of level 1 (6.5), 0 of level 2 (3.5), level 3 (17.5);
    // linear 3.625, 4.625, 6.125, 17.5 (worked out in squares8's terms).
    const glm::vec2 st{19.0f / 64.0f, 0.5f};
    struct Case {
        Filter min;
        float lambda;
        float expected;
    };
    for (const Case c : {
             Case{Filter::nearest, 2.0f, 4.0f},
             Case{Filter::linear, 2.0f, 3.625f},
             Case{Filter::nearest_mipmap_nearest, 0.5f, 4.0f},  // up to 1/2: level 0
             Case{Filter::nearest_mipmap_nearest, 0.51f, 6.5f},
             Case{Filter::nearest_mipmap_nearest, 1.5f, 6.5f},  // ceil(2) - 1 = 1
             Case{Filter::nearest_mipmap_nearest, 1.75f, 3.5f},
             Case{Filter::nearest_mipmap_nearest, 3.0f, 17.5f},
             Case{Filter::nearest_mipmap_nearest, 100.0f, 17.5f},
             Case{Filter::linear_mipmap_nearest, 1.0f, 4.625f},
             Case{Filter::linear_mipmap_nearest, 2.2f, 6.125f},
             Case{Filter::nearest_mipmap_linear, 0.25f, 0.75f * 4.0f + 0.25f * 6.5f},
             Case{Filter::nearest_mipmap_linear, 1.25f, 0.75f * 6.5f + 0.25f * 3.5f},
             Case{Filter::nearest_mipmap_linear, 3.5f, 17.5f},
             Case{Filter::linear_mipmap_linear, 1.5f, 0.5f * 4.625f + 0.5f * 6.125f},
             Case{Filter::linear_mipmap_linear, 2.75f, 0.25f * 6.125f + 0.75f * 17.5f},
         }) {
        CAPTURE(scanrast::filter_name(c.min));
        CAPTURE(c.lambda);
        const Sampler s{.min_filter = c.min, .mag_filter = Filter::nearest};
        CHECK(scanrast::sample(tex, s, st, c.lambda).r == doctest::Approx(c.expected));
    }
    // lambda <= 0: the mag filter on level 0, whatever the min filter.
    for (const float lambda : {0.0f, -0.5f, -20.0f}) {
        CAPTURE(lambda);
        const Sampler n{.min_filter = Filter::linear_mipmap_linear, .mag_filter = Filter::nearest};
        const Sampler l{.min_filter = Filter::nearest_mipmap_nearest, .mag_filter = Filter::linear};
        CHECK(scanrast::sample(tex, n, st, lambda).r == 4.0f);
        CHECK(scanrast::sample(tex, l, st, lambda).r == 3.625f);
    }
    // Without the chain every mipmap filter reads level 0.
    std::vector<glm::vec4> t(64);
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = glm::vec4(float((k % 8) * (k % 8)), 0, 0, 1);
    const Texture flat(8, 8, t, {.mipmaps = false});
    CHECK(scanrast::sample(flat, Sampler{.min_filter = Filter::nearest_mipmap_nearest}, st, 3.0f).r == 4.0f);
}

TEST_CASE("level of detail: log2 of GL's rho, the longer footprint axis in texels; bias and clamps") {
    const Texture tex(64, 32, std::vector<Rgba8>(64 * 32));
    const Sampler s;
    // One texel per pixel each way: lambda 0; scaled by 2^k: lambda k.
    for (int k = -3; k <= 6; ++k) {
        CAPTURE(k);
        const float f = std::ldexp(1.0f, k);
        CHECK(scanrast::texture_lod(tex, s, {f / 64.0f, 0.0f}, {0.0f, f / 32.0f}) == doctest::Approx(float(k)));
        // Rotated by 30 degrees, lengths unchanged.
        const float c = std::cos(0.5235988f), sn = std::sin(0.5235988f);
        CHECK(scanrast::texture_lod(tex, s, {f * c / 64.0f, f * sn / 32.0f}, {-f * sn / 64.0f, f * c / 32.0f}) ==
              doctest::Approx(float(k)).epsilon(1e-5));
    }
    // The longer axis decides: 4 texels along x, 1 along y -> 2.
    CHECK(scanrast::texture_lod(tex, s, {4.0f / 64.0f, 0.0f}, {0.0f, 1.0f / 32.0f}) == doctest::Approx(2.0f));
    CHECK(scanrast::texture_lod(tex, s, {0.0f, 1.0f / 32.0f}, {0.0f, 8.0f / 32.0f}) == doctest::Approx(3.0f));
    // A receding plane: s = a x / (y + d), t = b / (y + d) (a ground plane under a perspective eye), the
    // derivatives and rho in closed form.
    {
        const double a = 0.3, b = 2.0, d = 40.0;
        for (const double x : {-20.0, 0.5, 13.0})
            for (const double y : {-10.0, 0.0, 25.0}) {
                CAPTURE(x);
                CAPTURE(y);
                const double q = y + d;
                const glm::vec2 dx{float(a / q), 0.0f}, dy{float(-a * x / (q * q)), float(-b / (q * q))};
                const double rho = std::max(64.0 * a / q, std::hypot(64.0 * a * x / (q * q), 32.0 * b / (q * q)));
                CHECK(scanrast::texture_lod(tex, s, dx, dy) == doctest::Approx(std::log2(rho)).epsilon(1e-5));
            }
    }
    // Property: random derivatives against log2(max(|du/dx, dv/dx|, |du/dy, dv/dy|)) in double.
    const std::uint64_t seed = 1402;
    CAPTURE(seed);
    test_support::Rng rng(seed);
    for (int n = 0; n < 1000; ++n) {
        const glm::dvec4 g = rng.box(glm::dvec4(-1.0), glm::dvec4(1.0));
        const double scale = std::ldexp(1.0, rng.below(20) - 10);
        const glm::vec2 dx{float(g.x * scale), float(g.y * scale)}, dy{float(g.z * scale), float(g.w * scale)};
        const double rho = std::max(std::hypot(64.0 * dx.x, 32.0 * dx.y), std::hypot(64.0 * dy.x, 32.0 * dy.y));
        CAPTURE(n);
        CHECK(scanrast::texture_lod(tex, s, dx, dy) == doctest::Approx(std::log2(rho)).epsilon(1e-6));
    }
    // Bias, then the clamps.
    const glm::vec2 dx{1.0f / 64.0f, 0.0f}, dy{0.0f, 1.0f / 32.0f};  // lambda 0
    CHECK(scanrast::texture_lod(tex, Sampler{.lod_bias = 1.5f}, dx, dy) == 1.5f);
    CHECK(scanrast::texture_lod(tex, Sampler{.lod_bias = -40.0f}, dx, dy) == -16.0f);  // bias clamped to 16
    CHECK(scanrast::texture_lod(tex, Sampler{.min_lod = 2.0f}, dx, dy) == 2.0f);
    CHECK(scanrast::texture_lod(tex, Sampler{.max_lod = -1.0f}, dx * 8.0f, dy) == -1.0f);
    CHECK(scanrast::texture_lod(tex, Sampler{.lod_bias = 1.0f, .max_lod = 0.5f}, dx, dy) == 0.5f);
    CHECK(scanrast::texture_lod(tex, Sampler{.min_lod = 3.0f, .max_lod = 1.0f}, dx, dy) == 1.0f);  // max wins
    // A zero footprint: log2(0) = -inf, clamped to min_lod.
    CHECK(scanrast::texture_lod(tex, s, {0.0f, 0.0f}, {0.0f, 0.0f}) == -1000.0f);
    // The bias applies to sample()'s explicit lod as well (GL: textureLod keeps the texture's bias).
    const Texture sq = squares8();
    const glm::vec2 st{19.0f / 64.0f, 0.5f};
    CHECK(scanrast::sample(sq, Sampler{.min_filter = Filter::nearest_mipmap_nearest, .lod_bias = 1.0f}, st, 0.75f).r ==
          3.5f);  // lambda 1.75: level 2
    // sample_grad picks the level texture_lod gives.
    const Sampler mm{.min_filter = Filter::nearest_mipmap_nearest};
    CHECK(scanrast::sample_grad(sq, mm, st, {4.0f / 8.0f, 0.0f}, {0.0f, 0.0f}).r == 3.5f);  // rho 4: level 2
    CHECK(scanrast::sample_grad(sq, mm, st, {2.0f / 8.0f, 0.0f}, {0.0f, 0.0f}).r == 6.5f);  // rho 2: level 1
}

TEST_CASE("clamp_to_border returns the border colour outside: clamped to [0, 1] on rgba8, as given on rgba32f") {
    const Sampler b{.min_filter = Filter::nearest,
                    .mag_filter = Filter::nearest,
                    .wrap_s = Wrap::clamp_to_border,
                    .wrap_t = Wrap::clamp_to_border,
                    .border_colour = {2.0f, -1.0f, 0.5f, qnan}};
    const Texture bytes = row4();
    CHECK(scanrast::sample(bytes, b, {1.5f, 0.5f}, 0.0f) == glm::vec4(1.0f, 0.0f, 0.5f, 0.0f));
    CHECK(scanrast::sample(bytes, b, {0.5f, -0.01f}, 0.0f) == glm::vec4(1.0f, 0.0f, 0.5f, 0.0f));
    CHECK(scanrast::sample(bytes, b, {0.5f, 0.5f}, 0.0f) == glm::vec4(200.0f / 255.0f, 0.0f, 0.0f, 1.0f));  // inside
    Sampler fb = b;
    fb.border_colour = {2.0f, -1.0f, 0.5f, 8.0f};
    const Texture floats(2, 2, std::vector<glm::vec4>(4, glm::vec4(0.25f)));
    CHECK(scanrast::sample(floats, fb, {-0.5f, 0.5f}, 0.0f) == fb.border_colour);
    // Linear half a texel outside: every tap is the border (the texel coordinate -1 and beyond).
    Sampler lb = fb;
    lb.mag_filter = Filter::linear;
    CHECK(scanrast::sample(floats, lb, {-0.25f, -0.25f}, 0.0f) == fb.border_colour);
}

TEST_CASE("anisotropic: N = min(ceil(Pmax / Pmin), max) samples along the major axis, lambda log2(Pmax / N)") {
    // 16 x 16 stripes one texel wide: vertical (columns alternate 0, 1) and horizontal (rows alternate).
    std::vector<Rgba8> vertical, horizontal;
    for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) {
            const std::uint8_t v = i % 2 ? 255 : 0, h = j % 2 ? 255 : 0;
            vertical.push_back({v, v, v, 255});
            horizontal.push_back({h, h, h, 255});
        }
    const Texture vt(16, 16, vertical), ht(16, 16, horizontal);
    // A grazing footprint: 8 texels along s per pixel in x, 1 along t in y. Row 5 (white) at its centre.
    const glm::vec2 st{0.5f + 0.3f / 16.0f, 5.5f / 16.0f}, dx{8.0f / 16.0f, 0.0f}, dy{0.0f, 1.0f / 16.0f};
    const Sampler iso{.min_filter = Filter::linear_mipmap_linear};
    Sampler aniso = iso;
    aniso.max_anisotropy = 16.0f;
    CHECK(scanrast::texture_lod(ht, iso, dx, dy) == doctest::Approx(3.0f));
    CHECK(scanrast::texture_lod(ht, aniso, dx, dy) == doctest::Approx(0.0f));  // N = 8: log2(8 / 8)
    aniso.max_anisotropy = 4.0f;
    CHECK(scanrast::texture_lod(ht, aniso, dx, dy) == doctest::Approx(1.0f));  // N = 4: log2(8 / 4)
    aniso.max_anisotropy = 16.0f;
    // Isotropic: level 3 of either is grey. Anisotropic: along s the horizontal stripes stay sharp (row 5 is
    // white all along), the vertical ones are averaged over the 8 texels of the footprint: grey.
    CHECK(scanrast::sample_grad(ht, iso, st, dx, dy).r == doctest::Approx(128.0f / 255.0f));  // avg(0, 255)
    CHECK(scanrast::sample_grad(vt, iso, st, dx, dy).r == doctest::Approx(128.0f / 255.0f));
    CHECK(scanrast::sample_grad(ht, aniso, st, dx, dy).r == doctest::Approx(1.0f));
    CHECK(scanrast::sample_grad(vt, aniso, st, dx, dy).r == doctest::Approx(0.5f));
    // The major axis along t (from y): the roles swap. Column 5 (white) at its centre.
    const glm::vec2 ts{5.5f / 16.0f, 0.5f + 0.3f / 16.0f};
    const glm::vec2 tx{1.0f / 16.0f, 0.0f}, ty{0.0f, 8.0f / 16.0f};
    CHECK(scanrast::sample_grad(vt, aniso, ts, tx, ty).r == doctest::Approx(1.0f));
    CHECK(scanrast::sample_grad(ht, aniso, ts, tx, ty).r == doctest::Approx(0.5f));
    // The samples are the average of the isotropic samples along the axis: by hand for N = 2 on a float
    // texture (red = column index), 2 texels along s, 1 along t: samples at s -+ 1/2 texel, lambda 0.
    std::vector<glm::vec4> cols;
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) cols.emplace_back(float(i * i), 0.0f, 0.0f, 1.0f);
    const Texture ct(8, 8, cols);
    const Sampler nn{
        .min_filter = Filter::nearest_mipmap_nearest, .mag_filter = Filter::nearest, .max_anisotropy = 2.0f};
    // At s = 4.2 / 8: samples at u = 3.7 and 4.7: texels 3 and 4: (9 + 16) / 2.
    CHECK(scanrast::sample_grad(ct, nn, {4.2f / 8.0f, 0.5f}, {2.0f / 8.0f, 0.0f}, {0.0f, 1.0f / 8.0f}).r ==
          doctest::Approx(12.5f));
    // An isotropic footprint takes one sample with or without anisotropy.
    const glm::vec2 d1{3.0f / 16.0f, 0.0f}, d2{0.0f, 3.0f / 16.0f};
    CHECK(scanrast::sample_grad(vt, aniso, st, d1, d2) == scanrast::sample_grad(vt, iso, st, d1, d2));
}

TEST_CASE("bad input: NaN coordinates are 0, infinite ones 0 under repeat / mirror and clamped otherwise") {
    std::vector<glm::vec4> t;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 5; ++i) t.emplace_back(float(i), float(j), 1.0f, 1.0f);
    const Texture tex(5, 3, t);
    const glm::vec4 border{7.0f, 8.0f, 9.0f, 10.0f};
    for (const Wrap w : {Wrap::repeat, Wrap::mirrored_repeat, Wrap::clamp_to_edge, Wrap::clamp_to_border})
        for (const Filter f : {Filter::nearest, Filter::linear}) {
            CAPTURE(scanrast::wrap_name(w));
            CAPTURE(scanrast::filter_name(f));
            Sampler s = with(f, w, w);
            s.border_colour = border;
            const auto at = [&](float u, float v) { return scanrast::sample(tex, s, {u, v}, 0.0f); };
            CHECK(at(qnan, qnan) == at(0.0f, 0.0f));
            CHECK(at(qnan, 0.5f) == at(0.0f, 0.5f));
            if (w == Wrap::repeat || w == Wrap::mirrored_repeat) {
                for (const float x : {inf, -inf, flt_max, -flt_max}) {  // flt_max x 5 is beyond float: infinite
                    CAPTURE(x);
                    CHECK(at(x, 0.5f) == at(0.0f, 0.5f));
                    CHECK(at(0.5f, x) == at(0.5f, 0.0f));
                }
                // A huge finite coordinate is reduced in float (fmod, exact): some texel, whole.
                const glm::vec4 c = at(1e30f, 1e30f);
                CHECK(c.x == std::floor(c.x));
                CHECK(c.x >= 0.0f);
                CHECK(c.x <= 4.0f);
            } else if (w == Wrap::clamp_to_edge) {
                CHECK(at(inf, 0.5f).x == 4.0f);
                CHECK(at(-inf, 0.5f).x == 0.0f);
                CHECK(at(flt_max, -flt_max) == glm::vec4(4.0f, 0.0f, 1.0f, 1.0f));
            } else {
                CHECK(at(inf, 0.5f) == border);
                CHECK(at(0.5f, -inf) == border);
            }
        }
    // Repeat of a huge coordinate, by hand: 2^30 + 2^28 is a multiple of 4 texels: texel 0 of a 4-wide texture.
    const Texture r4 = row4();
    CHECK(scanrast::sample(r4, with(Filter::nearest, Wrap::repeat), {1342177280.0f, 0.5f}, 0.0f).r == 0.0f);
    CHECK(scanrast::sample(r4, with(Filter::nearest, Wrap::mirrored_repeat), {1342177280.0f, 0.5f}, 0.0f).r == 0.0f);
}

TEST_CASE("bad input: NaN derivatives are 0, infinite ones give max_lod; a NaN lod is 0; bad samplers sample") {
    const Texture tex = squares8();
    const glm::vec2 st{19.0f / 64.0f, 0.5f};
    const Sampler s{.min_filter = Filter::linear_mipmap_linear, .mag_filter = Filter::nearest};
    // All NaN: rho = 0, lambda = min_lod: magnified (nearest: texel 2 of level 0).
    CHECK(scanrast::texture_lod(tex, s, {qnan, qnan}, {qnan, qnan}) == -1000.0f);
    CHECK(scanrast::sample_grad(tex, s, st, {qnan, qnan}, {qnan, qnan}).r == 4.0f);
    // NaN components are 0: (NaN, 0) and (0, 4/8) is rho 4.
    CHECK(scanrast::texture_lod(tex, s, {qnan, 0.0f}, {0.0f, 0.5f}) == doctest::Approx(2.0f));
    // Infinite: lambda = max_lod, the 1 x 1 level; FLT_MAX x 8 texels is rho in double, lambda 131.
    CHECK(scanrast::texture_lod(tex, s, {flt_max, 0.0f}, {0.0f, 0.0f}) == doctest::Approx(std::log2(8.0 * flt_max)));
    for (const float x : {inf, -inf, flt_max}) {
        CAPTURE(x);
        if (x != flt_max) CHECK(scanrast::texture_lod(tex, s, {x, 0.0f}, {0.0f, 0.0f}) == 1000.0f);
        CHECK(scanrast::sample_grad(tex, s, st, {x, 0.0f}, {0.0f, x}).r == 17.5f);
        Sampler a = s;
        a.max_anisotropy = 16.0f;
        CHECK(scanrast::sample_grad(tex, a, st, {x, 0.0f}, {0.0f, 1.0f / 8.0f}).r == 17.5f);
    }
    // A NaN explicit lod is 0 (magnified); +-inf clamp to max_lod / min_lod.
    CHECK(scanrast::sample(tex, s, st, qnan).r == 4.0f);
    CHECK(scanrast::sample(tex, s, st, inf).r == 17.5f);
    CHECK(scanrast::sample(tex, s, st, -inf).r == 4.0f);
    // Samplers validate() refuses still sample, as the header says.
    Sampler bad = s;
    bad.lod_bias = qnan;
    bad.min_lod = qnan;
    bad.max_lod = qnan;
    bad.max_anisotropy = qnan;
    CHECK(scanrast::sample(tex, bad, st, 3.0f).r == 17.5f);
    CHECK(scanrast::texture_lod(tex, bad, {0.5f, 0.0f}, {0.0f, 0.0f}) == doctest::Approx(2.0f));
    CHECK_THROWS_WITH_AS(scanrast::validate(bad), doctest::Contains("lod_bias is NaN"), scanrast::error);
    bad.mag_filter = Filter::linear_mipmap_linear;
    CHECK(scanrast::sample(tex, bad, st, -1.0f).r == 4.0f);  // a mag filter other than linear is nearest
    CHECK_THROWS_WITH_AS(scanrast::validate(bad),
                         doctest::Contains("mag_filter linear_mipmap_linear is not nearest or linear"),
                         scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::validate(Sampler{.min_lod = 2.0f, .max_lod = 1.0f}),
                         doctest::Contains("min_lod 2.000000 is above max_lod 1.000000"), scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::validate(Sampler{.max_anisotropy = 17.0f}),
                         doctest::Contains("max_anisotropy 17.000000 is outside 1 .. 16"), scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::validate(Sampler{.wrap_t = Wrap(9)}), doctest::Contains("wrap unknown (9)"),
                         scanrast::error);
    CHECK_NOTHROW(scanrast::validate(Sampler{}));
}

TEST_CASE("property: any coordinates and derivatives give a blend of texels and the border, never NaN (fixed seed)") {
    const std::uint64_t seed = 1403;
    CAPTURE(seed);
    test_support::Rng rng(seed);
    const float nasty[] = {qnan, inf, -inf, flt_max, -flt_max, 1e30f, -1e30f, 1e-40f, -0.0f, 0.0f, 1.0f, 0.5f, 1e7f};
    const auto value = [&]() -> float {
        if (rng.below(3) == 0) return nasty[rng.below(int(std::size(nasty)))];
        return float(rng.uniform(-3.0, 3.0) * std::ldexp(1.0, rng.below(12) - 6));
    };
    for (int n = 0; n < 3000; ++n) {
        CAPTURE(n);
        const int w = 1 + rng.below(9), h = 1 + rng.below(9);
        std::vector<Rgba8> texels = random_texels(rng, w, h);
        const Texture tex(w, h, texels, {.srgb = rng.below(2) == 1});
        Sampler s;
        s.min_filter = Filter(rng.below(6));
        s.mag_filter = rng.below(2) ? Filter::linear : Filter::nearest;
        s.wrap_s = Wrap(rng.below(4));
        s.wrap_t = Wrap(rng.below(4));
        s.border_colour = {0.0f, 1.0f, 0.5f, 0.25f};
        s.max_anisotropy = float(1 + rng.below(16));
        s.lod_bias = float(rng.uniform(-2.0, 2.0));
        const glm::vec2 uv{value(), value()}, dx{value(), value()}, dy{value(), value()};
        CAPTURE(uv);
        CAPTURE(dx);
        CAPTURE(dy);
        const glm::vec4 a = scanrast::sample_grad(tex, s, uv, dx, dy);
        const glm::vec4 b = scanrast::sample(tex, s, uv, value());
        // Each channel lies within the texels' (any level's, the border's) range.
        for (const glm::vec4& c : {a, b})
            for (int k = 0; k < 4; ++k) {
                CHECK(c[k] == c[k]);
                CHECK(c[k] >= -1e-6f);
                CHECK(c[k] <= 1.0f + 1e-6f);
            }
        CHECK(std::isfinite(scanrast::texture_lod(tex, s, dx, dy)));
    }
}
