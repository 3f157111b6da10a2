#pragma once
// Checks the tests share: numbers within a tolerance, and the messages of
// the errors scanrast throws.

#include <cmath>
#include <string>

#include <scanrast/error.hpp>

#include <doctest/doctest.h>
#include <glm/glm.hpp>

// |got - want| <= tolerance, for one number.
#define CHECK_NEAR(got, want, tolerance)                                   \
    do {                                                                   \
        const double got_ = double(got);                                   \
        const double want_ = double(want);                                 \
        INFO("got ", got_, ", expected ", want_, " within ", (tolerance)); \
        CHECK(std::abs(got_ - want_) <= (tolerance));                      \
    } while (false)

// |got - want| <= tolerance, component by component, for N numbers.
#define CHECK_NEAR_N(N, got, want, tolerance)                                                                \
    do {                                                                                                     \
        const glm::vec<N, double> gotn_ = glm::vec<N, double>(got);                                          \
        const glm::vec<N, double> wantn_ = glm::vec<N, double>(want);                                        \
        for (int i_ = 0; i_ < (N); ++i_) {                                                                   \
            INFO("component ", i_, ": got ", gotn_[i_], ", expected ", wantn_[i_], " within ", (tolerance)); \
            CHECK(std::abs(gotn_[i_] - wantn_[i_]) <= (tolerance));                                          \
        }                                                                                                    \
    } while (false)
#define CHECK_NEAR3(got, want, tolerance) CHECK_NEAR_N(3, got, want, tolerance)
#define CHECK_NEAR4(got, want, tolerance) CHECK_NEAR_N(4, got, want, tolerance)

namespace test_support {

// The message of the scanrast::error that `fn` throws ("" if none).
template <class Fn> std::string error_message(Fn&& fn) {
    try {
        fn();
    } catch (const scanrast::error& e) {
        return e.what();
    }
    return {};
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace test_support
