#pragma once
// The one exception type of scanrast: thrown for structurally bad input
// (a mesh, framebuffer, matrix, light or material that cannot be drawn)
// before any pixel changes.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <stdexcept>
#include <string>

namespace scanrast {

class error : public std::invalid_argument {
public:
    explicit error(const std::string& what) : std::invalid_argument("scanrast: " + what) {}
};

}  // namespace scanrast
#endif  // SCANRAST_CXX20
