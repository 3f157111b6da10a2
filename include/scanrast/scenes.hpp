#pragma once
// The standard benchmark scenes (sphere, sphere-8lights, dense, fill, field,
// textured, blend), built exactly as the benchmark scene definitions give them: camera
// glm::perspective(45 deg, W/H, 0.1, 100) and glm::lookAt(eye, origin, +y),
// lights in world space, global ambient 0.2, back faces culled, depth LESS,
// clear to (0, 0, 0, 1) and depth 1.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "framebuffer.hpp"
#include "light.hpp"
#include "material.hpp"
#include "mesh.hpp"
#include "pipeline.hpp"
#include "texture.hpp"

namespace scanrast {

struct SceneDraw {
    std::size_t mesh = 0;
    Material material{};
    glm::mat4 model{1.0f};
    int texture = -1;  // an index into Scene::textures, or -1: none
};

struct Scene {
    std::string name;
    int width = 0, height = 0;  // the scene's standard framebuffer size
    glm::vec3 eye{0.0f, 0.0f, 3.0f};
    std::vector<Light> lights;  // world space
    std::vector<Mesh> meshes;
    std::vector<SceneDraw> draws;
    BlendMode blend = BlendMode::none;  // the scene's blending (`blend`: alpha), whatever the options say
    std::vector<Texture> textures;      // with their mip chains (`textured`)
    Sampler sampler{};                  // how the scene's textures are sampled

    glm::mat4 view() const { return glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f)); }
    static glm::mat4 projection(int width, int height) {
        return glm::perspective(glm::radians(45.0f), float(width) / float(height), 0.1f, 100.0f);
    }
    // Triangles submitted per frame (degenerate pole triangles included).
    std::size_t triangle_count() const {
        std::size_t n = 0;
        for (const SceneDraw& d : draws) n += meshes[d.mesh].triangle_count();
        return n;
    }
};

inline constexpr std::array<std::string_view, 7> scene_names{"sphere", "sphere-8lights", "dense",   "fill",
                                                             "field",  "textured",       "blend"};

