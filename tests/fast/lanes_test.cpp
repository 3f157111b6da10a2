// The SIMD lanes of the fast path (fast/pass/lanes.hpp) against scalar code:
// pow's error bound, colour packing, compress_store and the moves between
// lanes and records.

#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <scanrast/fast/dispatch.hpp>

TEST_CASE("simd::compress_store keeps the chosen lanes in lane order") {
    namespace simd = scanrast::fast::native::simd;
    constexpr int N = simd::width;
    alignas(64) std::int32_t lanes[N];
    for (int i = 0; i < N; ++i) lanes[i] = 100 + 7 * i;
    const simd::I v = simd::I::load(lanes);
    for (std::uint32_t mask = 0; mask < (1u << N); mask += N >= 8 ? 37u : 1u) {
        CAPTURE(mask);
        std::int32_t out[N + 1];
        for (std::int32_t& o : out) o = -1;
        const int n = simd::compress_store(v, mask, out);
        CHECK(n == std::popcount(mask));
        int k = 0;
        for (int i = 0; i < N; ++i)
            if (mask >> i & 1u) CHECK(out[k++] == lanes[i]);
        CHECK(out[N] == -1);  // at most `width` words written
    }
}

TEST_CASE("simd::pow holds its stated error bound") {
    namespace simd = scanrast::fast::native::simd;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> ux(0.0f, 1.0f), uy(0.0f, 128.0f);
    double worst = 0.0;
    int small_wrong = 0;
    for (int it = 0; it < 20000; ++it) {
        alignas(64) float xs[simd::width], ys[simd::width], out[simd::width];
        for (int i = 0; i < simd::width; ++i) {
            xs[i] = it % 3 == 0 ? std::pow(ux(rng), 6.0f) : ux(rng);
            ys[i] = it % 4 == 0 ? 2.0f * ux(rng) : uy(rng);
        }
        simd::pow(simd::F::load(xs), simd::F::load(ys)).store(out);
        for (int i = 0; i < simd::width; ++i) {
            const double exact = std::pow(double(xs[i]), double(ys[i]));
            if (exact >= 1e-30)
                worst = std::max(worst, std::abs(out[i] / exact - 1.0));
            else
                small_wrong += !(out[i] < 1e-30f);
        }
    }
    CAPTURE(worst);
    CHECK(worst < scanrast::fast::native::simd::pow_relative_error_bound);
    CHECK(small_wrong == 0);
    // The lighting equations' special cases.
    alignas(64) float x0[simd::width], y0[simd::width], out[simd::width];
    for (int i = 0; i < simd::width; ++i) x0[i] = 0.0f, y0[i] = 0.0f;
    simd::pow(simd::F::load(x0), simd::F::load(y0)).store(out);
    CHECK(out[0] == 1.0f);  // x^0 = 1
    for (int i = 0; i < simd::width; ++i) y0[i] = 5.0f;
    simd::pow(simd::F::load(x0), simd::F::load(y0)).store(out);
    CHECK(out[0] == 0.0f);  // 0^y = 0
}

TEST_CASE("simd::pack_rgba8 saturates each channel and orders the bytes r, g, b, a") {
    namespace simd = scanrast::fast::native::simd;
    std::mt19937 rng(11);
    std::uniform_int_distribution<std::int32_t> any(-70000, 70000), byte(-2, 257);
    for (int it = 0; it < 2000; ++it) {
        alignas(64) std::int32_t c[3][simd::width];
        for (auto& channel : c)
            for (int i = 0; i < simd::width; ++i) channel[i] = it % 2 ? any(rng) : byte(rng);
        alignas(64) std::int32_t out[simd::width];
        simd::pack_rgba8(simd::I::load(c[0]), simd::I::load(c[1]), simd::I::load(c[2])).store(out);
        for (int i = 0; i < simd::width; ++i) {
            // Memory order r, g, b, a: the bytes of an Rgba8.
            std::uint8_t p[4];
            std::memcpy(p, out + i, 4);
            const auto sat = [](std::int32_t v) { return std::uint8_t(std::clamp(v, 0, 255)); };
            CAPTURE(it);
            CAPTURE(i);
            CHECK(p[0] == sat(c[0][i]));
            CHECK(p[1] == sat(c[1][i]));
            CHECK(p[2] == sat(c[2][i]));
            CHECK(p[3] == 255);
        }
    }
}

TEST_CASE("simd::store_records8, store_records6 and load_vec3 move lanes to and from records") {
    namespace simd = scanrast::fast::native::simd;
    constexpr int N = simd::width;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-100.0f, 100.0f);
    alignas(64) float rows[8][N];
    simd::F lanes[8];
    for (int r = 0; r < 8; ++r) {
        for (int i = 0; i < N; ++i) rows[r][i] = u(rng);
        lanes[r] = simd::F::load(rows[r]);
    }
    // Records of `size` values end to end: record i holds lane i of rows[0 .. size - 1];
    // one record past the end must stay.
    const auto check_records = [&](const std::vector<float>& records, int size) {
        for (int i = 0; i < N; ++i)
            for (int r = 0; r < size; ++r) {
                CAPTURE(size);
                CAPTURE(i);
                CAPTURE(r);
                CHECK(records[std::size_t(size * i + r)] == rows[r][i]);
            }
        for (int k = size * N; k < size * N + size; ++k) CHECK(records[std::size_t(k)] == -1.0f);
    };
    std::vector<float> eight(8 * N + 8, -1.0f), six(6 * N + 6, -1.0f);
    simd::store_records8(lanes, eight.data());
    check_records(eight, 8);
    const simd::F six_lanes[6] = {lanes[0], lanes[1], lanes[2], lanes[3], lanes[4], lanes[5]};
    simd::store_records6(six_lanes, six.data());  // the vertex stage's PackedVertex
    check_records(six, 6);

    std::vector<float> xyz(3 * N);
    for (float& f : xyz) f = u(rng);
    simd::F x, y, z;
    simd::load_vec3(xyz.data(), x, y, z);
    alignas(64) float out[3][N];
    x.store(out[0]), y.store(out[1]), z.store(out[2]);
    for (int i = 0; i < N; ++i)
        for (int c = 0; c < 3; ++c) {
            CAPTURE(i);
            CAPTURE(c);
            CHECK(out[c][i] == xyz[std::size_t(3 * i + c)]);
        }
}
