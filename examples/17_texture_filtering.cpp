// Figure 17: texture filtering on a receding checkerboard plane, a user
// program (README, "Textures") sampling a texture built here. Top row: the
// same plane with nearest, bilinear (linear, no mipmaps), trilinear
// (linear_mipmap_linear) and anisotropic (16x) filtering. Near the eye a
// texel covers many pixels (magnification: nearest shows blocks, linear
// blends them); far away a pixel covers many texels (minification: without
// mipmaps the sample point skips cells and the checker aliases into noise,
// with mipmaps the level of detail lambda = log2(rho), rho the longer axis
// of the pixel's footprint in texels (GL's), picks a prefiltered level; at a
// grazing angle the footprint is long and thin, so trilinear blurs along
// its short axis too, where anisotropic filtering takes N samples along the
// long axis at lambda = log2(Pmax / N)). Bottom row: the mip levels
// colour-coded (each level of a second texture a flat colour), with
// trilinear and with anisotropic filtering.

#include "common.hpp"

// The library's unlit textured program (scanrast/programs/textured.hpp).
#define SCANRAST_PROGRAM Textured
#define SCANRAST_PROGRAM_FILE "scanrast/programs/textured.hpp"
#include <scanrast/program_passes.hpp>

using namespace gallery;

namespace {

constexpr int texture_size = 64, cell = 8;  // 8 x 8 cells of 8 texels
constexpr double world_per_repeat = 2.0;    // (s, t) = (X, -Z) / 2 on the plane y = 0
constexpr float plane_half_width = 24.0f, plane_near = 1.0f, plane_far = -70.0f;
const Rgba8 light_texel{230, 220, 190, 255}, dark_texel{40, 60, 90, 255};

// The level colours: consecutive corners of the RGB cube, so that a blend of
// two neighbouring levels lies on a cube edge no other blend comes near and
// reads back as one lambda.
const glm::dvec3 level_colour[7] = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}};
constexpr int level_count = 7;  // mip_level_count(64, 64)

Texture checkerboard() {
    std::vector<Rgba8> texels;
    for (int j = 0; j < texture_size; ++j)
        for (int i = 0; i < texture_size; ++i) texels.push_back((i / cell + j / cell) % 2 ? light_texel : dark_texel);
    return Texture(texture_size, texture_size, texels);
}

// Each level one flat colour (Texture::set_level, GL's glTexImage2D per level).
Texture level_coded() {
    Texture t(texture_size, texture_size, std::vector<Rgba8>(std::size_t(texture_size * texture_size)));
    for (int k = 0; k < t.levels(); ++k)
        t.set_level(k, std::vector<Rgba8>(std::size_t(t.width(k) * t.height(k)),
                                          to_rgba8(glm::vec4(glm::vec3(level_colour[k]), 1.0f))));
    return t;
}

// The lambda a colour of the coded texture shows: the nearest point on the
// blends (1 - f) C_k + f C_(k+1), read as k + f; `residual` is how far off
// it is.
double decode_level(glm::vec4 c, double& residual) {
    residual = 1e9;
    double lambda = 0.0;
    for (int k = 0; k + 1 < level_count; ++k) {
        const glm::dvec3 a = level_colour[k], d = level_colour[k + 1] - a, p(c);
        const double f = std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0, 1.0);
        const double r = glm::length(p - (a + f * d));
        if (r < residual) residual = r, lambda = k + f;
    }
    return lambda;
}

// What a pixel of the plane should show, in double, from the closed form:
// the plane's texture coordinates are a projective map of the window,
// (s, t, 1) ~ H (x, y, 1), H the inverse of the homography M taking (s, t, 1)
// to the panel's window (the clip rows x, y, w of projection x view on the
// plane, then the viewport), so the footprint's axes are the columns of the
// quotient rule, d(s)/dx = (H_0x a_2 - a_0 H_2x) / a_2^2 with a = H (x, y, 1).
struct Expected {
    bool plane = false;         // the rays through the pixel's four corners meet the plane inside its edges
    double lambda = 0.0;        // log2(rho), rho = max(|(du/dx, dv/dx)|, |(du/dy, dv/dy)|) in texels
    double ratio = 1.0;         // Pmax / Pmin
    double lambda_aniso = 0.0;  // log2(Pmax / N), N = min(ceil(Pmax / Pmin), 16)
};