namespace detail {
// The fill scene's 16 quads, k = 15 (farthest) first, corners (+-8, +-5, -2 - 0.25 k).
inline Mesh fill_layers() {
    Mesh m;
    for (int k = 15; k >= 0; --k) {
        const float z = -2.0f - 0.25f * float(k);
        append(m, quad({-8, -5, z}, {8, -5, z}, {8, 5, z}, {-8, 5, z}));
    }
    return m;
}

// The textured scene's mesh: the 64 x 64-quad ground grid, then 8 x 8
// cubes, each vertex computed in double and stored as float.
inline Mesh textured_ground_and_cubes() {
    Mesh m;
    const auto vertex = [&m](glm::dvec3 p, glm::dvec3 n, glm::dvec2 uv) {
        m.positions.push_back(glm::vec3(p));
        m.normals.push_back(glm::vec3(n));
        m.texcoords.push_back(glm::vec2(uv));
    };
    for (int i = 0; i <= 64; ++i)
        for (int j = 0; j <= 64; ++j) {
            const double x = -50.0 + 100.0 * i / 64.0, z = -50.0 + 100.0 * j / 64.0;
            vertex({x, -0.5, z}, {0, 1, 0}, {x / 4.0, z / 4.0});  // the texture 25 times across
        }
    for (std::uint32_t i = 0; i < 64; ++i)
        for (std::uint32_t j = 0; j < 64; ++j) {
            const std::uint32_t a = 65 * i + j, b = a + 65;
            m.indices.insert(m.indices.end(), {a, a + 1, b + 1, a, b + 1, b});
        }
    struct Face {
        glm::dvec3 n, s, t;  // s x t = n
    };
    const Face faces[6] = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                           {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                           {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
    const glm::dvec2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
            const glm::dvec3 c(-3.5 + i, -0.1, -3.5 + j);
            for (const Face& f : faces) {
                const std::uint32_t q = std::uint32_t(m.positions.size());
                for (const glm::dvec2 uv : corners)
                    vertex(c + 0.4 * (f.n + (2.0 * uv.x - 1.0) * f.s + (2.0 * uv.y - 1.0) * f.t), f.n, uv);
                m.indices.insert(m.indices.end(), {q, q + 1, q + 2, q, q + 2, q + 3});
            }
        }
    return m;
}

// The textured scene's 1024 x 1024 texture: a checkerboard of 64-texel
// cells under a sawtooth of brightness, in integer arithmetic.
inline Texture textured_checker() {
    std::vector<Rgba8> t(1024u * 1024u);
    for (unsigned row = 0; row < 1024; ++row)
        for (unsigned col = 0; col < 1024; ++col) {
            const unsigned cell = ((col >> 6) ^ (row >> 6)) & 1u;
            const unsigned r0 = cell ? 60 : 240, g0 = cell ? 110 : 200, b0 = cell ? 190 : 120;
            const unsigned g = 64 + (col >> 3) + (row >> 4);
            t[row * 1024u + col] = {std::uint8_t((r0 * g + 127) / 255), std::uint8_t((g0 * g + 127) / 255),
                                    std::uint8_t((b0 * g + 127) / 255), 255};
        }
    return Texture(1024, 1024, t);  // the mip chain: two-step 2x2 boxes, as the scene defines it
}
}  // namespace detail

// Builds a standard scene by name; throws scanrast::error for an unknown one.
inline Scene make_scene(std::string_view name) {
    Scene s;
    s.name = std::string(name);
    const glm::vec3 white(1.0f);
    if (name == "sphere" || name == "dense") {
        s.width = s.height = 1024;
        s.lights.push_back(point_light({2, 3, 4}, white));
        s.meshes.push_back(name == "sphere" ? uv_sphere(64, 128) : uv_sphere(512, 1024));
        s.draws.push_back({0, materials::brass, glm::mat4(1.0f)});
    } else if (name == "sphere-8lights") {
        s.width = s.height = 1024;
        for (int k = 0; k < 8; ++k) {
            const double a = 2.0 * std::numbers::pi * k / 8.0;
            glm::vec3 c(float(k & 1), float((k >> 1) & 1), float((k >> 2) & 1));
            if (k == 0) c = glm::vec3(0.5f);  // black replaced by grey
            Light l = point_light({float(3.0 * std::cos(a)), 1.5f, float(3.0 * std::sin(a))}, c, {1.0f, 0.05f, 0.01f});
            l.ambient = glm::vec3(0.05f);
            s.lights.push_back(l);
        }
        s.meshes.push_back(uv_sphere(256, 512));
        s.draws.push_back({0, materials::polished_silver, glm::mat4(1.0f)});
    } else if (name == "fill" || name == "blend") {
        s.width = 1920;
        s.height = 1080;
        s.eye = {0, 0, 1};
        s.lights.push_back(directional_light({0, 0, 1}, white));
        s.meshes.push_back(detail::fill_layers());
        // blend: brass with diffuse alpha 0.25, every layer blended over the whole frame (back to front).
        Material m = materials::brass;
        if (name == "blend") {
            m.alpha = 0.25f;
            s.blend = BlendMode::alpha;
        }
        s.draws.push_back({0, m, glm::mat4(1.0f)});
    } else if (name == "field") {
        s.width = 1920;
        s.height = 1080;
        s.eye = {0, 6, 9};
        s.lights.push_back(directional_light({0.3f, 1.0f, 0.5f}, glm::vec3(0.6f)));
        for (float x : {-4.0f, 4.0f}) s.lights.push_back(point_light({x, 3, 0}, white, {1.0f, 0.1f, 0.02f}));
        s.lights.push_back(spot_light({0, 5, 0}, {0, -1, 0}, 30.0f, 8.0f, white));
        s.meshes.push_back(uv_sphere(48, 96, 0.4));
        const Material rows[3] = {materials::brass, materials::polished_silver, materials::black_plastic};
        for (int i = 0; i < 8; ++i)      // x = -3.5 + i, the outer loop
            for (int j = 0; j < 8; ++j)  // z = -3.5 + j
                s.draws.push_back(
                    {0, rows[(i + j) % 3],
                     glm::translate(glm::mat4(1.0f), glm::vec3(-3.5f + float(i), 0.0f, -3.5f + float(j)))});
    } else if (name == "textured") {
        s.width = 1920;
        s.height = 1080;
        s.eye = {0, 3, 9};
        s.lights.push_back(directional_light({0.3f, 1.0f, 0.5f}, white));
        s.meshes.push_back(detail::textured_ground_and_cubes());
        s.textures.push_back(detail::textured_checker());
        s.sampler.min_filter = Filter::linear_mipmap_linear;
        s.sampler.mag_filter = Filter::linear;
        Material m;
        m.ambient = glm::vec3(0.2f);
        m.diffuse = glm::vec3(0.8f);
        m.specular = glm::vec3(0.3f);
        m.shininess = 16.0f;
        s.draws.push_back({0, m, glm::mat4(1.0f), 0});
    } else {
        throw error("unknown scene '" + std::string(name) +
                    "' (sphere, sphere-8lights, dense, fill, field, textured, blend)");
    }
    return s;
}

// One frame of a scene into fb (any size: the projection follows fb's
// aspect): clear, then every draw. Options other than the defaults
// (back-face culling, depth LESS, perspective-correct Gouraud) may be given.
namespace detail {
inline Pipeline scene_pipeline(const Scene& s, int width, int height, LightingModel model, const Options& options) {
    Pipeline p;
    p.view = s.view();
    p.projection = Scene::projection(width, height);
    p.lights = s.lights;
    p.lighting_model = model;
    p.options = options;
    p.sampler = s.sampler;
    if (s.blend != BlendMode::none) p.options.blend = s.blend;
    return p;
}
}  // namespace detail

// One frame of a scene on the fast path, with a renderer kept across
// frames (its threads and memory are reused). options.threads must be
// renderer.threads() and options.path Path::fast, or Renderer::draw throws.
inline Stats render(const Scene& s, Framebuffer& fb, Renderer& renderer, LightingModel model = LightingModel::opengl,
                    const Options& options = {}) {
    Pipeline p = detail::scene_pipeline(s, fb.width(), fb.height(), model, options);
    renderer.clear({0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
    for (const SceneDraw& d : s.draws) {
        p.model = d.model;
        p.material = d.material;
        p.texture = d.texture >= 0 ? &s.textures[std::size_t(d.texture)] : nullptr;
        renderer.draw(s.meshes[d.mesh], p);
    }
    return renderer.flush(fb);
}

template <class Colour>
Stats render(const Scene& s, BasicFramebuffer<Colour>& fb, LightingModel model = LightingModel::opengl,
             const Options& options = {}) {
    if constexpr (std::is_same_v<Colour, Rgba8>)
        if (options.path == Path::fast) {
            Renderer r(options.threads);
            return render(s, fb, r, model, options);
        }
    fb.clear({0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
    Pipeline p = detail::scene_pipeline(s, fb.width(), fb.height(), model, options);
    Stats total;
    for (const SceneDraw& d : s.draws) {
        p.model = d.model;
        p.material = d.material;
        p.texture = d.texture >= 0 ? &s.textures[std::size_t(d.texture)] : nullptr;
        total += draw(fb, s.meshes[d.mesh], p);
    }
    return total;
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
