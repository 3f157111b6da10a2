#pragma once
// What the fast path's vertex stage (fast/pass/vertex.hpp) writes and
// reads, the same for every SIMD width: the packed vertex records, the
// vertex arrays and a draw's uniforms, lights prepared.

#include "../detail/config.hpp"
#if SCANRAST_CXX20

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "../clip.hpp"
#include "../lighting.hpp"
#include "../texture.hpp"
#include "../mesh.hpp"
#include "../setup.hpp"
#include "../vertex.hpp"
#include "../detail/aligned.hpp"

namespace scanrast::fast {

// One vertex as setup and the rasterizer read it, in 24 bytes: the vertex
// arrays are the largest thing a frame writes and reads back, and on two
// cores memory is what both wait for. Colour as 16-bit fractions
// (unorm16, 65535 = 1) is 256 times finer than the 8-bit output.
struct PackedVertex {
    std::int32_t x, y;        // 16.8 fixed window position (valid where the outcode has no clip bit)
    float z, inv_w;           // window depth, 1 / w
    std::uint16_t colour[3];  // r, g, b in [0, 1] as unorm16
    std::uint16_t code;       // outcode
};
static_assert(sizeof(PackedVertex) == 24 && alignof(PackedVertex) == 4);
static_assert(outcode_non_finite < (1u << 16));
inline constexpr float unorm16_scale = 1.0f / 65535.0f;

// c in [0, 1] (NaN as 0) to the nearest unorm16.
inline std::uint16_t to_unorm16(float c) noexcept {
    const float t = c >= 0.0f ? (c <= 1.0f ? c : 1.0f) : 0.0f;
    return std::uint16_t(t * 65535.0f + 0.5f);
}
inline float from_unorm16(std::uint16_t c) noexcept { return float(c) * unorm16_scale; }
inline void colour_of(const PackedVertex& v, float out[3]) noexcept {
    for (int k = 0; k < 3; ++k) out[k] = from_unorm16(v.colour[k]);
}

// Eye-space position and normal, for per-pixel Phong shading.
struct EyeVertex {
    float px, py, pz, nx, ny, nz;
};

// The vertex stage's output for one draw, padded to whole batches; `eye`
// only for per-pixel shading.
// A user program's draw keeps its varyings (`varying_count` per vertex)
// and clip positions (for clipping) instead.
struct VertexArrays {
    detail::aligned_vector<PackedVertex> v;
    detail::aligned_vector<EyeVertex> eye;
    std::vector<float> varyings;
    std::vector<glm::vec4> clip;
    int varying_count = 0;
    void resize(std::size_t n, bool per_pixel = false, int program_varyings = -1) {
        v.resize(n);
        eye.resize(per_pixel ? n : 0);
        varying_count = program_varyings > 0 ? program_varyings : 0;
        varyings.resize(std::size_t(varying_count) * n);
        clip.resize(program_varyings >= 0 ? n : 0);
    }
    void clear() noexcept {
        v.clear();
        eye.clear();
        varyings.clear();
        clip.clear();
    }
    std::size_t size() const noexcept { return v.size(); }
};

// The widest lanes: vertex arrays padded to them suit every width's batches.
inline constexpr std::size_t max_lanes = 16;
inline std::size_t padded(std::size_t n) noexcept { return (n + max_lanes - 1) / max_lanes * max_lanes; }

// What the lighting equations need of one light, worked out once per draw
// (not per batch of vertices or pixels): its vectors normalised, its cone's
// cosine, the products of its intensities with the material's coefficients.
struct PreparedLight {
    bool directional = false, spot = false;
    glm::vec3 position{0.0f};   // eye space (point and spot lights)
    glm::vec3 direction{0.0f};  // towards the light, unit or 0 (directional lights)
    glm::vec3 axis{0.0f};       // the spot's direction, unit
    float cos_cutoff = -1.0f, spot_exponent = 0.0f;
    Attenuation attenuation;
    glm::vec3 ka{0.0f}, kd{0.0f}, ks{0.0f};  // coefficient(material, light) of each term
};

inline std::vector<PreparedLight> prepare_lights(const Material& m, const std::vector<Light>& lights) {
    std::vector<PreparedLight> out;
    for (const Light& light : lights) {
        PreparedLight t;
        t.directional = light.is_directional();
        t.spot = !t.directional && light.is_spot();
        t.position = glm::vec3(light.position);
        if (t.directional) t.direction = glm::length(t.position) > 0.0f ? glm::normalize(t.position) : glm::vec3(0.0f);
        if (t.spot) {
            t.axis = glm::normalize(light.spot_direction);
            t.cos_cutoff = std::cos(glm::radians(light.spot_cutoff));
            t.spot_exponent = light.spot_exponent;
        }
        t.attenuation = light.attenuation;
        t.ka = coefficient(m.ambient, light.ambient);
        t.kd = coefficient(m.diffuse, light.diffuse);
        t.ks = coefficient(m.specular, light.specular);
        out.push_back(t);
    }
    return out;
}

// Everything the vertex batches of one draw share.
struct VertexUniforms {
    glm::mat4 mvp, model_view;
    glm::mat3 normal;
    Viewport viewport;
    ClipVolume volume;
    bool lighting = true;
    bool per_pixel = false;  // lighting per fragment (Shading::phong): the vertex stage keeps eye-space attributes
    LightingModel model = LightingModel::opengl;
    Material material;
    glm::vec3 global_ambient{0.2f};
    std::vector<Light> lights;                   // eye space
    std::vector<PreparedLight> lights_prepared;  // prepare_lights(material, lights): what illuminate reads
    // Pipeline's diffuse texture (null: none), its sampler and alpha cutoff:
    // read by the built-in lighting's programs only.
    const Texture* texture = nullptr;
    Sampler sampler{};
    float alpha_cutoff = 0.0f;
};

}  // namespace scanrast::fast

namespace scanrast::detail {
// The uniforms of the built-in lighting's programs (programs/gouraud.hpp
// and phong.hpp): a draw's vertex uniforms, and whether its mesh has
// colours (drawn unlit, else the material's diffuse colour).
// `texcoord_varying`: the first of the program's two texture-coordinate
// varyings, flat (constant 0, nothing to interpolate) in a draw without a
// texture.
struct GouraudUniforms {
    static constexpr int texcoord_varying = 3;
    const fast::VertexUniforms* lit = nullptr;
    bool mesh_colours = false;
};
struct PhongUniforms : GouraudUniforms {
    static constexpr int texcoord_varying = 6;
};

// The flat mask of the texture-coordinate varyings of a built-in lighting
// program (Phong's where the draw is lit per pixel) in a draw without a texture.
inline std::uint32_t unused_texcoords(const fast::VertexUniforms& v) noexcept {
    if (v.texture != nullptr) return 0;
    return 3u << (v.per_pixel ? PhongUniforms::texcoord_varying : GouraudUniforms::texcoord_varying);
}
}  // namespace scanrast::detail
#endif  // SCANRAST_CXX20
