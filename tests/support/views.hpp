#pragma once
// Views over memory the tests own, with guard bytes around them.

#include <cstddef>
#include <vector>

#include <scanrast/framebuffer.hpp>

namespace test_support {

// A view of W x H pixels in a buffer with `guard` bytes of 0xA5 before the
// first row, between rows (stride - row bytes) and after the last, its first
// pixel at an odd address.
struct GuardedView {
    std::vector<std::byte> memory;
    std::size_t begin = 0, row_bytes = 0;
    scanrast::ColourView colour;
    scanrast::DepthView depth;

    static constexpr std::byte fill{0xA5};
    GuardedView(int w, int h, scanrast::PixelFormat f, std::ptrdiff_t stride, std::ptrdiff_t depth_stride) {
        const std::size_t guard = 13;
        row_bytes = std::size_t(w) * std::size_t(scanrast::pixel_bytes(f));
        const std::size_t colour_bytes = std::size_t(stride) * std::size_t(h - 1) + row_bytes;
        const std::size_t depth_bytes = std::size_t(depth_stride) * std::size_t(h - 1) + std::size_t(w) * 4;
        memory.assign(guard + colour_bytes + guard + depth_bytes + guard, fill);
        begin = guard;
        colour = {memory.data() + guard, w, h, stride, f};
        depth = {memory.data() + guard + colour_bytes + guard, w, h, depth_stride};
    }
    GuardedView(const GuardedView&) = delete;  // the views point into this object's memory
    GuardedView& operator=(const GuardedView&) = delete;

    // Every byte outside the pixels (and depth values) is still 0xA5.
    int touched_guard_bytes() const {
        std::vector<bool> inside(memory.size(), false);
        const auto mark = [&](const void* data, std::ptrdiff_t stride, int h, std::size_t row) {
            const std::size_t at = std::size_t(static_cast<const std::byte*>(data) - memory.data());
            for (int r = 0; r < h; ++r)
                for (std::size_t i = 0; i < row; ++i) inside[at + std::size_t(r) * std::size_t(stride) + i] = true;
        };
        mark(colour.data, colour.stride_bytes, colour.height, row_bytes);
        mark(depth.data, depth.stride_bytes, depth.height, std::size_t(depth.width) * 4);
        int n = 0;
        for (std::size_t i = 0; i < memory.size(); ++i) n += !inside[i] && memory[i] != fill;
        return n;
    }
    scanrast::FramebufferView view() const { return {colour, depth}; }
};

}  // namespace test_support
