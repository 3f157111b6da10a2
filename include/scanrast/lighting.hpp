#pragma once
// The lighting equations, evaluated at one surface point in eye space (the
// eye at the origin, looking down -z). Two models:
//
//   phong   the lecture's model. Per light
//             ambient  ka Ia
//           + att spot (diffuse  kd Id max(l.n, 0)
//                     + specular ks Is max(v.r, 0)^shininess),
//           r = 2 (l.n) n - l the mirror direction, specular 0 where l.n <= 0,
//           att = 1 / (a + b d + c d^2) on diffuse and specular only.
//   opengl  the OpenGL 2.1 fixed-function equation (spec 2.14.1). Per light
//           att spot (ka Ia + kd Id max(n.l, 0) + ks Is max(n.h, 0)^shininess),
//           h = normalize(l + v) Blinn's half vector, specular 0 where
//           n.l <= 0 (as Mesa's fixed-function vertex program does).
//
// Both add emission + global ambient x ka, use a local viewer
// (v = normalize(-p)), take any number of point, directional and spot
// lights, and clamp the sum to [0, 1]. A zero normal (the vertex stage
// gives one for a NaN or zero-length input normal) gets no diffuse or
// specular light: the colour is emission plus the ambient terms.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <cmath>
#include <limits>
#include <span>

#include <glm/glm.hpp>

#include "detail/numeric.hpp"
#include "light.hpp"
#include "material.hpp"

