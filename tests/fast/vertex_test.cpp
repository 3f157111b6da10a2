// The fast path's vertex stage (fast/pass/vertex.hpp), at every SIMD width
// this CPU runs, against the reference's (vertex.hpp, clip.hpp, setup.hpp),
// vertex by vertex: outcodes, snapped
// window positions and 1 / w bit-identical, depth within an ulp, colour
// within the error of simd::pow and the unorm16 rounding.

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <scanrast/scanrast.hpp>

namespace {

namespace fast = scanrast::fast;

// The uniforms Renderer::draw makes of a pipeline.
fast::VertexUniforms uniforms_of(const scanrast::Pipeline& p, const scanrast::Viewport& vp) {
    fast::VertexUniforms u;
    const scanrast::VertexTransform t({p.model, p.view, p.projection});
    u.mvp = t.model_view_projection;
    u.model_view = t.model_view;
    u.normal = t.normal;
    u.viewport = vp;
    u.volume = scanrast::clip_volume(vp.x, vp.y, vp.width, vp.height);
    u.lighting = p.lighting;
    u.per_pixel = p.lighting && p.options.shading == scanrast::Shading::phong;
    u.model = p.lighting_model;
    u.material = p.material;
    u.global_ambient = p.global_ambient;
    u.lights = scanrast::eye_space_lights(p);
    u.lights_prepared = fast::prepare_lights(u.material, u.lights);
    return u;
}

// Vertices [begin, end) of `mesh` through the vertex stage of pass `k`, into `out`.
std::uint32_t vertex_stage(const fast::Kernels& k, const scanrast::Mesh& mesh, const fast::VertexUniforms& u,
                           std::size_t begin, std::size_t end, fast::VertexArrays& out) {
    fast::FastDraw d;
    d.mesh = &mesh;
    d.vertex_count = mesh.positions.size();
    d.uniforms = u;
    d.vertices = std::move(out);
    const std::uint32_t code = k.vertex_stage(d, begin, end);
    out = std::move(d.vertices);
    return code;
}

// A mesh whose vertices reach every case of the vertex stage: inside the view,
// beyond each plane, behind the eye, on the eye plane (w = 0), NaN and
// infinite, and normals of every length including zero.
scanrast::Mesh random_mesh(std::uint32_t seed, std::size_t n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> inside(-1.5f, 1.5f), far(-40.0f, 40.0f), unit(-1.0f, 1.0f);
    scanrast::Mesh m;
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
        glm::vec3 p{inside(rng), inside(rng), inside(rng)};
        switch (rng() % 16) {
            case 0: p = {far(rng), far(rng), far(rng)}; break;
            case 1: p.z = 3.0f; break;                          // on the eye plane: w = 0
            case 2: p.z = 3.0f + std::abs(inside(rng)); break;  // behind the eye
            case 3: p[rng() % 3] = nan; break;
            case 4: p[rng() % 3] = (rng() & 1) ? inf : -inf; break;
            case 5: p.z = 3.0f - 0.1f + 1e-6f * unit(rng); break;  // at the near plane
            default: break;
        }
        glm::vec3 nrm{unit(rng), unit(rng), unit(rng)};
        if (rng() % 10 == 0) nrm = glm::vec3(0.0f);
        m.positions.push_back(p);
        m.normals.push_back(nrm * (0.1f + 3.0f * std::abs(unit(rng))));
    }
    return m;
}

void check_vertex_stage(const fast::Kernels& k, const scanrast::Mesh& mesh, const scanrast::Pipeline& p,
                        const scanrast::Viewport& vp, std::uint32_t seed) {
    const fast::VertexUniforms u = uniforms_of(p, vp);
    fast::VertexArrays out;
    out.resize(fast::padded(mesh.positions.size()), u.per_pixel);
    const std::uint32_t seen = vertex_stage(k, mesh, u, 0, mesh.positions.size(), out);

    const std::vector<scanrast::Light> lights = scanrast::eye_space_lights(p);
    const scanrast::VertexShading shading{p.lighting, &p.material, {lights, p.global_ambient, p.lighting_model}};
    std::vector<scanrast::ClipVertex> ref;
    scanrast::vertex_stage(mesh, {p.model, p.view, p.projection}, shading, ref);
    REQUIRE(ref.size() == mesh.positions.size());

    std::uint32_t any = 0;
    int snapped = 0, mismatches = 0;
    for (std::size_t i = 0; i < ref.size() && mismatches < 5; ++i) {
        const fast::PackedVertex& v = out.v[i];
        const scanrast::ClipVertex& r = ref[i];
        const std::uint32_t code = scanrast::outcode(u.volume, r.position);
        any |= code;
        INFO("seed ", seed, ", vertex ", i, ": clip (", r.position.x, ", ", r.position.y, ", ", r.position.z, ", ",
             r.position.w, ")");
        const bool same_code = v.code == code;
        CHECK(same_code);
        mismatches += !same_code;
        if ((code & (scanrast::clip_planes_mask | scanrast::outcode_non_finite)) == 0) {
            ++snapped;
            const scanrast::NdcVertex n = scanrast::perspective_divide(r.position);
            CHECK(v.x == scanrast::snap_to_fixed(n.ndc.x, vp.x, vp.width));
            CHECK(v.y == scanrast::snap_to_fixed(n.ndc.y, vp.y, vp.height));
            CHECK(v.inv_w == n.inv_w);
            // fused or not: the two may differ in the last place.
            CHECK(std::abs(v.z - scanrast::window_depth(n.ndc.z)) <= 2.0f * std::numeric_limits<float>::epsilon());
        }
        // Colour where it is used: a vertex with a NaN or infinite position is
        // dropped with its triangle, and per-pixel lighting ignores it.
        float rgb[3];
        fast::colour_of(v, rgb);
        const bool coloured = !u.per_pixel && (code & scanrast::outcode_non_finite) == 0;
        for (int k = 0; k < 3 && coloured; ++k) {
            const float want = std::clamp(std::isnan(r.colour[k]) ? 0.0f : r.colour[k], 0.0f, 1.0f);
            CHECK(std::abs(rgb[k] - want) <= 2e-4f);
        }
        if (u.per_pixel && (code & scanrast::outcode_non_finite) == 0) {
            const fast::EyeVertex& e = out.eye[i];
            const glm::vec3 ep{e.px, e.py, e.pz}, en{e.nx, e.ny, e.nz};
            if (scanrast::detail::all_finite(r.eye_position))
                CHECK(glm::length(ep - r.eye_position) <= 1e-5f * (1.0f + glm::length(r.eye_position)));
            if (scanrast::detail::all_finite(r.eye_normal)) CHECK(glm::length(en - r.eye_normal) <= 1e-5f);
        }
    }
    CHECK(seen == any);  // the or of the outcodes, which binning uses to skip the outcode gathers
    CHECK(snapped > int(ref.size()) / 4);
}

