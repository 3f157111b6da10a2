#pragma once
// Small numeric helpers shared by the stages.

#include "config.hpp"
#if SCANRAST_CXX20

#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "../error.hpp"

namespace scanrast::detail {

// The integer operations beyond + - * & | that the rules shared by both paths
// (setup.hpp, framebuffer.hpp) are written in: here for a scalar integer, in
// fast/lanes.hpp for the fast path's int32 lanes, so that each rule is
// written once. A mask is bool here, a lane mask there.
template <class T> struct IntOps;

template <std::integral T> struct IntOps<T> {
    using Mask = bool;
    static constexpr T splat(std::int32_t c) noexcept { return T(c); }
    static constexpr T min(T a, T b) noexcept { return b < a ? b : a; }
    static constexpr T max(T a, T b) noexcept { return b > a ? b : a; }
    template <int S> static constexpr T shr(T a) noexcept {  // floor(a / 2^S): C++20's >> is arithmetic
        return T(a >> S);
    }
    static constexpr Mask ge(T a, T b) noexcept { return a >= b; }
    static constexpr Mask both(Mask a, Mask b) noexcept { return a && b; }
    static constexpr Mask either(Mask a, Mask b) noexcept { return a || b; }
    static constexpr T select(Mask m, T a, T b) noexcept { return m ? a : b; }
};

// Clamp to [0, 1] with NaN going to 0, so no NaN ever reaches a colour buffer.
inline float saturate(float x) noexcept { return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f; }

inline glm::vec3 saturate(glm::vec3 c) noexcept { return {saturate(c.x), saturate(c.y), saturate(c.z)}; }
inline glm::vec4 saturate(glm::vec4 c) noexcept { return {saturate(c.x), saturate(c.y), saturate(c.z), saturate(c.w)}; }

template <int N, class T> bool all_finite(const glm::vec<N, T>& v) noexcept {
    for (int i = 0; i < N; ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

inline bool all_finite(const glm::mat4& m) noexcept {
    for (int c = 0; c < 4; ++c)
        if (!all_finite(m[c])) return false;
    return true;
}

// Floor and ceiling of a / b for b > 0, exact for all 64-bit a.
inline std::int64_t floor_div(std::int64_t a, std::int64_t b) noexcept {
    const std::int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}
inline std::int64_t ceil_div(std::int64_t a, std::int64_t b) noexcept {
    const std::int64_t q = a / b;
    return (a % b != 0 && a > 0) ? q + 1 : q;
}

// x rounded to float, as a value the optimiser cannot see through. GCC 12
// at -O3 with AVX (its SLP vectorizer) has been seen to forward the double
// before the rounding to a later use of the float converted back to double;
// coverage depends on these bits, so the rounding is pinned down here.
inline float to_float_pinned(double x) noexcept {
    float f = float(x);
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    asm("" : "+x"(f));
#elif defined(__GNUC__)
    asm("" : "+r"(f));
#endif
    return f;
}

inline void require_finite(const glm::mat4& m, const char* what) {
    if (!all_finite(m)) throw error(std::string(what) + " has a NaN or infinite element");
}

// Fills n 32-bit words at p with `value`. On x86-64 with `rep stosd`:
// the processor's fast-string protocol writes whole cache lines without
// first reading them (a loop of stores reads every line of a buffer it
// clears from memory), which halves a frame clear's memory traffic.
inline void fill_words(void* p, std::uint32_t value, std::size_t n) noexcept {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    asm volatile("rep stosl" : "+D"(p), "+c"(n) : "a"(value) : "memory");
#else
    auto* w = static_cast<std::uint32_t*>(p);
    for (std::size_t i = 0; i < n; ++i) w[i] = value;
#endif
}

}  // namespace scanrast::detail
#endif  // SCANRAST_CXX20
