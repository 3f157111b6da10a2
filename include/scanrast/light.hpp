#pragma once
// Light sources: point, directional and spot lights with separate RGB
// intensities for the ambient, diffuse and specular terms, and distance
// attenuation 1 / (a + b d + c d^2); an area light as a grid of point lights.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "detail/numeric.hpp"

namespace scanrast {

struct Attenuation {
    float constant = 1.0f;   // a
    float linear = 0.0f;     // b
    float quadratic = 0.0f;  // c
};

// The distance attenuation factor 1 / (a + b d + c d^2).
inline float attenuation(const Attenuation& k, float distance) noexcept {
    return 1.0f / (k.constant + k.linear * distance + k.quadratic * distance * distance);
}

struct Light {
    // Homogeneous position as OpenGL takes it: w = 1 a point (or spot) light
    // at xyz, w = 0 a directional light shining from direction xyz (towards
    // the light). Given in the space of the scene (world space for draw()).
    glm::vec4 position{0.0f, 0.0f, 1.0f, 0.0f};
    glm::vec3 ambient{0.0f, 0.0f, 0.0f};   // Ia
    glm::vec3 diffuse{1.0f, 1.0f, 1.0f};   // Id
    glm::vec3 specular{1.0f, 1.0f, 1.0f};  // Is
    Attenuation attenuation{};             // point and spot lights only
    // Spot cone: a point light whose intensity is (cos angle)^spot_exponent
    // inside spot_cutoff degrees of spot_direction and 0 outside; a cutoff
    // of 180 makes it a plain point light.
    glm::vec3 spot_direction{0.0f, 0.0f, -1.0f};
    float spot_exponent = 0.0f;
    float spot_cutoff = 180.0f;

