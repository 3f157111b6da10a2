#pragma once
// Random numbers for the tests: a generator that gives the same cases with
// every compiler, and draws from std::mt19937 for the tests seeded that way.

#include <cstdint>
#include <random>

#include <glm/glm.hpp>

namespace test_support {

// splitmix64: the same cases for a seed with every compiler and library
// (std:: distributions differ between implementations).
class Rng {
public:
    explicit Rng(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    int below(int n) { return int(next() % std::uint64_t(n)); }
    double sign() { return below(2) ? 1.0 : -1.0; }
    // x, y, z, w uniform in [lo, hi), drawn in that order (never several
    // draws in one expression: the order of evaluation would be unspecified).
    glm::dvec4 box(const glm::dvec4& lo, const glm::dvec4& hi) {
        glm::dvec4 r;
        for (int i = 0; i < 4; ++i) r[i] = uniform(lo[i], hi[i]);
        return r;
    }

private:
    std::uint64_t state_;
};

// An integer in [lo, hi] and a real in [lo, hi) from std::mt19937.
inline std::int64_t rand_int(std::mt19937& rng, std::int64_t lo, std::int64_t hi) {
    return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
}
inline double rand_real(std::mt19937& rng, double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline bool coin(std::mt19937& rng) { return rand_int(rng, 0, 1) == 1; }

}  // namespace test_support
