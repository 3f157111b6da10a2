// The framebuffer (framebuffer.hpp): the 8-bit conversion, clearing,
// window coordinates against memory rows (window y = 0 is the last memory
// row), the size limits, and the float format.

#include <doctest/doctest.h>

#include "support/images.hpp"
#include "support/oracles.hpp"

#include <scanrast/error.hpp>
#include <scanrast/framebuffer.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include <glm/glm.hpp>

namespace {

using scanrast::Framebuffer;
using scanrast::FramebufferF;
using scanrast::Rgba8;
using test_support::unorm8_oracle;

}  // namespace

TEST_CASE("to_unorm8 rounds half to even of c 255 in float, after clamping") {
    using scanrast::to_unorm8;
    CHECK(to_unorm8(0.0f) == 0);
    CHECK(to_unorm8(-0.0f) == 0);
    CHECK(to_unorm8(1.0f) == 255);
    CHECK(to_unorm8(-0.5f) == 0);
    CHECK(to_unorm8(-1e30f) == 0);
    CHECK(to_unorm8(-std::numeric_limits<float>::infinity()) == 0);
    CHECK(to_unorm8(1.0000001f) == 255);
    CHECK(to_unorm8(2.0f) == 255);
    CHECK(to_unorm8(1e30f) == 255);
    CHECK(to_unorm8(std::numeric_limits<float>::infinity()) == 255);
    CHECK(to_unorm8(std::numeric_limits<float>::quiet_NaN()) == 0);
    CHECK(to_unorm8(-std::numeric_limits<float>::quiet_NaN()) == 0);
    CHECK(to_unorm8(std::bit_cast<float>(0x7fa00001u)) == 0);  // a signalling NaN's bit pattern
    CHECK(to_unorm8(std::numeric_limits<float>::denorm_min()) == 0);
    CHECK(to_unorm8(1.0f / 255.0f) == 1);
    CHECK(to_unorm8(254.0f / 255.0f) == 254);
    CHECK(to_unorm8(0.5f) == 128);  // 127.5: to even
    CHECK(to_unorm8(0.3f) == 76);   // 76.5 in float: to even
    CHECK(to_unorm8(0.7f) == 178);  // 178.5 in float: to even
    CHECK(scanrast::to_rgba8(glm::vec4(0.0f, 0.5f, 1.0f, -1.0f)) == scanrast::Rgba8{0, 128, 255, 0});

    SUBCASE("near ties: floats c whose product c 255 in float is exactly k + 1/2") {
        int ties = 0;
        for (int k = 0; k < 255; ++k) {
            INFO("k ", k);
            const float target = float(k) + 0.5f;
            // Search the floats within 8 ulps of (k + 1/2) / 255.
            float c = float((k + 0.5) / 255.0);
            for (int i = 0; i < 8; ++i) c = std::nextafter(c, 0.0f);
            int steps = 0;
            while (c * 255.0f != target && steps++ < 16) c = std::nextafter(c, 1.0f);
            REQUIRE(c * 255.0f == target);
            ++ties;
            CHECK(int(to_unorm8(c)) == (k % 2 == 0 ? k : k + 1));
            // Every float whose product rounds to the tie goes to even; the neighbours either side
            // go down and up (their products, in float, below and above the tie).
            float lo = c, hi = c;
            while (std::nextafter(lo, 0.0f) * 255.0f == target) lo = std::nextafter(lo, 0.0f);
            while (std::nextafter(hi, 1.0f) * 255.0f == target) hi = std::nextafter(hi, 1.0f);
            for (float x = lo; x <= hi; x = std::nextafter(x, 1.0f))
                CHECK(int(to_unorm8(x)) == (k % 2 == 0 ? k : k + 1));
            CHECK(int(to_unorm8(std::nextafter(lo, 0.0f))) == k);
            CHECK(int(to_unorm8(std::nextafter(hi, 1.0f))) == k + 1);
        }
        CHECK(ties == 255);
    }
    SUBCASE("a sweep over the floats in [0, 1] and beyond") {
        int bad = 0;
        std::uint32_t first = 0;
        const std::uint32_t end = std::bit_cast<std::uint32_t>(1.0f) + 4096u;
        for (std::uint32_t bits = 0; bits <= end; bits += 251u) {
            const float c = std::bit_cast<float>(bits);
            if (to_unorm8(c) != unorm8_oracle(c) && bad++ == 0) first = bits;
            if (to_unorm8(-c) != 0 && bad++ == 0) first = bits | 0x80000000u;
        }
        // Every float within 64 ulps of each k / 255 and (k + 1/2) / 255.
        for (int k = 0; k <= 255; ++k)
            for (const double q : {k / 255.0, (k + 0.5) / 255.0}) {
                float c = float(q);
                for (int i = 0; i < 64; ++i) c = std::nextafter(c, -1.0f);
                for (int i = 0; i < 129; ++i, c = std::nextafter(c, 2.0f))
                    if (to_unorm8(c) != unorm8_oracle(c) && bad++ == 0) first = std::bit_cast<std::uint32_t>(c);
            }
        INFO("first difference at bit pattern ", first);
        CHECK(bad == 0);
    }
}

