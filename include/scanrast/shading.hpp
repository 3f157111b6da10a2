#pragma once
// Per-pixel Phong shading (Phong 1975): instead of lighting the vertices
// and interpolating their colours (Gouraud), interpolate the eye-space
// normal and position (perspective-correct unless the raster state says
// screen-linear), renormalise the normal, and evaluate the same lighting
// equations (lighting.hpp) at every fragment. The highlight then sits where
// the lighting model puts it, whatever the tessellation.
//
// PhongShader is a fragment shader for rasterize(), draw_indexed() and
// draw_triangles(); draw() uses it for Shading::phong.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <glm/glm.hpp>

#include "lighting.hpp"
#include "material.hpp"
#include "raster.hpp"
#include "vertex.hpp"

namespace scanrast {

struct PhongShader {
    LightingEnvironment environment{};   // lights in eye space, as for the vertex stage
    const Material* material = nullptr;  // must be set

    // The lit colour of one fragment. The interpolated normal is shorter than
    // unit between differing vertex normals, so it is renormalised; one that
    // interpolates to zero (or NaN) gets no directional light, as a zero
    // vertex normal does in the vertex stage.
    glm::vec4 operator()(const Fragment& f) const noexcept {
        const glm::vec3 n = unit_or_zero(f.eye_normal);
        return glm::vec4(illuminate(environment, *material, f.eye_position, n), material->alpha);
    }
};

}  // namespace scanrast
#endif  // SCANRAST_CXX20
