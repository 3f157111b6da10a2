// Fuzz target: mesh and index buffers through draw(), on both paths.
//
// Positions, normals and colours of any bits; indices in range, at the
// vertex count, or any 32-bit value; index counts that are not multiples of
// 3; normal and colour counts that differ from the positions'; matrices,
// lights and materials that are valid, or have a NaN or infinity in one
// field (or a negative shininess); viewports that are valid or not.
//
// Checks: draw() throws scanrast::error exactly when the input is bad (as
// built), naming the first index out of range where that is the problem,
// and then leaves the framebuffer as it was; otherwise it does not throw,
// pixels outside the viewport are untouched, every depth is in [0, 1], the
// Stats partition holds and both paths classify every triangle alike.

#include "fuzz_common.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace {

float component(fuzz::Input& in, std::uint8_t kind) {
    switch (kind % 4) {
        case 0: return in.raw();
        case 1: return in.scaled(40);
        default: return in.nice(-4.0f, 4.0f);
    }
}

glm::vec3 vec3(fuzz::Input& in) {
    const std::uint8_t kind = in.byte();
    glm::vec3 v;
    for (int c = 0; c < 3; ++c) v[c] = component(in, kind);
    return v;
}

const float bad_values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity()};

// A matrix: a camera-like one, the identity, or any finite entries; `bad`
// puts a NaN or infinity in one entry.
glm::mat4 matrix(fuzz::Input& in, int which, bool& bad) {
    glm::mat4 m(1.0f);
    switch (in.byte() % 4) {
        case 0: break;
        case 1:
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) m[c][r] = in.raw_finite();
            break;
        case 2:
            if (which == 2)
                m = glm::perspective(in.nice(0.1f, 3.0f), in.nice(0.2f, 5.0f), in.nice(0.01f, 1.0f),
                                     in.nice(1.5f, 1e4f));
            else if (which == 1)
                m = glm::lookAt(glm::vec3(in.nice(-5, 5), in.nice(-5, 5), in.nice(-5, 5)), glm::vec3(0.0f),
                                glm::vec3(0, 1, 0));
            else
                m = glm::scale(glm::mat4(1.0f), glm::vec3(in.nice(-3, 3), in.nice(-3, 3), in.nice(-3, 3)));
            break;
        default:
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) m[c][r] = in.nice(-2.0f, 2.0f);
            break;
    }
    if (in.below(16) == 0) {
        m[in.below(4)][in.below(4)] = bad_values[in.below(3)];
        bad = true;
    }
    return m;
}

scanrast::Light light(fuzz::Input& in, bool& bad) {
    scanrast::Light l;
    const int type = in.below(3);
    l.position = glm::vec4(in.nice(-10, 10), in.nice(-10, 10), in.nice(-10, 10), type == 0 ? 0.0f : 1.0f);
    l.ambient = glm::vec3(in.nice(0, 1), in.nice(0, 1), in.nice(0, 1));
    l.diffuse = glm::vec3(in.nice(0, 2), in.nice(0, 2), in.nice(0, 2));
    l.specular = glm::vec3(in.nice(0, 2), in.nice(0, 2), in.nice(0, 2));
    l.attenuation = {in.nice(0.01f, 2.0f), in.nice(0, 1), in.nice(0, 1)};
    if (type == 2) {
        l.spot_direction = glm::vec3(in.nice(-1, 1), in.nice(-1, 1), in.nice(0.01f, 1));
        l.spot_exponent = in.nice(0, 128);
        l.spot_cutoff = in.nice(0, 90);
    }
    if (in.below(16) == 0) {
        const float x = bad_values[in.below(3)];
        switch (in.below(8)) {
            case 0: l.position.x = x; break;
            case 1: l.ambient.y = x; break;
            case 2: l.diffuse.z = x; break;
            case 3: l.specular.x = x; break;
            case 4: l.attenuation.linear = x; break;
            case 5: l.spot_direction.y = x; break;
            case 6: l.spot_exponent = x; break;
            default: l.spot_cutoff = x; break;
        }
        bad = true;
    }
    return l;
}