    bool is_directional() const noexcept { return position.w == 0.0f; }
    bool is_spot() const noexcept { return spot_cutoff != 180.0f; }
};

inline Light point_light(glm::vec3 position, glm::vec3 colour, Attenuation k = {}) {
    return Light{.position = glm::vec4(position, 1.0f), .diffuse = colour, .specular = colour, .attenuation = k};
}

// `towards_light` points from the surface to the light.
inline Light directional_light(glm::vec3 towards_light, glm::vec3 colour) {
    return Light{.position = glm::vec4(towards_light, 0.0f), .diffuse = colour, .specular = colour};
}

inline Light spot_light(glm::vec3 position, glm::vec3 direction, float cutoff_degrees, float exponent, glm::vec3 colour,
                        Attenuation k = {}) {
    return Light{.position = glm::vec4(position, 1.0f),
                 .diffuse = colour,
                 .specular = colour,
                 .attenuation = k,
                 .spot_direction = direction,
                 .spot_exponent = exponent,
                 .spot_cutoff = cutoff_degrees};
}

namespace detail {
// What is wrong with attenuation coefficients, or nullptr: validate() and
// area_light() report the same conditions.
inline const char* attenuation_problem(const Attenuation& k) noexcept {
    if (!std::isfinite(k.constant) || !std::isfinite(k.linear) || !std::isfinite(k.quadratic)) return "is not finite";
    if (k.constant < 0.0f || k.linear < 0.0f || k.quadratic < 0.0f) return "has a negative coefficient";
    if (k.constant == 0.0f && k.linear == 0.0f && k.quadratic == 0.0f) return "is all zero";
    return nullptr;
}
}  // namespace detail

// Throws scanrast::error naming the light and the first bad field: a NaN or
// infinity anywhere, a position with w other than 0 or 1, a negative
// attenuation coefficient or all three zero, a spot exponent outside
// [0, 128], a cutoff outside [0, 90] other than 180, a zero spot direction.
inline void validate(const Light& l, std::string_view where = "light") {
    const auto fail = [&](const std::string& why) { throw error(std::string(where) + why); };
    if (!detail::all_finite(l.position)) fail(".position is not finite");
    if (l.position.w != 0.0f && l.position.w != 1.0f) fail(".position.w must be 0 (directional) or 1 (point)");
    if (!detail::all_finite(l.ambient)) fail(".ambient is not finite");
    if (!detail::all_finite(l.diffuse)) fail(".diffuse is not finite");
    if (!detail::all_finite(l.specular)) fail(".specular is not finite");
    if (const char* why = detail::attenuation_problem(l.attenuation)) fail(std::string(".attenuation ") + why);
    if (!detail::all_finite(l.spot_direction)) fail(".spot_direction is not finite");
    if (!std::isfinite(l.spot_exponent) || l.spot_exponent < 0.0f || l.spot_exponent > 128.0f)
        fail(".spot_exponent must be in [0, 128]");
    if (!(l.spot_cutoff == 180.0f || (l.spot_cutoff >= 0.0f && l.spot_cutoff <= 90.0f)))
        fail(".spot_cutoff must be in [0, 90] or 180");
    if (l.is_spot() && glm::dot(l.spot_direction, l.spot_direction) == 0.0f) fail(".spot_direction is zero");
}

// 256 x 256 point lights: far more than a picture needs, and few enough to allocate.
inline constexpr int max_area_light_samples = 256;

// An area light: the rectangle centre +- edge_u / 2 +- edge_v / 2 (any
// parallelogram works alike), sampled as n x n point lights (n =
// samples_per_side) at the centres of its grid cells, the midpoint rule, each
// with 1 / n^2 of colour and ambient, so that far from the rectangle it lights
// like one point light of that colour. It returns the point lights rather than a light of a
// new kind so that the lighting equations, validate() and to_eye_space() need
// no new case; the cost is n^2 lights per area light.
// Throws scanrast::error naming the parameter: samples_per_side outside 1..256, a NaN or
// infinity, a zero-area rectangle (zero or parallel edges: no area to spread
// the light over, most likely a mistake), attenuation that validate() rejects,
// or a rectangle reaching beyond the float range.

inline std::vector<Light> area_light(glm::vec3 centre, glm::vec3 edge_u, glm::vec3 edge_v, int samples_per_side,
                                     glm::vec3 colour, glm::vec3 ambient = glm::vec3(0.0f), Attenuation k = {}) {
    const auto fail = [](const std::string& why) { throw error("area_light: " + why); };
    if (samples_per_side < 1 || samples_per_side > max_area_light_samples)
        fail("samples_per_side must be in 1.." + std::to_string(max_area_light_samples) + ", not " +
             std::to_string(samples_per_side));
    if (!detail::all_finite(centre)) fail("centre is not finite");
    if (!detail::all_finite(edge_u)) fail("edge_u is not finite");
    if (!detail::all_finite(edge_v)) fail("edge_v is not finite");
    if (!detail::all_finite(colour)) fail("colour is not finite");
    if (!detail::all_finite(ambient)) fail("ambient is not finite");
    // In double the cross product of floats is 0 only for parallel edges: no underflow of a tiny rectangle.
    if (glm::cross(glm::dvec3(edge_u), glm::dvec3(edge_v)) == glm::dvec3(0.0))
        fail("edge_u and edge_v span no area (zero or parallel)");
    if (const char* why = detail::attenuation_problem(k)) fail(std::string("k (attenuation) ") + why);
    const std::size_t n = std::size_t(samples_per_side);
    const float side = float(samples_per_side);
    const float share = 1.0f / (side * side);
    std::vector<Light> lights;
    lights.reserve(n * n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
            // Cell centres in (-1/2, 1/2), symmetric about 0.
            const float u = (float(i) + 0.5f) / side - 0.5f, v = (float(j) + 0.5f) / side - 0.5f;
            Light l = point_light(centre + u * edge_u + v * edge_v, share * colour, k);
            l.ambient = share * ambient;
            if (!detail::all_finite(l.position)) fail("centre + edges/2 overflows the float range");
            lights.push_back(l);
        }
    return lights;
}

// The light as seen from eye space: position by the view matrix, the spot
// direction by its upper 3x3 (as glLight does with the view loaded).
inline Light to_eye_space(Light l, const glm::mat4& view) {
    l.position = view * l.position;
    if (l.position.w != 0.0f) l.position = glm::vec4(glm::vec3(l.position) / l.position.w, 1.0f);
    l.spot_direction = glm::mat3(view) * l.spot_direction;
    return l;
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