std::vector<Expected> expected_footprints(const glm::mat4& view, const glm::mat4& projection, const Viewport& v) {
    const glm::dmat4 c = glm::dmat4(projection) * glm::dmat4(view);
    // Plane point (X, 0, Z) with X = k s, Z = -k t (k = world_per_repeat): clip = k s C_0 - k t C_2 + C_3
    // (C_i: column i of projection x view).
    const auto clip_row = [&](int r) {
        return glm::dvec3(world_per_repeat * c[0][r], -world_per_repeat * c[2][r], c[3][r]);
    };
    const glm::dvec3 rx = 0.5 * v.width * (clip_row(0) + clip_row(3)),
                     ry = 0.5 * v.height * (clip_row(1) + clip_row(3)), rw = clip_row(3);
    const glm::dmat3 m = glm::transpose(glm::dmat3(rx, ry, rw));  // rows rx, ry, rw
    const glm::dmat3 h = glm::inverse(m);
    const glm::vec3 eye = glm::vec3(glm::inverse(view)[3]);
    std::vector<Expected> out(std::size_t(v.width * v.height));
    const glm::dmat4 inv = glm::inverse(c);
    // Whether the ray through window point (x, y) meets the plane inside its edges, nearer than the far
    // plane (100).
    const auto on_plane = [&](double x, double y) {
        const double nx = 2.0 * x / v.width - 1.0, ny = 2.0 * y / v.height - 1.0;
        const glm::dvec4 a = inv * glm::dvec4(nx, ny, -1.0, 1.0), b = inv * glm::dvec4(nx, ny, 1.0, 1.0);
        const Ray ray{glm::dvec3(a) / a.w, glm::normalize(glm::dvec3(b) / b.w - glm::dvec3(a) / a.w)};
        const auto hit = hit_plane(ray, glm::dvec3(0.0), glm::dvec3(0, 1, 0));
        return hit && std::abs(hit->position.x) < plane_half_width && hit->position.z < plane_near &&
               hit->position.z > plane_far && glm::length(hit->position - glm::dvec3(eye)) < 99.0;
    };
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) {
            Expected& e = out[std::size_t(y * v.width + x)];
            // Away from the plane's edges and the horizon: the whole pixel on the plane.
            e.plane = on_plane(x, y) && on_plane(x + 1, y) && on_plane(x, y + 1) && on_plane(x + 1, y + 1);
            if (!e.plane) continue;
            const glm::dvec3 a = h * glm::dvec3(x + 0.5, y + 0.5, 1.0);
            const double ds_dx = (h[0][0] * a.z - a.x * h[0][2]) / (a.z * a.z);
            const double dt_dx = (h[0][1] * a.z - a.y * h[0][2]) / (a.z * a.z);
            const double ds_dy = (h[1][0] * a.z - a.x * h[1][2]) / (a.z * a.z);
            const double dt_dy = (h[1][1] * a.z - a.y * h[1][2]) / (a.z * a.z);
            const double px = std::hypot(texture_size * ds_dx, texture_size * dt_dx);
            const double py = std::hypot(texture_size * ds_dy, texture_size * dt_dy);
            const double major = std::max(px, py), minor = std::min(px, py);
            e.lambda = std::log2(major);
            e.ratio = major / minor;
            e.lambda_aniso = std::log2(major / std::min(std::ceil(e.ratio), 16.0));
        }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    return run(
        argc, argv, "17 Texture filtering: nearest, bilinear, trilinear, anisotropic; the mip levels", [](Example& ex) {
            const Camera camera{.eye = {0.0f, 1.0f, 2.0f}, .target = {0.0f, 0.0f, -2.5f}};
            const Texture checker = checkerboard(), coded = level_coded();
            const Sampler nearest{.min_filter = Filter::nearest, .mag_filter = Filter::nearest};
            const Sampler bilinear{.min_filter = Filter::linear, .mag_filter = Filter::linear};
            const Sampler trilinear{.min_filter = Filter::linear_mipmap_linear, .mag_filter = Filter::linear};
            Sampler anisotropic = trilinear;
            anisotropic.max_anisotropy = 16.0f;
            struct Panel {
                const char* label;
                const Texture* texture;
                Sampler sampler;
            };
            const Panel panels[6] = {{"nearest", &checker, nearest},
                                     {"bilinear (no mipmaps)", &checker, bilinear},
                                     {"trilinear", &checker, trilinear},
                                     {"anisotropic 16x", &checker, anisotropic},
                                     {"mip level: trilinear", &coded, trilinear},
                                     {"mip level: anisotropic 16x", &coded, anisotropic}};
            ex.say(format(
                "a %d x %d checkerboard of %d-texel cells, %d levels, repeated every %.0f units on the plane y = 0",
                texture_size, texture_size, cell, checker.levels(), world_per_repeat));

            Mesh plane = quad({-plane_half_width, 0.0f, plane_near}, {plane_half_width, 0.0f, plane_near},
                              {plane_half_width, 0.0f, plane_far}, {-plane_half_width, 0.0f, plane_far});
            for (const glm::vec3& p : plane.positions)
                plane.texcoords.emplace_back(p.x / float(world_per_repeat), -p.z / float(world_per_repeat));

            const glm::vec4 sky{0.55f, 0.7f, 0.9f, 1.0f};
            Figure fig(3, 2, 256, 192), ref(3, 2, 256, 192);  // ref: the same drawn by Path::reference
            const glm::mat4 view = camera.view(), projection = camera.projection(fig.aspect());
            for (int i = 0; i < 6; ++i) {
                scanrast::TexturedUniforms u;
                u.mvp = projection * view;
                u.texture = panels[i].texture;
                u.sampler = panels[i].sampler;
                Options o;
                o.cull = CullMode::none;
                for (Figure* f : {&fig, &ref}) {
                    f->fill(i, sky);
                    o.viewport = f->viewport(i);
                    o.path = f == &fig ? Path::fast : Path::reference;
                    draw(f->framebuffer(), plane, u, o);
                }
            }

            const int w = fig.panel_width(), h = fig.panel_height();
            const std::vector<Expected> expected = expected_footprints(view, projection, fig.viewport(0));
            const auto at = [&](int x, int y) -> const Expected& { return expected[std::size_t(y * w + x)]; };
            const auto lum = [&](int panel, int x, int y) { return luminance(fig.read(panel, x, y)); };

            // Magnification (lambda <= 0, near the eye; here below -1/2, clear of the switch to minification):
            // nearest returns texels, bilinear blends them at cell edges.
            int magnified = 0, nearest_not_texel = 0, bilinear_between = 0;
            const glm::vec4 lt = load_colour(light_texel), dt = load_colour(dark_texel);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    if (at(x, y).plane && at(x, y).lambda < -0.5) {
                        ++magnified;
                        const glm::vec4 n = fig.read(0, x, y), b = fig.read(1, x, y);
                        nearest_not_texel += n != lt && n != dt;
                        bilinear_between += max_channel_difference(glm::dvec3(lt), b) > 0.02 &&
                                            max_channel_difference(glm::dvec3(dt), b) > 0.02;
                    }
            ex.check(
                magnified > 2000 && nearest_not_texel == 0 && bilinear_between > magnified / 20,
                format("magnification (%d pixels with lambda < -1/2): nearest shows whole texels (%d pixels are not "
                       "a texel), bilinear blends them across cell edges (%d pixels between the two colours)",
                       magnified, nearest_not_texel, bilinear_between));

            // Far away (lambda >= 4.25: a pixel spans more than 19 texels, two cells): without mipmaps the
            // sample point skips cells, so neighbouring rows are unrelated (aliasing); trilinear reads levels 4
            // and up, where each texel averages 2 x 2 cells: the checker's mean, (L + D) / 2 (each channel's
            // L + D is even, so the chain's two-step rounding gives it exactly).
            const glm::dvec3 mean = 0.5 * (glm::dvec3(lt) + glm::dvec3(dt));
            int far = 0;
            double jump[3] = {0, 0, 0}, worst_mean = 0.0;
            for (int y = 0; y + 1 < h; ++y)
                for (int x = 0; x < w; ++x)
                    if (at(x, y).plane && at(x, y + 1).plane && at(x, y).lambda >= 4.25 &&
                        at(x, y + 1).lambda >= 4.25) {
                        ++far;
                        for (int p = 0; p < 3; ++p) jump[p] += std::abs(lum(p, x, y) - lum(p, x, y + 1));
                        worst_mean = std::max(worst_mean, max_channel_difference(mean, fig.read(2, x, y)));
                    }
            for (double& j : jump) j /= std::max(far, 1);
            ex.check(far > 1000 && jump[0] > 0.1 && jump[1] > 0.1 && jump[2] < 1e-3,
                     format("far away (%d pixels, lambda >= 4.25) the mean luminance step between neighbouring rows is "
                            "%.3f (nearest) and %.3f (bilinear): aliasing; trilinear %.4f",
                            far, jump[0], jump[1], jump[2]));
            ex.check(worst_mean <= 1.0 / 255.0,
                     format("there trilinear is the checker's mean colour (%.0f, %.0f, %.0f) / 255 (worst %.4f)",
                            255 * mean.r, 255 * mean.g, 255 * mean.b, worst_mean));

            // The level colour-coded: the blend of two level colours read back as lambda, against lambda from
            // the closed-form footprint (clamped to the chain, 0 .. 6; magnified pixels read level 0).
            for (const int p : {4, 5}) {
                const bool aniso = p == 5;
                int n = 0, skipped = 0;
                double worst[2] = {0.0, 0.0}, worst_residual = 0.0;  // fast path, reference
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const Expected& e = at(x, y);
                        if (!e.plane) continue;
                        // Where Pmax / Pmin is an integer N changes by one: float and double may take either.
                        if (aniso && e.ratio < 16.0 && std::abs(e.ratio - std::round(e.ratio)) < 1e-3 * e.ratio) {
                            ++skipped;
                            continue;
                        }
                        const double want = std::clamp(aniso ? e.lambda_aniso : e.lambda, 0.0, level_count - 1.0);
                        for (int k = 0; k < 2; ++k) {
                            double residual;
                            const double shown = decode_level((k == 0 ? fig : ref).read(p, x, y), residual);
                            worst[k] = std::max(worst[k], std::abs(shown - want));
                            worst_residual = std::max(worst_residual, residual);
                        }
                        ++n;
                    }
                ex.check(
                    n > 20000 && std::max(worst[0], worst[1]) < 0.02 && worst_residual < 1e-3,
                    format("%s: at %d pixels the level shown, read back from the blend of the two level colours, is "
                           "%s from the closed-form footprint in double within %.4f of a level (reference path "
                           "%.4f; %d pixels at an integer Pmax / Pmin left out)",
                           aniso ? "anisotropic" : "trilinear", n, aniso ? "log2(Pmax / N)" : "log2(rho)", worst[0],
                           worst[1], skipped));
            }

            // Grazing angles (Pmax / Pmin >= 8, trilinear at lambda >= 4, all blur): anisotropic filtering
            // samples the long axis at a finer level, so the checker still shows.
            {
                int n = 0;
                double sum[2] = {0, 0}, sum2[2] = {0, 0};
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const Expected& e = at(x, y);
                        if (!e.plane || e.ratio < 8.0 || e.lambda < 4.0) continue;
                        ++n;
                        for (int k = 0; k < 2; ++k) {
                            const double l = lum(2 + k, x, y);
                            sum[k] += l, sum2[k] += l * l;
                        }
                    }
                double sd[2];
                for (int k = 0; k < 2; ++k)
                    sd[k] = std::sqrt(std::max(0.0, sum2[k] / std::max(n, 1) - std::pow(sum[k] / std::max(n, 1), 2)));
                ex.check(
                    n > 1000 && sd[1] > 0.02 && sd[1] > 10.0 * sd[0],
                    format("at grazing angles (%d pixels with Pmax / Pmin >= 8 and lambda >= 4) the luminance's "
                           "standard deviation is %.4f with trilinear, %.4f with anisotropic 16x: more contrast kept",
                           n, sd[0], sd[1]));
            }

            // The fast path against the reference: the same pixels covered (depth written), colours within 1/255
            // but where the footprint in float and in double pick another texel or level at a boundary.
            {
                const PanelComparison c = compare_panels(fig, ref, 0, 6, w, h);
                ex.check(
                    c.covered > 100000 && c.coverage_differs == 0 && c.off * 500 <= c.covered,
                    format("fast path against Path::reference, all six panels: %d pixels covered, %d covered by one "
                           "only; %d differ by more than 1/255 (worst %.3f)",
                           c.covered, c.coverage_differs, c.off, c.worst));
            }

            for (int i = 0; i < 6; ++i) fig.label(i, panels[i].label);
            // The key to the level colours, in the sky of the coded panels.
            for (const int p : {4, 5})
                for (int k = 0; k < level_count; ++k) {
                    const glm::dvec2 lo(8.0 + 22.0 * k, h - 22.0);
                    draw_rectangle(fig, p, lo, lo + 14.0, glm::vec3(level_colour[k]));
                    fig.text(p, int(lo.x) + 7, 34, std::to_string(k), 11, ink, Align::centre);
                }
            ex.write(fig.framebuffer(), "17_texture_filtering",
                     "texture filtering on a receding plane: nearest, bilinear, trilinear, anisotropic; mip levels");
        });
}
