#pragma once
// Error-free arithmetic on doubles (Dekker, Knuth; Shewchuk's expansions):
// a value is held exactly as a short sum of doubles. The clipper uses it to
// intersect edges of huge triangles with the clip planes without the
// catastrophic cancellation of a + t (b - a) when a and b are 1e38 apart.

#include "config.hpp"
#if SCANRAST_CXX20

#include <array>
#include <cmath>
#include <cstddef>

namespace scanrast::detail {

// s + e == a + b exactly (Knuth's two-sum).
inline void two_sum(double a, double b, double& s, double& e) noexcept {
    s = a + b;
    const double bv = s - a, av = s - bv;
    e = (a - av) + (b - bv);
}

// p + e == a b exactly (fused multiply-add gives the rounding error).
inline void two_product(double a, double b, double& p, double& e) noexcept {
    p = a * b;
    e = std::fma(a, b, -p);
}

// An exact sum of up to N doubles.
template <std::size_t N> struct Expansion {
    std::array<double, N> terms{};
    std::size_t count = 0;

    // Adds x exactly (Shewchuk's grow-expansion, zero terms dropped); a full
    // expansion folds its two smallest terms, which only matters far below
    // double precision of the result.
    void add(double x) noexcept {
        std::size_t out = 0;
        for (std::size_t i = 0; i < count; ++i) {
            double s, e;
            two_sum(x, terms[i], s, e);
            if (e != 0.0) terms[out++] = e;
            x = s;
        }
        if (out == N) {
            terms[N - 2] += terms[N - 1];
            out = N - 1;
        }
        terms[out++] = x;
        count = out;
    }
    void add_product(double a, double b) noexcept {
        double p, e;
        two_product(a, b, p, e);
        add(e);
        add(p);
    }
    // The value, correctly to about one rounding: terms grow in magnitude.
    double value() const noexcept {
        double v = 0.0;
        for (std::size_t i = 0; i < count; ++i) v += terms[i];
        return v;
    }
};

// The exact product and difference of two expansions.
template <std::size_t N, std::size_t A, std::size_t B>
Expansion<N> product(const Expansion<A>& a, const Expansion<B>& b) noexcept {
    Expansion<N> r;
    for (std::size_t i = 0; i < a.count; ++i)
        for (std::size_t j = 0; j < b.count; ++j) r.add_product(a.terms[i], b.terms[j]);
    return r;
}
template <std::size_t N, std::size_t A, std::size_t B>
Expansion<N> difference(const Expansion<A>& a, const Expansion<B>& b) noexcept {
    Expansion<N> r;
    for (std::size_t i = 0; i < a.count; ++i) r.add(a.terms[i]);
    for (std::size_t i = 0; i < b.count; ++i) r.add(-b.terms[i]);
    return r;
}

}  // namespace scanrast::detail
#endif  // SCANRAST_CXX20