scanrast::Pipeline pipeline(scanrast::LightingModel model, scanrast::Shading shading, bool lighting) {
    scanrast::Pipeline p;
    p.view = glm::lookAt(glm::vec3(0, 0, 3), glm::vec3(0), glm::vec3(0, 1, 0));
    p.projection = glm::perspective(glm::radians(45.0f), 4.0f / 3.0f, 0.1f, 100.0f);
    p.model = glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(1, 2, 0.5f));
    p.lights = {scanrast::point_light({2, 3, 4}, glm::vec3(1), {1.0f, 0.05f, 0.01f}),
                scanrast::directional_light({0.3f, 1.0f, 0.5f}, glm::vec3(0.6f)),
                scanrast::spot_light({0, 5, 0}, {0, -1, 0}, 30.0f, 8.0f, glm::vec3(1))};
    p.material = scanrast::materials::polished_silver;
    p.lighting_model = model;
    p.lighting = lighting;
    p.options.shading = shading;
    return p;
}

}  // namespace

TEST_CASE("fast vertex stage: outcodes, snapped positions, 1/w, depth and colour as the reference's") {
    using scanrast::LightingModel;
    using scanrast::Shading;
    for (const int width : scanrast::available_simd_widths()) {
        CAPTURE(width);
        const fast::Kernels& k = fast::kernels_for(width);
        std::uint32_t seed = 1000;
        for (const LightingModel model : {LightingModel::opengl, LightingModel::phong})
            for (const Shading shading : {Shading::gouraud, Shading::phong})
                for (const bool lighting : {true, false}) {
                    ++seed;
                    CAPTURE(seed);
                    // Not a multiple of any lane width, so the last batch is partial.
                    const scanrast::Mesh mesh = random_mesh(seed, 997);
                    check_vertex_stage(k, mesh, pipeline(model, shading, lighting), {0, 0, 640, 480}, seed);
                    check_vertex_stage(k, mesh, pipeline(model, shading, lighting), {-300, 17, 1500, 999}, seed);
                }
    }
}

TEST_CASE("fast vertex stage: a range of the mesh is written and nothing else") {
    const scanrast::Mesh mesh = random_mesh(7, 300);
    const scanrast::Pipeline p = pipeline(scanrast::LightingModel::opengl, scanrast::Shading::gouraud, true);
    const fast::VertexUniforms u = uniforms_of(p, {0, 0, 640, 480});
    for (const int width : scanrast::available_simd_widths()) {
        CAPTURE(width);
        const fast::Kernels& k = fast::kernels_for(width);
        fast::VertexArrays whole, part;
        whole.resize(fast::padded(mesh.positions.size()));
        part.resize(fast::padded(mesh.positions.size()));
        vertex_stage(k, mesh, u, 0, mesh.positions.size(), whole);
        const fast::PackedVertex marker{-1, -1, -1.0f, -1.0f, {7, 7, 7}, 7};
        for (fast::PackedVertex& v : part.v) v = marker;
        // A range that starts on a batch boundary of every width (as the renderer's chunks do).
        const std::size_t begin = 64, end = 192;
        vertex_stage(k, mesh, u, begin, end, part);
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            CAPTURE(i);
            const fast::PackedVertex &a = part.v[i], &b = i >= begin && i < end ? whole.v[i] : marker;
            CHECK(a.x == b.x);
            CHECK(a.y == b.y);
            CHECK(a.code == b.code);
            CHECK(a.colour[0] == b.colour[0]);
        }
    }
}