TEST_CASE("Framebuffer: a new buffer is black, transparent and at depth 1; clear sets every pixel") {
    Framebuffer fb(5, 3);
    CHECK(fb.width() == 5);
    CHECK(fb.height() == 3);
    REQUIRE(fb.colour_pixels().size() == 15u);
    REQUIRE(fb.depth_values().size() == 15u);
    for (const Rgba8 px : std::as_const(fb).colour_pixels()) CHECK(px == Rgba8{0, 0, 0, 0});
    for (const float z : std::as_const(fb).depth_values()) CHECK(z == 1.0f);

    fb.clear(glm::vec4(0.2f, 0.5f, 1.5f, -1.0f), 0.25f);  // converted as to_rgba8 does: clamped, rounded
    const Rgba8 want{51, 128, 255, 0};
    for (const Rgba8 px : std::as_const(fb).colour_pixels()) CHECK(px == want);
    for (const float z : std::as_const(fb).depth_values()) CHECK(z == 0.25f);
    // clear's depth defaults to 1; clear_colour and clear_depth each leave the other buffer alone.
    fb.clear(glm::vec4(1.0f));
    CHECK(fb.depth(4, 2) == 1.0f);
    fb.clear_depth(0.5f);
    CHECK(fb.colour(0, 0) == Rgba8{255, 255, 255, 255});
    CHECK(fb.depth(2, 1) == 0.5f);
    fb.clear_colour(glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
    CHECK(fb.colour(3, 1) == Rgba8{0, 0, 255, 255});
    CHECK(fb.depth(3, 1) == 0.5f);
}

TEST_CASE("Framebuffer: pixel (x, y) in window coordinates is memory row H - 1 - y, column x") {
    const int W = 7, H = 4;
    Framebuffer fb(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            fb.colour(x, y) = Rgba8{std::uint8_t(x), std::uint8_t(y), 9, 255};
            fb.depth(x, y) = float(10 * y + x);
        }
    const std::span<const Rgba8> mem = std::as_const(fb).colour_pixels();
    const std::span<const float> depth = std::as_const(fb).depth_values();
    for (int r = 0; r < H; ++r)
        for (int x = 0; x < W; ++x) {
            CAPTURE(r);
            CAPTURE(x);
            const std::size_t i = std::size_t(r) * W + std::size_t(x);
            CHECK(mem[i] == Rgba8{std::uint8_t(x), std::uint8_t(H - 1 - r), 9, 255});
            CHECK(depth[i] == float(10 * (H - 1 - r) + x));
        }
    CHECK(fb.row_of(0) == H - 1);
    CHECK(fb.row_of(H - 1) == 0);
    CHECK(fb.index(0, 0) == std::size_t(H - 1) * W);
    CHECK(fb.index(W - 1, H - 1) == std::size_t(W - 1));
    // read() is the pixel as float RGBA.
    CHECK(fb.read(3, 0) == glm::vec4(3.0f, 0.0f, 9.0f, 255.0f) / 255.0f);
}

TEST_CASE("Framebuffer: every size from 1 to max_framebuffer_size; any other throws scanrast::error") {
    const int max = scanrast::max_framebuffer_size;
    // Sizes as pairs, not structured bindings: clang 14 cannot capture those in CAPTURE's lambda.
    for (const std::pair<int, int>& s : {std::pair{1, 1}, std::pair{max, 1}, std::pair{1, max}, std::pair{3, 2}}) {
        const int w = s.first, h = s.second;
        CAPTURE(w);
        CAPTURE(h);
        CHECK_NOTHROW(Framebuffer(w, h));
        CHECK_NOTHROW(scanrast::validate_size(w, h));
    }
    for (const std::pair<int, int>& s :
         {std::pair{0, 1}, std::pair{1, 0}, std::pair{-1, 5}, std::pair{max + 1, 1}, std::pair{1, max + 1},
          std::pair{std::numeric_limits<int>::min(), 1}, std::pair{1, std::numeric_limits<int>::max()}}) {
        const int w = s.first, h = s.second;
        const std::string size = std::to_string(w) + "x" + std::to_string(h);
        CAPTURE(size);
        CHECK_THROWS_WITH_AS(Framebuffer(w, h), doctest::Contains(("framebuffer size " + size).c_str()),
                             scanrast::error);
        CHECK_THROWS_AS(FramebufferF(w, h), std::invalid_argument);  // scanrast::error is one
        CHECK_THROWS_WITH_AS(scanrast::validate_size(w, h, "picture"),
                             doctest::Contains(("picture size " + size).c_str()), scanrast::error);
    }
}

TEST_CASE("FramebufferF: float colour, stored saturated; store_colour and load_colour of both formats") {
    FramebufferF fb(2, 2);
    fb.clear(glm::vec4(0.3f, 1.5f, -0.5f, 0.7f), 0.0f);
    CHECK(fb.colour(1, 1) == glm::vec4(0.3f, 1.0f, 0.0f, 0.7f));  // exact, not rounded to 8 bits
    CHECK(fb.read(0, 1) == glm::vec4(0.3f, 1.0f, 0.0f, 0.7f));
    CHECK(fb.depth(0, 0) == 0.0f);

    glm::vec4 f{};
    scanrast::store_colour(f, glm::vec4(std::numeric_limits<float>::quiet_NaN(), 2.0f, 0.25f, -3.0f));
    CHECK(f == glm::vec4(0.0f, 1.0f, 0.25f, 0.0f));  // NaN to 0, as to_unorm8
    Rgba8 p{};
    scanrast::store_colour(p, glm::vec4(0.3f, 0.7f, 0.5f, 1.0f));
    CHECK(p == Rgba8{unorm8_oracle(0.3f), unorm8_oracle(0.7f), unorm8_oracle(0.5f), 255});
    CHECK(scanrast::load_colour(Rgba8{0, 51, 255, 102}) == glm::vec4(0.0f, 0.2f, 1.0f, 0.4f));
    CHECK(scanrast::load_colour(f) == f);
    // Every byte survives load_colour and store_colour.
    for (int v = 0; v < 256; ++v) {
        Rgba8 q{};
        scanrast::store_colour(q, scanrast::load_colour(Rgba8{std::uint8_t(v), 0, 0, 0}));
        CHECK(int(q.r) == v);
    }
}
