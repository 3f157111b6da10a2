// Micro benchmarks of user programs (program.hpp) on the fast path, one
// thread: the fill rate of the smallest program (a constant colour) over the
// fill scene's 16 full-HD layers (depth LESS, every layer passing), to set
// against the fill limit of bench/LIMITS.md (0.23 ns per pixel-layer), and
// the same layers through the built-in lighting (its own rasterizer) and
// through its Gouraud program with alpha blending (the blend scene).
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

}  // namespace