namespace scanrast {

enum class LightingModel { phong, opengl };

// Everything that lights a surface apart from its material: the lights in
// eye space and the light-model ambient.
struct LightingEnvironment {
    std::span<const Light> lights;  // in eye space (see to_eye_space)
    glm::vec3 global_ambient{0.2f, 0.2f, 0.2f};
    LightingModel model = LightingModel::opengl;
};

// One light's contribution, term by term, attenuation and spot included.
struct LightTerms {
    glm::vec3 ambient{0.0f};
    glm::vec3 diffuse{0.0f};
    glm::vec3 specular{0.0f};
    glm::vec3 sum() const noexcept { return ambient + diffuse + specular; }
};

// A material coefficient times a light's (ka Ia, kd Id, ks Is), kept finite:
// two huge finite values give the largest float instead of infinity, so a
// term whose factor is 0 (unlit, outside a spot cone) is 0, not inf x 0 = NaN.
inline glm::vec3 coefficient(glm::vec3 material, glm::vec3 light) noexcept {
    const float big = std::numeric_limits<float>::max();
    return glm::clamp(material * light, glm::vec3(-big), glm::vec3(big));
}

// Lambert's cosine law: the diffuse factor max(l.n, 0).
inline float lambert(glm::vec3 n, glm::vec3 l) noexcept { return glm::max(glm::dot(l, n), 0.0f); }

// The mirror direction of l about n: r = 2 (l.n) n - l.
inline glm::vec3 mirror_direction(glm::vec3 l, glm::vec3 n) noexcept { return 2.0f * glm::dot(l, n) * n - l; }

// Blinn's half vector h = normalize(l + v).
inline glm::vec3 half_vector(glm::vec3 l, glm::vec3 v) noexcept {
    const glm::vec3 s = l + v;
    const float len2 = glm::dot(s, s);
    return len2 > 0.0f ? s / std::sqrt(len2) : glm::vec3(0.0f);
}

// Direction from the surface point to the eye at the origin (local viewer).
inline glm::vec3 view_direction(glm::vec3 p) noexcept {
    const float len2 = glm::dot(p, p);
    return len2 > 0.0f ? -p / std::sqrt(len2) : glm::vec3(0.0f, 0.0f, 1.0f);
}

// Unit vector from p towards the light, and the distance to it (0 for a
// directional light).
struct LightDirection {
    glm::vec3 l{0.0f};
    float distance = 0.0f;
};
inline LightDirection light_direction(const Light& light, glm::vec3 p) noexcept {
    const glm::vec3 towards = light.is_directional() ? glm::vec3(light.position) : glm::vec3(light.position) - p;
    const float len = std::sqrt(glm::dot(towards, towards));
    if (!(len > 0.0f)) return {};
    return {towards / len, light.is_directional() ? 0.0f : len};
}

// The spot factor: (cos angle between -l and the spot axis)^exponent inside
// the cutoff cone, 0 outside, 1 for a light that is not a spot.
inline float spot_factor(const Light& light, glm::vec3 l) noexcept {
    if (!light.is_spot() || light.is_directional()) return 1.0f;
    const glm::vec3 axis = glm::normalize(light.spot_direction);
    const float cos_angle = glm::dot(-l, axis);
    if (cos_angle < std::cos(glm::radians(light.spot_cutoff))) return 0.0f;
    return std::pow(glm::max(cos_angle, 0.0f), light.spot_exponent);
}

inline float distance_attenuation(const Light& light, float distance) noexcept {
    return light.is_directional() ? 1.0f : attenuation(light.attenuation, distance);
}

// The lecture's Phong model for one light; p and n in eye space, n unit or zero.
inline LightTerms phong_terms(const Light& light, const Material& m, glm::vec3 p, glm::vec3 n) noexcept {
    LightTerms t;
    t.ambient = coefficient(m.ambient, light.ambient);
    const LightDirection ld = light_direction(light, p);
    const float l_dot_n = glm::dot(ld.l, n);
    if (!(l_dot_n > 0.0f)) return t;
    const float k = distance_attenuation(light, ld.distance) * spot_factor(light, ld.l);
    const glm::vec3 v = view_direction(p);
    const glm::vec3 r = mirror_direction(ld.l, n);
    t.diffuse = (l_dot_n * k) * coefficient(m.diffuse, light.diffuse);
    t.specular = (std::pow(glm::max(glm::dot(v, r), 0.0f), m.shininess) * k) * coefficient(m.specular, light.specular);
    return t;
}

// The OpenGL 2.1 fixed-function equation for one light (Blinn half vector).
inline LightTerms opengl_terms(const Light& light, const Material& m, glm::vec3 p, glm::vec3 n) noexcept {
    const LightDirection ld = light_direction(light, p);
    const float k = distance_attenuation(light, ld.distance) * spot_factor(light, ld.l);
    LightTerms t;
    t.ambient = k * coefficient(m.ambient, light.ambient);
    const float n_dot_l = glm::dot(n, ld.l);
    if (!(n_dot_l > 0.0f)) return t;
    const glm::vec3 h = half_vector(ld.l, view_direction(p));
    t.diffuse = (n_dot_l * k) * coefficient(m.diffuse, light.diffuse);
    t.specular = (std::pow(glm::max(glm::dot(n, h), 0.0f), m.shininess) * k) * coefficient(m.specular, light.specular);
    return t;
}

inline LightTerms light_terms(LightingModel model, const Light& light, const Material& m, glm::vec3 p,
                              glm::vec3 n) noexcept {
    return model == LightingModel::phong ? phong_terms(light, m, p, n) : opengl_terms(light, m, p, n);
}

// The light-independent part: emission + global ambient x ka.
inline glm::vec3 emission_and_global_ambient(const Material& m, glm::vec3 global_ambient) noexcept {
    return m.emission + global_ambient * m.ambient;
}

// The lit colour at p with normal n, unclamped.
inline glm::vec3 illuminate_unclamped(const LightingEnvironment& env, const Material& m, glm::vec3 p,
                                      glm::vec3 n) noexcept {
    glm::vec3 c = emission_and_global_ambient(m, env.global_ambient);
    for (const Light& light : env.lights) c += light_terms(env.model, light, m, p, n).sum();
    return c;
}

// The lit colour at p with normal n, clamped to [0, 1].
inline glm::vec3 illuminate(const LightingEnvironment& env, const Material& m, glm::vec3 p, glm::vec3 n) noexcept {
    return detail::saturate(illuminate_unclamped(env, m, p, n));
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
