#pragma once
// The state of a draw: which path runs it (Options::path), the fixed-function
// state every stage reads (Options), the lit mesh's matrices, lights and
// material (Pipeline), and what happened to the triangles (Stats). Read once
// per draw; both paths take the same state and give the same Stats.

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "detail/config.hpp"
#if SCANRAST_CXX20
#include "blend.hpp"
#include "detail/numeric.hpp"
#include "error.hpp"
#include "framebuffer.hpp"
#include "light.hpp"
#include "lighting.hpp"
#include "material.hpp"
#include "raster.hpp"
#include "setup.hpp"
#include "texture.hpp"

namespace scanrast {

// Which implementation of the stages draws: the readable scalar reference
// (one triangle, one pixel at a time) or the fast path (SIMD lanes and
// threads, fast/) with the same coverage. The fast path draws into owned
// RGBA8 framebuffers (flat, Gouraud or per-pixel Phong shading), without
// blending or a colour mask, and refuses the rest (require_fast_path);
// owned float framebuffers are drawn by the reference whatever is asked.
enum class Path { reference, fast };

struct Options {
    Path path = Path::fast;
    int threads = 1;  // fast path: threads in all; 0 = one per hardware thread
    CullMode cull = CullMode::back;
    FrontFace front_face = FrontFace::ccw;
    bool depth_test = true;
    DepthFunc depth_func = DepthFunc::less;
    bool depth_write = true;
    Shading shading = Shading::gouraud;  // flat takes the last vertex's colour (GL's provoking vertex)
    Interpolation interpolation = Interpolation::perspective;
    std::optional<Viewport> viewport;   // default: the whole framebuffer
    BlendMode blend = BlendMode::none;  // blend.hpp says what each mode computes on each format
    ColourMask colour_mask{};           // the channels written (all by default)

    RasterState raster_state() const noexcept {
        return {depth_test, depth_func, depth_write, shading, interpolation, blend, colour_mask};
    }
};

// What one draw did. triangles_in = dropped_non_finite + outside + culled +
// degenerate + rasterized; `clipped` counts those that needed clipping.
struct Stats {
    std::uint64_t triangles_in = 0;
    std::uint64_t dropped_non_finite = 0;  // a NaN or infinite clip-space coordinate
    std::uint64_t outside = 0;             // wholly outside the view volume (behind the eye, ...)
    std::uint64_t clipped = 0;
    std::uint64_t culled = 0;      // facing
    std::uint64_t degenerate = 0;  // zero area after snapping
    std::uint64_t rasterized = 0;
    std::uint64_t fragments_shaded = 0;  // covered pixels
    std::uint64_t fragments_passed = 0;  // of those, passing the depth test

    bool operator==(const Stats&) const = default;

    Stats& operator+=(const Stats& o) noexcept {
        triangles_in += o.triangles_in;
        dropped_non_finite += o.dropped_non_finite;
        outside += o.outside;
        clipped += o.clipped;
        culled += o.culled;
        degenerate += o.degenerate;
        rasterized += o.rasterized;
        fragments_shaded += o.fragments_shaded;
        fragments_passed += o.fragments_passed;
        return *this;
    }
};

// Counts a triangle that reached setup (a clipped one by its polygon's status) as rasterized, culled or degenerate.
inline void count_setup(Stats& stats, SetupStatus s) noexcept {
    ++(s == SetupStatus::visible ? stats.rasterized : s == SetupStatus::culled ? stats.culled : stats.degenerate);
}

// The state of a draw of a lit mesh. Lights are given in world space (as
// OpenGL takes them with the view matrix loaded) and moved to eye space once.
struct Pipeline {
    glm::mat4 model{1.0f};
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    std::vector<Light> lights;
    Material material{};
    LightingModel lighting_model = LightingModel::opengl;
    glm::vec3 global_ambient{0.2f, 0.2f, 0.2f};
    bool lighting = true;  // off: the mesh's vertex colours, or the material's diffuse colour
    // An optional diffuse texture, applied as GL_MODULATE: the lit (or unlit)
    // colour times the texel, all four channels, at the mesh's texture
    // coordinates (required with it) through `sampler`. Not owned: it must
    // stay alive until the draw is done (Renderer: until flush()).
    const Texture* texture = nullptr;
    Sampler sampler{};
    // Fragments whose final alpha is below this are discarded (GL's alpha
    // test with GL_GEQUAL; glTF's alphaMode MASK): 0, the default, keeps all.
    float alpha_cutoff = 0.0f;
    Options options{};

    // Whether the draw needs the built-in lighting's programs on every path
    // (the texture and the alpha test are drawn by them only).
    bool needs_program() const noexcept { return texture != nullptr || alpha_cutoff > 0.0f; }
};

namespace detail {

inline Viewport viewport_of(const Options& o, int width, int height) {
    const Viewport v = o.viewport.value_or(Viewport{0, 0, width, height});
    validate(v);
    return v;
}

inline PixelRect scissor_of(const Viewport& v, int width, int height) noexcept {
    return intersect({v.x, v.y, v.x + v.width, v.y + v.height}, {0, 0, width, height});
}

// What the fast path does not draw yet, refused by name rather than drawn
// without it: a blend mode other than none, a colour mask other than all
// channels. Throws scanrast::error saying to use Path::reference.
inline void require_fast_path(const Options& o) {
    if (o.blend != BlendMode::none)
        throw error("Options::blend is BlendMode::" + blend_name(o.blend) +
                    ", which Path::fast does not draw yet; set Options::path to Path::reference");
    if (!o.colour_mask.all())
        throw error(
            "Options::colour_mask leaves channels out, which Path::fast does not draw yet; set Options::path "
            "to Path::reference");
}

}  // namespace detail

// Throws scanrast::error for anything in the pipeline state that cannot be drawn.
inline void validate(const Pipeline& p) {
    detail::require_finite(p.model, "model matrix");
    detail::require_finite(p.view, "view matrix");
    detail::require_finite(p.projection, "projection matrix");
    if (!detail::all_finite(p.global_ambient)) throw error("global ambient is not finite");
    validate(p.material);
    if (!std::isfinite(p.alpha_cutoff)) throw error("Pipeline::alpha_cutoff is not finite");
    if (p.texture != nullptr) validate(p.sampler);
    for (std::size_t i = 0; i < p.lights.size(); ++i) validate(p.lights[i], "light " + std::to_string(i));
}

// The lights of a pipeline in eye space.
inline std::vector<Light> eye_space_lights(const Pipeline& p) {
    std::vector<Light> eye;
    eye.reserve(p.lights.size());
    for (const Light& l : p.lights) eye.push_back(to_eye_space(l, p.view));
    return eye;
}

}  // namespace scanrast
#endif  // SCANRAST_CXX20
