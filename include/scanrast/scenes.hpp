#pragma once
// The standard benchmark scenes (sphere, sphere-8lights, dense, fill, field,
// blend), built exactly as the benchmark scene definitions give them: camera
// glm::perspective(45 deg, W/H, 0.1, 100) and glm::lookAt(eye, origin, +y),
// lights in world space, global ambient 0.2, back faces culled, depth LESS,
// clear to (0, 0, 0, 1) and depth 1.

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <array>
#include <cmath>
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

namespace scanrast {

struct SceneDraw {
    std::size_t mesh = 0;
    Material material{};
    glm::mat4 model{1.0f};
};

struct Scene {
    std::string name;
    int width = 0, height = 0;  // the scene's standard framebuffer size
    glm::vec3 eye{0.0f, 0.0f, 3.0f};
    std::vector<Light> lights;  // world space
    std::vector<Mesh> meshes;
    std::vector<SceneDraw> draws;
    BlendMode blend = BlendMode::none;  // the scene's blending (`blend`: alpha), whatever the options say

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

inline constexpr std::array<std::string_view, 6> scene_names{"sphere", "sphere-8lights", "dense",
                                                             "fill",   "field",          "blend"};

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
    } else {
        throw error("unknown scene '" + std::string(name) + "' (sphere, sphere-8lights, dense, fill, field, blend)");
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
        total += draw(fb, s.meshes[d.mesh], p);
    }
    return total;
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
