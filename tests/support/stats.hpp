#pragma once
// Checks of the Stats a draw returns.

#include <scanrast/state.hpp>

#include <doctest/doctest.h>

namespace test_support {

// Every triangle in is counted once: dropped, outside, culled, degenerate or rasterized.
inline bool partition_holds(const scanrast::Stats& s) {
    return s.triangles_in == s.dropped_non_finite + s.outside + s.culled + s.degenerate + s.rasterized;
}

// a == b, field by field, so that a failure names the field.
inline void check_same_stats(const scanrast::Stats& a, const scanrast::Stats& b) {
    CHECK(a.triangles_in == b.triangles_in);
    CHECK(a.dropped_non_finite == b.dropped_non_finite);
    CHECK(a.outside == b.outside);
    CHECK(a.clipped == b.clipped);
    CHECK(a.culled == b.culled);
    CHECK(a.degenerate == b.degenerate);
    CHECK(a.rasterized == b.rasterized);
    CHECK(a.fragments_shaded == b.fragments_shaded);
    CHECK(a.fragments_passed == b.fragments_passed);
}

}  // namespace test_support
