// Fuzz target: the fast path against the reference on meshes through
// draw(): the same coverage, pixel for pixel, and the same Stats.
//
// A mesh of up to 48 positions (bounded "nice" values, any finite value, or
// values of any magnitude up to 2^60) under a camera-like or arbitrary
// finite matrix, any cull mode, winding, viewport and interpolation; lit or
// not. Drawn without depth test (so no depth rounding can decide), the set
// of pixels each path writes must be the same; with flat shading and a
// colour unique to each triangle (each has vertices of its own, at shared
// positions), the image must be the same, which compares the coverage of
// every triangle (the last one over a pixel shows). Then the same mesh with
// a user program (programs/fuzz_program.hpp: a varying of each qualifier,
// discard on an exact pattern, any blend mode): the same pixels written, the
// same Stats, the same flat values. Last, a texture of any size from 1 x 1
// to 40 x 40 sampled at texture coordinates of any value (NaN and infinities
// included) with any sampler: the same pixels written on both paths, and
// where the sampler reads the nearest texel of one level, a texel of it.

#include "fuzz_common.hpp"

#include <glm/gtc/matrix_transform.hpp>

struct FuzzProgramUniforms {
    glm::mat4 mvp{1.0f};
    float alpha = 1.0f;
    bool discard = false;
};
#define SCANRAST_PROGRAM FuzzProgram
#define SCANRAST_PROGRAM_FILE "programs/fuzz_program.hpp"
#include <scanrast/program_passes.hpp>
#define SCANRAST_PROGRAM Textured
#define SCANRAST_PROGRAM_FILE "scanrast/programs/textured.hpp"  // the library's
#include <scanrast/program_passes.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Input in(data, size);
    const fuzz::Target target = fuzz::read_target(in);
    scanrast::Pipeline p;
    p.options = fuzz::read_options(in);
    p.options.viewport = target.viewport;
    p.options.depth_test = false;
    const std::uint8_t flags = in.byte();
    const bool ownership = (flags & 1u) != 0;
    p.lighting = !ownership && (flags & 2u) != 0;
    p.options.shading = ownership || (flags & 4u) ? scanrast::Shading::flat : scanrast::Shading::gouraud;
    p.options.threads = (flags & 8u) ? 2 : 1;

    switch (in.byte() % 4) {
        case 0:  // a camera
            p.view = glm::lookAt(glm::vec3(in.nice(-4, 4), in.nice(-4, 4), in.nice(-4, 4)),
                                 glm::vec3(in.nice(-1, 1), in.nice(-1, 1), in.nice(-1, 1)), glm::vec3(0, 1, 0));
            p.projection =
                glm::perspective(in.nice(0.1f, 3.0f), in.nice(0.2f, 5.0f), in.nice(0.001f, 1.0f), in.nice(1.1f, 1e5f));
            break;
        case 1:  // any finite matrix
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) p.projection[c][r] = in.raw_finite();
            break;
        case 2:  // bounded entries, w anything
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) p.projection[c][r] = in.nice(-2.0f, 2.0f);
            break;
        default:  // identity: positions are clip space with w = 1
            break;
    }
    if (p.lighting) {
        p.lights = {scanrast::point_light({in.nice(-5, 5), in.nice(-5, 5), in.nice(-5, 5)},
                                          glm::vec3(in.nice(0, 1), in.nice(0, 1), in.nice(0, 1)),
                                          {in.nice(0.1f, 1), in.nice(0, 0.5f), in.nice(0, 0.1f)}),
                    scanrast::directional_light({in.nice(-1, 1), in.nice(-1, 1), in.nice(-1, 1)},
                                                glm::vec3(in.nice(0, 1), in.nice(0, 1), in.nice(0, 1)))};
        p.material = scanrast::materials::table[std::size_t(in.below(int(scanrast::materials::table.size())))].material;
        p.lighting_model = in.flag() ? scanrast::LightingModel::phong : scanrast::LightingModel::opengl;
    }

    const std::uint8_t kind = in.byte() % 4;
    const int nv = 3 + in.below(46);
    std::vector<glm::vec3> pool;
    for (int i = 0; i < nv; ++i) {
        glm::vec3 q;
        for (int c = 0; c < 3; ++c)
            q[c] = kind == 0 ? in.raw_finite() : kind == 1 ? in.scaled(60) : in.nice(-3.0f, 3.0f);
        pool.push_back(q);
    }
    scanrast::Mesh mesh;
    const int nt = 1 + in.below(24);
    for (int t = 0; t < nt; ++t) {
        std::uint32_t k[3];
        for (std::uint32_t& x : k) x = std::uint32_t(in.below(nv));
        for (int j = 0; j < 3; ++j) {
            if (ownership) {  // vertices of its own, a colour unique to the triangle
                mesh.indices.push_back(std::uint32_t(mesh.positions.size()));
                mesh.positions.push_back(pool[k[j]]);
                mesh.colours.push_back(glm::vec3(float(t + 1) / 255.0f, float(3 * t) / 255.0f, 0.5f));
            } else {
                mesh.indices.push_back(k[j]);
            }
        }
    }
    if (!ownership) {
        mesh.positions = pool;
        for (int i = 0; i < nv; ++i) {
            mesh.normals.push_back(glm::vec3(in.nice(-1, 1), in.nice(-1, 1), in.nice(-1, 1)));
            mesh.colours.push_back(glm::vec3(in.nice(0, 1), in.nice(0, 1), in.nice(0, 1)));
        }
    }

    scanrast::Framebuffer ref = target.make(), fast = target.make();
    scanrast::Pipeline pr = p;
    pr.options.path = scanrast::Path::reference;
    p.options.path = scanrast::Path::fast;
    const scanrast::Stats rs = scanrast::draw(ref, mesh, pr);
    const scanrast::Stats fs = scanrast::draw(fast, mesh, p);
    fuzz::check_drawn(rs, std::uint64_t(nt), target, ref, "reference");
    fuzz::check_drawn(fs, std::uint64_t(nt), target, fast, "fast path");
    fuzz::check_same_stats(rs, fs);
    const scanrast::Rgba8 clear = scanrast::to_rgba8(fuzz::clear_colour);
    for (int y = 0; y < target.height; ++y)
        for (int x = 0; x < target.width; ++x) {
            const scanrast::Rgba8 a = ref.colour(x, y), b = fast.colour(x, y);
            const std::string at = "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
            fuzz::check((a == clear) == (b == clear), "the paths cover a pixel differently", at);
            if (ownership)
                fuzz::check(a == b, "the paths give a pixel to different triangles",
                            at + ": reference r " + std::to_string(a.r) + ", fast r " + std::to_string(b.r));
        }

    // The program on both paths.
    if (mesh.colours.empty()) return 0;
    FuzzProgramUniforms u;
    u.mvp = p.projection * p.view * p.model;
    u.alpha = in.nice(0.0f, 1.0f);
    u.discard = in.flag();
    const scanrast::BlendMode modes[] = {scanrast::BlendMode::none, scanrast::BlendMode::alpha,
                                         scanrast::BlendMode::premultiplied, scanrast::BlendMode::additive,
                                         scanrast::BlendMode::multiply};
    scanrast::Options o = p.options;
    const scanrast::BlendMode blend = modes[in.below(5)];
    o.blend = blend;
    scanrast::Framebuffer pref = target.make(), pfast = target.make();
    scanrast::Framebuffer wref = target.make(), wfast = target.make();  // where each path wrote
    scanrast::Options ro = o;
    ro.path = scanrast::Path::reference;
    const scanrast::Stats prs = scanrast::draw(pref, mesh, u, ro);
    const scanrast::Stats pfs = scanrast::draw(pfast, mesh, u, o);
    FuzzProgramUniforms opaque = u;
    opaque.alpha = 1.0f;
    ro.blend = o.blend = scanrast::BlendMode::none;
    for (auto& m : mesh.colours) m = glm::vec3(1.0f, 1.0f, 1.0f);  // written pixels white over the clear
    scanrast::draw(wref, mesh, opaque, ro);
    scanrast::draw(wfast, mesh, opaque, o);
    fuzz::check_same_stats(prs, pfs);
    for (int y = 0; y < target.height; ++y)
        for (int x = 0; x < target.width; ++x) {
            const std::string at = "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
            fuzz::check((wref.colour(x, y) == clear) == (wfast.colour(x, y) == clear),
                        "the paths write a program's pixel differently", at);
            // The flat varying (blue) and the uniform alpha are exact on both paths; the
            // interpolated ones may differ where a clipped triangle's q spans many
            // orders of magnitude (the fast path's planes are in float), as the
            // built-in check above leaves colours out for.
            if (blend == scanrast::BlendMode::none) {
                const scanrast::Rgba8 a = pref.colour(x, y), b = pfast.colour(x, y);
                fuzz::check(a.b == b.b && a.a == b.a, "the paths give a program's pixel different flat values",
                            at + ": blue " + std::to_string(a.b) + " against " + std::to_string(b.b));
            }
        }

    // A texture sampled at any coordinates.
    const int tw = 1 + in.below(40), th = 1 + in.below(40);
    std::vector<scanrast::Rgba8> texels(std::size_t(tw * th));
    for (scanrast::Rgba8& t : texels) t = {in.byte(), in.byte(), in.byte(), 255};
    const scanrast::Texture texture(tw, th, texels, {.mipmaps = in.flag()});
    scanrast::TexturedUniforms tu;
    tu.mvp = u.mvp;
    tu.texture = &texture;
    scanrast::Sampler& sm = tu.sampler;
    sm.min_filter = scanrast::Filter(in.below(6));
    sm.mag_filter = in.flag() ? scanrast::Filter::linear : scanrast::Filter::nearest;
    sm.wrap_s = scanrast::Wrap(in.below(4));
    sm.wrap_t = scanrast::Wrap(in.below(4));
    sm.border_colour = {in.nice(0, 1), in.nice(0, 1), in.nice(0, 1), 1.0f};
    sm.lod_bias = in.nice(-4.0f, 4.0f);
    sm.max_anisotropy = in.flag() ? in.nice(1.0f, 16.0f) : 1.0f;
    const bool one_texel = sm.min_filter == scanrast::Filter::nearest && sm.mag_filter == scanrast::Filter::nearest &&
                           sm.max_anisotropy < 2.0f && sm.wrap_s != scanrast::Wrap::clamp_to_border &&
                           sm.wrap_t != scanrast::Wrap::clamp_to_border;
    mesh.texcoords.clear();
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const auto coordinate = [&] {
            switch (in.below(4)) {
                case 0: return in.raw();  // NaN and infinities too
                case 1: return in.raw_finite();
                default: return in.nice(-3.0f, 3.0f);
            }
        };
        const float s = coordinate(), t = coordinate();
        mesh.texcoords.push_back({s, t});
    }
    scanrast::Framebuffer tref = target.make(), tfast = target.make();
    scanrast::Options to = p.options;
    to.blend = scanrast::BlendMode::none;
    to.path = scanrast::Path::reference;
    const scanrast::Stats trs = scanrast::draw(tref, mesh, tu, to);
    to.path = scanrast::Path::fast;
    const scanrast::Stats tfs = scanrast::draw(tfast, mesh, tu, to);
    fuzz::check_same_stats(trs, tfs);
    const auto is_texel = [&](scanrast::Rgba8 c) {
        for (const scanrast::Rgba8& t : texels)
            if (c == t) return true;
        return false;
    };
    for (int y = 0; y < target.height; ++y)
        for (int x = 0; x < target.width; ++x) {
            const std::string at = "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
            const scanrast::Rgba8 a = tref.colour(x, y), b = tfast.colour(x, y);
            // Written pixels have the texels' alpha, 255; the clear's is 0.
            fuzz::check((a.a == 255) == (b.a == 255), "the paths write a textured pixel differently", at);
            if (one_texel && a.a == 255)
                fuzz::check(is_texel(a) && is_texel(b), "a nearest sample that is not a texel", at);
        }
    return 0;
}
