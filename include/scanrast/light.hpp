#pragma once
// Light sources: point, directional and spot lights with separate RGB
// intensities for the ambient, diffuse and specular terms, and distance
// attenuation 1 / (a + b d + c d^2).

#include "detail/config.hpp"

#include <cmath>
#include <string>
#include <string_view>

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

inline Light spot_light(glm::vec3 position, glm::vec3 direction, float cutoff_degrees, float exponent,
                        glm::vec3 colour, Attenuation k = {}) {
    return Light{.position = glm::vec4(position, 1.0f),
                 .diffuse = colour,
                 .specular = colour,
                 .attenuation = k,
                 .spot_direction = direction,
                 .spot_exponent = exponent,
                 .spot_cutoff = cutoff_degrees};
}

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
    const Attenuation& k = l.attenuation;
    if (!std::isfinite(k.constant) || !std::isfinite(k.linear) || !std::isfinite(k.quadratic))
        fail(".attenuation is not finite");
    if (k.constant < 0.0f || k.linear < 0.0f || k.quadratic < 0.0f) fail(".attenuation has a negative coefficient");
    if (k.constant == 0.0f && k.linear == 0.0f && k.quadratic == 0.0f) fail(".attenuation is all zero");
    if (!detail::all_finite(l.spot_direction)) fail(".spot_direction is not finite");
    if (!std::isfinite(l.spot_exponent) || l.spot_exponent < 0.0f || l.spot_exponent > 128.0f)
        fail(".spot_exponent must be in [0, 128]");
    if (!(l.spot_cutoff == 180.0f || (l.spot_cutoff >= 0.0f && l.spot_cutoff <= 90.0f)))
        fail(".spot_cutoff must be in [0, 90] or 180");
    if (l.is_spot() && glm::dot(l.spot_direction, l.spot_direction) == 0.0f) fail(".spot_direction is zero");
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
