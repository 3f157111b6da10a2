#pragma once
// A 64-byte aligned allocator, so that rows of the buffers start on cache
// lines and vector loads never straddle one at a row start.

#include "config.hpp"
#if SCANRAST_CXX20

#include <cstddef>
#include <new>
#include <vector>

namespace scanrast::detail {

template <class T, std::size_t Alignment = 64> struct AlignedAllocator {
    using value_type = T;
    AlignedAllocator() noexcept = default;
    template <class U> AlignedAllocator(const AlignedAllocator<U, Alignment>&) noexcept {}
    template <class U> struct rebind { using other = AlignedAllocator<U, Alignment>; };
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Alignment))); }
    void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(Alignment)); }
    friend bool operator==(const AlignedAllocator&, const AlignedAllocator&) noexcept { return true; }
};

template <class T> using aligned_vector = std::vector<T, AlignedAllocator<T>>;

}  // namespace scanrast::detail
#endif  // SCANRAST_CXX20
