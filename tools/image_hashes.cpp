// Prints a hash of the colour and depth of each standard scene, smooth and
// flat, per-pixel Phong too, at 1 and 2 threads: a refactoring of either path
// must leave every line as it was ("images bit-identical").
//
//   image_hashes            one line per scene, shading and thread count
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <scanrast/scanrast.hpp>

namespace {

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 14695981039346656037ull) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

}  // namespace

int main() {
    const char* names[] = {"sphere", "sphere-8lights", "dense", "fill", "field"};
    const struct {
        const char* name;
        scanrast::Shading shading;
    } modes[] = {{"gouraud", scanrast::Shading::gouraud},
                 {"flat", scanrast::Shading::flat},
                 {"phong", scanrast::Shading::phong}};
    for (const char* name : names) {
        const scanrast::Scene s = scanrast::make_scene(name);
        scanrast::Framebuffer fb(s.width, s.height);
        for (const auto& m : modes)
            for (int threads : {1, 2}) {
                scanrast::Renderer r(threads);
                scanrast::Options o;
                o.shading = m.shading;
                o.threads = threads;
                scanrast::render(s, fb, r, scanrast::LightingModel::opengl, o);
                const auto c = fb.colour_pixels();
                const auto d = fb.depth_values();
                std::printf("%-15s %-8s threads=%d colour=%016llx depth=%016llx\n", name, m.name, threads,
                            static_cast<unsigned long long>(fnv1a(c.data(), c.size_bytes())),
                            static_cast<unsigned long long>(fnv1a(d.data(), d.size_bytes())));
            }
    }
}
