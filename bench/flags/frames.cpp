// A consumer's program, built by bench/flags-compare with default flags and
// with -march=native: the five standard scenes and a 640 x 480 per-pixel
// Phong sphere, one thread, median frame time of each.
//
//   frames [FRAMES]   one line per case: case=NAME median_ms=T simd=NAME
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <scanrast/scanrast.hpp>

namespace {

template <class Frame> double median_ms(int frames, Frame&& frame) {
    for (int f = 0; f < 3; ++f) frame();
    std::vector<double> ms;
    for (int f = 0; f < frames; ++f) {
        const auto t0 = std::chrono::steady_clock::now();
        frame();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
    scanrast::Renderer renderer(1);
    for (const char* name : {"sphere", "sphere-8lights", "dense", "fill", "field"}) {
        const scanrast::Scene s = scanrast::make_scene(name);
        scanrast::Framebuffer fb(s.width, s.height);
        const double ms = median_ms(frames, [&] { scanrast::render(s, fb, renderer); });
        std::printf("case=%s median_ms=%.3f simd=%s\n", name, ms, renderer.simd_name());
    }
    // The README's example frame, lit per pixel.
    scanrast::Framebuffer fb(640, 480);
    const scanrast::Mesh sphere = scanrast::uv_sphere(64, 128);
    scanrast::Pipeline p;
    p.view = glm::lookAt(glm::vec3(0, 0, 3), glm::vec3(0), glm::vec3(0, 1, 0));
    p.projection = glm::perspective(glm::radians(45.0f), 640.0f / 480.0f, 0.1f, 100.0f);
    p.lights = {scanrast::point_light({2, 3, 4}, glm::vec3(1))};
    p.material = scanrast::materials::brass;
    p.lighting_model = scanrast::LightingModel::phong;
    p.options.shading = scanrast::Shading::phong;
    const double ms = median_ms(frames, [&] {
        renderer.clear({0, 0, 0, 1});
        renderer.draw(sphere, p);
        renderer.flush(fb);
    });
    std::printf("case=phong-640x480 median_ms=%.3f simd=%s\n", ms, renderer.simd_name());
    return 0;
}