scanrast::Material material(fuzz::Input& in, bool& bad) {
    scanrast::Material m;
    m.ambient = glm::vec3(in.nice(0, 1), in.nice(0, 1), in.nice(0, 1));
    m.diffuse = glm::vec3(in.nice(0, 1), in.nice(0, 1), in.nice(0, 1));
    m.specular = glm::vec3(in.nice(0, 1), in.nice(0, 1), in.nice(0, 1));
    m.emission = glm::vec3(in.nice(0, 0.5f), in.nice(0, 0.5f), in.nice(0, 0.5f));
    m.shininess = in.nice(0, 128);
    const int corrupt = in.below(24);
    if (corrupt == 0) {
        m.diffuse.y = bad_values[in.below(3)];
        bad = true;
    } else if (corrupt == 1) {
        m.shininess = bad_values[in.below(3)];
        bad = true;
    } else if (corrupt == 2) {
        m.shininess = -in.nice(1e-6f, 10.0f);
        bad = true;
    }
    return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Input in(data, size);
    fuzz::Target target = fuzz::read_target(in);
    const std::uint8_t flags = in.byte();
    bool bad_viewport = false;
    if ((flags & 0xe0u) == 0xe0u) {  // a viewport that cannot be drawn
        const int m = scanrast::max_framebuffer_size;
        switch (in.below(4)) {
            case 0: target.viewport.width = 0; break;
            case 1: target.viewport.height = -in.below(5); break;
            case 2: target.viewport.width = m + 1 + in.below(3); break;
            default: target.viewport.x = m + 1; break;
        }
        bad_viewport = true;
    }

    scanrast::Pipeline p;
    p.lighting = (flags & 1u) != 0;
    p.options = fuzz::read_options(in);
    p.options.viewport = target.viewport;
    p.options.shading = std::array{scanrast::Shading::gouraud, scanrast::Shading::flat, scanrast::Shading::phong,
                                   scanrast::Shading::gouraud}[(flags >> 1) & 3u];
    p.options.depth_test = (flags & 8u) != 0;
    p.options.threads = (flags & 16u) ? 2 : 1;
    bool bad_state = false;
    p.model = matrix(in, 0, bad_state);
    p.view = matrix(in, 1, bad_state);
    p.projection = matrix(in, 2, bad_state);
    p.lighting_model = in.flag() ? scanrast::LightingModel::phong : scanrast::LightingModel::opengl;
    p.material = material(in, bad_state);
    const int lights = in.below(4);
    for (int i = 0; i < lights; ++i) p.lights.push_back(light(in, bad_state));

    scanrast::Mesh mesh;
    const std::size_t nv = std::size_t(in.below(33));
    const std::uint8_t attrs = in.byte();
    for (std::size_t i = 0; i < nv; ++i) mesh.positions.push_back(vec3(in));
    // Normals and colours: none, one per position, or a wrong count.
    const auto count_of = [&](int mode) { return mode == 0 ? 0 : mode == 1 ? nv : std::size_t(in.below(34)); };
    const std::size_t nn = count_of(attrs & 3u), nc = count_of((attrs >> 2) & 3u);
    for (std::size_t i = 0; i < nn; ++i) mesh.normals.push_back(vec3(in));
    for (std::size_t i = 0; i < nc; ++i) mesh.colours.push_back(vec3(in));
    const std::size_t ni = std::size_t(in.below(49));
    for (std::size_t i = 0; i < ni; ++i) {
        switch (in.byte() % 8) {
            case 0: mesh.indices.push_back(in.u32()); break;
            case 1: mesh.indices.push_back(std::uint32_t(nv)); break;
            default: mesh.indices.push_back(nv == 0 ? 0u : std::uint32_t(in.below(int(nv)))); break;
        }
    }

    // What draw() may say: each problem the input has (which of several it
    // names first is not specified).
    std::vector<std::string> problems;
    std::size_t first_bad_index = ni;
    for (std::size_t i = 0; i < ni && first_bad_index == ni; ++i)
        if (mesh.indices[i] >= nv) first_bad_index = i;
    if (ni % 3 != 0) problems.push_back("index count " + std::to_string(ni) + " is not a multiple of 3");
    if ((p.lighting || nn != 0) && nn != nv)
        problems.push_back("mesh has " + std::to_string(nn) + " normals for " + std::to_string(nv) + " positions");
    if (nc != 0 && nc != nv)
        problems.push_back("mesh has " + std::to_string(nc) + " colours for " + std::to_string(nv) + " positions");
    if (first_bad_index < ni)
        problems.push_back("index " + std::to_string(mesh.indices[first_bad_index]) + " at position " +
                           std::to_string(first_bad_index) + " is out of range");
    if (bad_state) problems.push_back("matrix");  // or a light's or the material's field (below)
    if (bad_viewport) problems.push_back("viewport");
    const auto names_a_problem = [&](const std::string& what) {
        for (const std::string& q : problems)
            if (what.find(q) != std::string::npos) return true;
        // A bad light or material names its field.
        return bad_state && (what.find("light ") != std::string::npos || what.find("material.") != std::string::npos);
    };

    for (const scanrast::Path path : {scanrast::Path::reference, scanrast::Path::fast}) {
        const char* name = path == scanrast::Path::reference ? "reference" : "fast path";
        p.options.path = path;
        scanrast::Framebuffer fb = target.make();
        scanrast::Stats s;
        std::string what;
        bool threw = false;
        try {
            s = scanrast::draw(fb, mesh, p);
        } catch (const scanrast::error& e) {
            threw = true;
            what = e.what();
        }
        if (!problems.empty()) {
            fuzz::check(threw, "bad input was drawn", std::string(name) + ", expected an error: " + problems[0]);
            fuzz::check(names_a_problem(what), "the error does not say what is wrong",
                        std::string(name) + ": '" + what + "', expected: " + problems[0]);
            const scanrast::Framebuffer untouched = target.make();
            fuzz::check(
                std::equal(fb.colour_pixels().begin(), fb.colour_pixels().end(), untouched.colour_pixels().begin()) &&
                    std::equal(fb.depth_values().begin(), fb.depth_values().end(), untouched.depth_values().begin()),
                "a draw that failed changed pixels", name);
            continue;
        }
        fuzz::check(!threw, "good input was refused", std::string(name) + ": " + what);
        fuzz::check_drawn(s, ni / 3, target, fb, name);
        static scanrast::Stats reference;
        if (path == scanrast::Path::reference)
            reference = s;
        else
            fuzz::check_same_stats(reference, s, !p.options.depth_test);
    }
    return 0;
}
