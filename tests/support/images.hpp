#pragma once
// Comparing framebuffers, and printing their pixels in failure messages.

#include <algorithm>
#include <string>

#include <scanrast/framebuffer.hpp>

#include <doctest/doctest.h>

namespace doctest {
template <> struct StringMaker<scanrast::Rgba8> {
    static String convert(const scanrast::Rgba8& c) {
        return ("Rgba8{" + std::to_string(c.r) + ", " + std::to_string(c.g) + ", " + std::to_string(c.b) + ", " +
                std::to_string(c.a) + "}")
            .c_str();
    }
};
}  // namespace doctest

namespace test_support {

// The same size, and every colour and depth bit for bit.
template <class Colour>
bool same_pixels(const scanrast::BasicFramebuffer<Colour>& a, const scanrast::BasicFramebuffer<Colour>& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::equal(a.colour_pixels().begin(), a.colour_pixels().end(), b.colour_pixels().begin()) &&
           std::equal(a.depth_values().begin(), a.depth_values().end(), b.depth_values().begin());
}

}  // namespace test_support
