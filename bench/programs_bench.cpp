// Micro benchmarks of user programs (program.hpp) on the fast path, one
// thread: the fill rate of the smallest program (a constant colour) over the
// fill scene's 16 full-HD layers (depth LESS, every layer passing), to set
// against the fill limit of bench/LIMITS.md (0.23 ns per pixel-layer), and
// the same layers through the built-in lighting (its own rasterizer) and
// through its Gouraud program with alpha blending (the blend scene); and
// texture sampling rates: bilinear and trilinear samples per second on one
// core, over a full-HD quad through the built-in (unlit) Gouraud program,
// against the same program with no texture.
#include <benchmark/benchmark.h>

#include <array>

#include <scanrast/scanrast.hpp>

struct ConstantUniforms {
    glm::mat4 mvp{1.0f};
    glm::vec4 colour{0.8f, 0.5f, 0.2f, 1.0f};
};
#define SCANRAST_PROGRAM Constant
#define SCANRAST_PROGRAM_FILE "constant.hpp"  // bench/programs/, on the include path
#include <scanrast/program_passes.hpp>

namespace {

constexpr double pixel_layers = 1920.0 * 1080.0 * 16.0;

void set_counters(benchmark::State& state) {
    state.counters["per_pixel_layer"] = benchmark::Counter(double(state.iterations()) * pixel_layers,
                                                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The constant-colour program over the fill scene's layers.
void constant_program_fill(benchmark::State& state) {
    const scanrast::Scene s = scanrast::make_scene("fill");
    ConstantUniforms u;
    u.mvp = scanrast::Scene::projection(s.width, s.height) * s.view();
    scanrast::Framebuffer fb(s.width, s.height);
    scanrast::Renderer r(1);
    scanrast::Options o;
    for (auto _ : state) {
        r.clear({0, 0, 0, 1});
        r.draw(s.meshes[0], u, o);
        benchmark::DoNotOptimize(r.flush(fb));
    }
    set_counters(state);
}
BENCHMARK(constant_program_fill)->Unit(benchmark::kMillisecond);

// The fill scene (built-in Gouraud lighting, its own span loop) and the blend
// scene (the same lighting through the Gouraud program, alpha blended).
void scene_fill(benchmark::State& state) {
    const scanrast::Scene s = scanrast::make_scene(state.range(0) ? "blend" : "fill");
    scanrast::Framebuffer fb(s.width, s.height);
    scanrast::Renderer r(1);
    for (auto _ : state) benchmark::DoNotOptimize(scanrast::render(s, fb, r));
    set_counters(state);
}
BENCHMARK(scene_fill)->Arg(0)->Arg(1)->ArgName("blend")->Unit(benchmark::kMillisecond);

// A full-HD quad facing the viewer, textured at 1.5 texels per pixel each
// way (lambda = log2 1.5: trilinear blends levels 0 and 1) from the
// textured scene's 1024 x 1024 texture, unlit (colour = texel). Arg 0: no
// texture (the program alone), 1: bilinear (GL_LINEAR), 2: trilinear
// (GL_LINEAR_MIPMAP_LINEAR). items_per_second: samples (pixels) per second.
void sample_rate(benchmark::State& state) {
    const scanrast::Scene textured = scanrast::make_scene("textured");
    const scanrast::Texture& tex = textured.textures[0];
    const int w = 1920, h = 1080;
    scanrast::Mesh m = scanrast::quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    const float su = 1.5f * float(w) / float(tex.width()), sv = 1.5f * float(h) / float(tex.height());
    m.texcoords = {{0, 0}, {su, 0}, {su, sv}, {0, sv}};
    scanrast::Pipeline p;
    p.lighting = false;
    p.material.diffuse = glm::vec3(1.0f);
    p.options.cull = scanrast::CullMode::none;
    p.options.depth_test = false;
    p.alpha_cutoff = 1e-6f;  // keeps the program's path without a texture too
    if (state.range(0) > 0) {
        p.texture = &tex;
        p.sampler.mag_filter = scanrast::Filter::linear;
        p.sampler.min_filter =
            state.range(0) == 1 ? scanrast::Filter::linear : scanrast::Filter::linear_mipmap_linear;
    }
    scanrast::Framebuffer fb(w, h);
    scanrast::Renderer r(1);
    for (auto _ : state) {
        r.draw(m, p);
        benchmark::DoNotOptimize(r.flush(fb));
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * w * h);
}
BENCHMARK(sample_rate)->Arg(0)->Arg(1)->Arg(2)->ArgName("filter")->Unit(benchmark::kMillisecond);

}  // namespace
