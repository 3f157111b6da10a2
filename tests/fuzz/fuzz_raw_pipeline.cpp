// Fuzz target: raw float bits (NaN, infinities, subnormals, 1e38, -0) as
// clip-space triangles through the whole pipeline, on the reference
// (draw_triangles) and on the fast path (draw() of a mesh, see ClipMesh).
//
// Checks: no crash, no out-of-bounds access (AddressSanitizer), no undefined
// behaviour (UndefinedBehaviorSanitizer); every fragment inside the
// viewport; pixels outside it untouched; every depth in [0, 1]; the Stats
// partition; both paths classify every triangle alike and, drawn without
// depth test in flat colours unique to each triangle, leave the same image
// (so each pixel is covered by the same triangles).

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Input in(data, size);
    const fuzz::Target target = fuzz::read_target(in);
    scanrast::Options o = fuzz::read_options(in);
    o.viewport = target.viewport;
    const std::uint8_t mode = in.byte();
    const bool ownership = (mode & 1u) != 0;  // flat, no depth test: the last triangle over a pixel shows
    o.depth_test = !ownership && (mode & 2u) != 0;
    o.shading = ownership || (mode & 4u) ? scanrast::Shading::flat : scanrast::Shading::gouraud;
    o.path = scanrast::Path::reference;  // the reference's custom shader below; draw_fast picks the fast path itself

    std::vector<scanrast::ClipVertex> tris;
    while (in.left() >= 48 && tris.size() < 3 * 8) {
        const std::size_t t = tris.size() / 3;
        for (int k = 0; k < 3; ++k) {
            scanrast::ClipVertex v;
            for (int c = 0; c < 4; ++c) v.position[c] = in.raw();
            // Unique per triangle (its provoking vertex, the last, decides under flat shading).
            v.colour = glm::vec4(float(t + 1) / 255.0f, float(k * 60) / 255.0f, float(200 - t) / 255.0f, 1.0f);
            tris.push_back(v);
        }
    }
    if (tris.empty()) return 0;
    const std::uint64_t n = tris.size() / 3;

    scanrast::Framebuffer ref = target.make();
    std::vector<int> count(std::size_t(target.width) * std::size_t(target.height), 0);
    const scanrast::Stats rs = scanrast::draw_triangles(ref, std::span<const scanrast::ClipVertex>(tris), o,
                                                        fuzz::CheckingShader{&target, &count});
    fuzz::check_drawn(rs, n, target, ref, "reference");

    scanrast::Framebuffer fast = target.make();
    const scanrast::Stats fs = fuzz::draw_fast(fast, tris, o);
    fuzz::check_drawn(fs, n, target, fast, "fast path");

    // The depth test may decide differently within the depth tolerance (1e-6).
    fuzz::check_same_stats(rs, fs, !o.depth_test);
    if (ownership) {
        for (int y = 0; y < target.height; ++y)
            for (int x = 0; x < target.width; ++x) {
                const scanrast::Rgba8 a = ref.colour(x, y), b = fast.colour(x, y);
                fuzz::check(a == b, "the paths cover a pixel differently",
                            "(" + std::to_string(x) + ", " + std::to_string(y) + "): reference r " +
                                std::to_string(a.r) + ", fast r " + std::to_string(b.r));
            }
    }
    return 0;
}
