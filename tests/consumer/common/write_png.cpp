// A consumer of scanrast::io, built with the consumer's default flags: draws
// a sphere, writes it as a PNG and reads it back, loads an OBJ triangle. Exits 0 when the file holds
// the framebuffer's pixels and the fast path ran the widest SIMD variant the
// CPU has (no -m flags needed for it), for the built-in lighting and for the
// consumer's own program (tint_program.hpp), which must cover the pixels the
// reference covers.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <scanrast/io/image.hpp>
#include <scanrast/io/model.hpp>
#include <scanrast/scanrast.hpp>

struct TintUniforms {
    glm::mat4 mvp;
    float cut;  // window rows below this are discarded
};
#define SCANRAST_PROGRAM Tint
#define SCANRAST_PROGRAM_FILE "tint_program.hpp"
#include <scanrast/program_passes.hpp>

int main(int argc, char** argv) {
    const std::string path = argc > 1 ? argv[1] : "consumer.png";
    scanrast::Framebuffer fb(16, 12);
    fb.clear({0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
    scanrast::Pipeline p;
    p.view = glm::lookAt(glm::vec3(0, 0, 3), glm::vec3(0), glm::vec3(0, 1, 0));
    p.projection = glm::perspective(glm::radians(45.0f), 16.0f / 12.0f, 0.1f, 100.0f);
    p.lights = {scanrast::point_light({2, 3, 4}, glm::vec3(1))};
    scanrast::draw(fb, scanrast::uv_sphere(8, 16), p);
    scanrast::write_image(path, fb);

    const scanrast::Framebuffer back = scanrast::read_image_rgba8(path);
    if (back.width() != fb.width() || back.height() != fb.height()) {
        std::fprintf(stderr, "%s: read back %d x %d\n", path.c_str(), back.width(), back.height());
        return 1;
    }
    int lit = 0;
    for (int y = 0; y < fb.height(); ++y)
        for (int x = 0; x < fb.width(); ++x) {
            const scanrast::Rgba8 a = fb.colour(x, y), b = back.colour(x, y);
            if (a.r != b.r || a.g != b.g || a.b != b.b || a.a != b.a) {
                std::fprintf(stderr, "%s: pixel (%d, %d) differs\n", path.c_str(), x, y);
                return 1;
            }
            lit += (a.r | a.g | a.b) != 0;
        }
    if (lit == 0) {
        std::fprintf(stderr, "the sphere covered no pixel\n");
        return 1;
    }
    // The model loader: scanrast::io links tinyobjloader and tinygltf's libraries for the consumer.
    const scanrast::Model obj = scanrast::load_obj_from_string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    if (obj.triangle_count() != 1) {
        std::fprintf(stderr, "the OBJ triangle loaded as %zu triangles\n", obj.triangle_count());
        return 1;
    }
    try {
        const unsigned char not_glb[] = {'n', 'o', 't', ' ', 'g', 'l', 'T', 'F'};
        (void)scanrast::load_glb_from_memory(not_glb);
        std::fprintf(stderr, "8 bytes of text loaded as GLB\n");
        return 1;
    } catch (const scanrast::error&) {
    }
    // The program on both paths: the same pixels covered, colours within 1/255.
    const TintUniforms tint{p.projection * p.view, 5.0f};
    scanrast::Framebuffer fast(16, 12), reference(16, 12);
    fast.clear({0, 0, 0, 0});
    reference.clear({0, 0, 0, 0});
    scanrast::Options o;
    scanrast::draw(fast, scanrast::uv_sphere(8, 16), tint, o);
    o.path = scanrast::Path::reference;
    scanrast::draw(reference, scanrast::uv_sphere(8, 16), tint, o);
    int shaded = 0;
    for (int y = 0; y < fb.height(); ++y)
        for (int x = 0; x < fb.width(); ++x) {
            const scanrast::Rgba8 a = fast.colour(x, y), b = reference.colour(x, y);
            if (a.a != b.a || std::abs(a.r - b.r) > 1 || std::abs(a.g - b.g) > 1 || std::abs(a.b - b.b) > 1) {
                std::fprintf(stderr, "program: pixel (%d, %d) differs between the paths\n", x, y);
                return 1;
            }
            if (y < 5 && a.a != 0) {
                std::fprintf(stderr, "program: pixel (%d, %d) was not discarded\n", x, y);
                return 1;
            }
            shaded += a.a != 0;
        }
    if (shaded == 0) {
        std::fprintf(stderr, "the program covered no pixel\n");
        return 1;
    }
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    const int widest = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                               __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
                               __builtin_cpu_supports("avx512cd")
                           ? 16
                       : __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? 8
                                                                                         : 4;
    if (!std::getenv("SCANRAST_SIMD_WIDTH") && scanrast::simd_width() != widest) {  // unless one was asked for
        std::fprintf(stderr, "the fast path ran %s (width %d), not the CPU's widest (%d)\n", scanrast::simd_name(),
                     scanrast::simd_width(), widest);
        return 1;
    }
#endif
    std::printf("%s: %d x %d, %d pixels lit, read back identical, SIMD %s\n", path.c_str(), back.width(), back.height(),
                lit, scanrast::simd_name());
    return 0;
}
