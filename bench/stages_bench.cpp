// Micro benchmarks, one per stage: the vertex stage by light count and
// lighting model, triangle setup and span fill by triangle size, clear, and
// per-pixel Phong (fast path and reference).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <scanrast/scanrast.hpp>

namespace {

scanrast::Pipeline lit_pipeline(int lights, scanrast::LightingModel model) {
    scanrast::Pipeline p;
    p.view = glm::lookAt(glm::vec3(0, 0, 3), glm::vec3(0), glm::vec3(0, 1, 0));
    p.projection = glm::perspective(glm::radians(45.0f), 1.0f, 0.1f, 100.0f);
    for (int k = 0; k < lights; ++k)
        p.lights.push_back(scanrast::point_light({3 * std::cos(k * 0.8f), 1.5f, 3 * std::sin(k * 0.8f)},
                                                 glm::vec3(0.5f), {1, 0.05f, 0.01f}));
    p.material = scanrast::materials::polished_silver;
    p.lighting_model = model;
    return p;
}

// The fast vertex stage over the vertices of sphere(256, 512), per light count and model.
void vertex_stage(benchmark::State& state) {
    const scanrast::Mesh mesh = scanrast::uv_sphere(256, 512);
    const auto model = state.range(1) ? scanrast::LightingModel::phong : scanrast::LightingModel::opengl;
    const scanrast::Pipeline p = lit_pipeline(int(state.range(0)), model);
    scanrast::fast::FastDraw d;
    d.mesh = &mesh;
    d.vertex_count = mesh.positions.size();
    scanrast::fast::VertexUniforms& u = d.uniforms;
    const scanrast::VertexTransform t({p.model, p.view, p.projection});
    u.mvp = t.model_view_projection;
    u.model_view = t.model_view;
    u.normal = t.normal;
    u.viewport = {0, 0, 1024, 1024};
    u.volume = scanrast::clip_volume(0, 0, 1024, 1024);
    u.model = model;
    u.material = p.material;
    u.lights = scanrast::eye_space_lights(p);
    u.lights_prepared = scanrast::fast::prepare_lights(u.material, u.lights);
    d.vertices.resize(scanrast::fast::padded(mesh.positions.size()));
    // Through the pass the renderer would choose (scanrast::simd_width()).
    const scanrast::fast::Kernels& k = scanrast::fast::active_kernels();
    for (auto _ : state) {
        k.vertex_stage(d, 0, mesh.positions.size());
        benchmark::DoNotOptimize(d.vertices.v.data());
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.positions.size()));
}
BENCHMARK(vertex_stage)->ArgsProduct({{1, 2, 4, 8}, {0, 1}})->ArgNames({"lights", "phong"});

// A grid of unlit triangles of about `size` pixels each covering a 1024x1024
// frame, drawn by the fast path: setup and span fill by triangle size.
scanrast::Mesh triangle_grid(double pixels_per_triangle) {
    const int n = std::max(1, int(1024.0 / std::sqrt(2.0 * pixels_per_triangle)));
    scanrast::Mesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            m.positions.push_back({-1.0f + 2.0f * float(i) / float(n), -1.0f + 2.0f * float(j) / float(n), 0.0f});
            m.colours.push_back({float(i) / float(n), float(j) / float(n), 0.5f});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const auto a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n + 1), d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    return m;
}

void fill_by_triangle_size(benchmark::State& state) {
    const scanrast::Mesh mesh = triangle_grid(double(state.range(0)));
    scanrast::Pipeline p;
    p.lighting = false;
    scanrast::Framebuffer fb(1024, 1024);
    scanrast::Renderer r(1);
    for (auto _ : state) {
        r.clear({0, 0, 0, 1});
        r.draw(mesh, p);
        benchmark::DoNotOptimize(r.flush(fb));
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.triangle_count()));
    state.counters["pixels"] =
        benchmark::Counter(double(state.iterations()) * 1024.0 * 1024.0, benchmark::Counter::kIsRate);
}
BENCHMARK(fill_by_triangle_size)->RangeMultiplier(4)->Range(1, 4096)->ArgName("pixels_per_triangle");

void clear(benchmark::State& state) {
    scanrast::Framebuffer fb(1920, 1080);
    scanrast::Renderer r(1);
    for (auto _ : state) {
        r.clear({0, 0, 0, 1});
        benchmark::DoNotOptimize(r.flush(fb));
    }
    state.SetBytesProcessed(state.iterations() * 1920 * 1080 * 8);
}
BENCHMARK(clear);

// Per-pixel Phong, sphere(64, 128) at 256x256, on the fast path (0) and the reference (1).
void per_pixel_phong(benchmark::State& state) {
    const scanrast::Mesh mesh = scanrast::uv_sphere(64, 128);
    scanrast::Pipeline p = lit_pipeline(1, scanrast::LightingModel::phong);
    p.options.shading = scanrast::Shading::phong;
    p.options.path = state.range(0) ? scanrast::Path::reference : scanrast::Path::fast;
    scanrast::Framebuffer fb(256, 256);
    for (auto _ : state) {
        fb.clear({0, 0, 0, 1});
        benchmark::DoNotOptimize(scanrast::draw(fb, mesh, p));
    }
}
BENCHMARK(per_pixel_phong)->Arg(0)->Arg(1)->ArgName("reference");

}  // namespace
