// state.hpp: Stats compares and adds field by field; Options' defaults are the documented ones.
#include <doctest/doctest.h>

#include <cstdint>

#include <scanrast/state.hpp>

namespace {

using scanrast::Stats;

// Stats with field k (0..8) set to v and the others to their index + 1.
Stats stats_with(int k, std::uint64_t v) {
    std::uint64_t f[9];
    for (int i = 0; i < 9; ++i) f[i] = i == k ? v : std::uint64_t(i + 1);
    return {f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8]};
}

}  // namespace

TEST_CASE("Stats: == compares every field, += adds every field") {
    const Stats base = stats_with(-1, 0);
    CHECK(base == stats_with(-1, 0));
    for (int k = 0; k < 9; ++k) {
        CAPTURE(k);
        CHECK_FALSE(base == stats_with(k, 100));
        Stats sum = stats_with(k, 100);
        sum += base;
        // Field k: 100 + (k + 1); every other field i: 2 (i + 1).
        std::uint64_t f[9];
        for (int i = 0; i < 9; ++i) f[i] = i == k ? 100 + std::uint64_t(k + 1) : 2 * std::uint64_t(i + 1);
        CHECK(sum == Stats{f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8]});
    }
}

TEST_CASE("Options: the defaults are the fast path on one thread, back-face culling, depth LESS, Gouraud") {
    const scanrast::Options o;
    CHECK(o.path == scanrast::Path::fast);
    CHECK(o.threads == 1);
    CHECK(o.cull == scanrast::CullMode::back);
    CHECK(o.front_face == scanrast::FrontFace::ccw);
    CHECK(o.depth_test);
    CHECK(o.depth_func == scanrast::DepthFunc::less);
    CHECK(o.depth_write);
    CHECK(o.shading == scanrast::Shading::gouraud);
    CHECK(o.interpolation == scanrast::Interpolation::perspective);
    CHECK_FALSE(o.viewport.has_value());
}
