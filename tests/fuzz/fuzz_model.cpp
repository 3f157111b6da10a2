// Fuzz target: model files through the loader (scanrast/io/model.hpp) and
// into draw(), on both paths.
//
// The first byte chooses the format: even, OBJ text (the rest up to a NUL
// byte; after it, the text of its MTL file); odd, GLB bytes (the rest),
// loaded from memory (no file is read: external URIs are refused).
//
// Checks: a load either throws scanrast::error or gives a model whose every
// mesh validate() accepts (indices in range, one normal per position, ...)
// and whose draws name meshes that exist; drawing it throws nothing, and
// both paths classify every triangle alike.

#include "fuzz_common.hpp"

#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include <scanrast/io/model.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::span<const unsigned char> rest(data + 1, size - 1);
    scanrast::Model model;
    // No mip chains: a fuzzed image can be large, and the loader's part is what is under test.
    const scanrast::ModelOptions options{.mipmaps = false};
    try {
        if (data[0] % 2 == 0) {
            const std::string text(reinterpret_cast<const char*>(rest.data()), rest.size());
            const std::size_t nul = text.find('\0');
            model = scanrast::load_obj_from_string(text.substr(0, nul),
                                                   nul == std::string::npos ? std::string() : text.substr(nul + 1),
                                                   "fuzz.obj", options);
        } else {
            model = scanrast::load_glb_from_memory(rest, "fuzz.glb", options);
        }
    } catch (const scanrast::error&) {
        return 0;
    }
    for (const scanrast::ModelMesh& m : model.meshes) {
        try {
            scanrast::validate(m.mesh);
        } catch (const scanrast::error& e) {
            fuzz::fail("a loaded mesh is not valid", e.what());
        }
        fuzz::check(m.material >= -1 && m.material < int(model.materials.size()), "material index out of range");
    }
    for (const scanrast::ModelMaterial& m : model.materials)
        fuzz::check(m.texture >= -1 && m.texture < int(model.textures.size()), "texture index out of range");
    for (const scanrast::ModelDraw& d : model.draws) fuzz::check(d.mesh < model.meshes.size(), "draw of no mesh");

    scanrast::Pipeline p;
    const scanrast::BoundingSphere s = scanrast::bounding_sphere(model);
    const float r = std::isfinite(s.radius) && s.radius > 1e-3f && s.radius < 1e30f ? s.radius : 1.0f;
    const glm::vec3 c = scanrast::detail::all_finite(s.centre) ? s.centre : glm::vec3(0.0f);
    p.view = glm::lookAt(c + glm::vec3(0.0f, 0.0f, 3.0f * r), c, glm::vec3(0.0f, 1.0f, 0.0f));
    p.projection = glm::perspective(glm::radians(45.0f), 1.5f, 0.5f * r, 5.0f * r);
    p.lights = {scanrast::directional_light({0.3f, 0.5f, 1.0f}, glm::vec3(1.0f))};
    if (!scanrast::detail::all_finite(p.view) || !scanrast::detail::all_finite(p.projection)) return 0;
    scanrast::Stats stats[2];
    for (int path = 0; path < 2; ++path) {
        scanrast::Framebuffer fb(24, 16);
        fb.clear({0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
        p.options.path = path == 0 ? scanrast::Path::reference : scanrast::Path::fast;
        try {
            stats[path] = scanrast::draw(fb, model, p);
        } catch (const scanrast::error& e) {
            fuzz::fail("drawing a loaded model threw", e.what());
        }
        for (const float d : fb.depth_values()) fuzz::check(d >= 0.0f && d <= 1.0f, "depth outside [0, 1]");
    }
    fuzz::check(stats[0].triangles_in == model.triangle_count(), "not every triangle drawn");
    fuzz::check(stats[0].triangles_in == stats[1].triangles_in && stats[0].rasterized == stats[1].rasterized &&
                    stats[0].culled == stats[1].culled,
                "the paths classify triangles differently");
    return 0;
}
