// Figure 15: non-photorealistic shading, written as user programs (README,
// "User programs"). Top row: toon (cel) shading, Lambert's max(n.l, 0)
// quantised to four flat tones. Bottom row: Gooch shading, cool to warm
// instead of dark to light. Both draw the outline where the facing term
// n.v is about to run out, judged in pixels from its screen-space
// derivatives: on the sphere that is its silhouette, on the torus also the
// inner contours where the tube turns away in front of itself.

#include "common.hpp"

// What both programs' vertex stage and outline read (programs/toon.hpp).
struct OutlinedUniforms {
    glm::mat4 mvp, model;
    glm::mat3 normal_matrix;
    glm::vec3 eye, light;        // world space; light: the unit direction towards it
    float outline_width = 2.0f;  // pixels
    glm::vec3 ink;               // the outline's colour
};
struct ToonUniforms : OutlinedUniforms {
    glm::vec3 base;  // the colour of the top band
    int bands = 4;
};
struct GoochUniforms : OutlinedUniforms {
    glm::vec3 kd;            // the object's diffuse colour
    glm::vec3 blue, yellow;  // k_blue = (0, 0, b), k_yellow = (y, y, 0)
    float alpha, beta;       // how much of k_d the cool and the warm tone take
};

#define SCANRAST_PROGRAM Toon
#define SCANRAST_PROGRAM_FILE "programs/toon.hpp"
#include <scanrast/program_passes.hpp>
#define SCANRAST_PROGRAM Gooch  // after Toon: it uses Toon's vertex function and outline
#define SCANRAST_PROGRAM_FILE "programs/gooch.hpp"
#include <scanrast/program_passes.hpp>

using namespace gallery;

namespace {

constexpr double major_radius = 0.7, minor_radius = 0.3;  // the torus, around the model's y axis

// A torus: vertex (i, j) at u = 2 pi i / nu around the axis, v = 2 pi j / nv
// around the tube, n = (cos v cos u, sin v, cos v sin u), p = R (cos u, 0,
// sin u) + r n; triangles counter-clockwise seen from outside.
Mesh torus(int nu, int nv) {
    Mesh m;
    for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j) {
            const double u = 2.0 * pi * i / nu, v = 2.0 * pi * j / nv;
            const glm::dvec3 n(std::cos(v) * std::cos(u), std::sin(v), std::cos(v) * std::sin(u));
            m.normals.emplace_back(n);
            m.positions.emplace_back(major_radius * glm::dvec3(std::cos(u), 0.0, std::sin(u)) + minor_radius * n);
        }
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const auto a = std::uint32_t(i * (nv + 1) + j), b = a + std::uint32_t(nv + 1);
            m.indices.insert(m.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
        }
    // The winding follows the parametrisation: turn every triangle if the first one faces inwards.
    const glm::vec3 p0 = m.positions[m.indices[0]], p1 = m.positions[m.indices[1]], p2 = m.positions[m.indices[2]];
    if (glm::dot(glm::cross(p1 - p0, p2 - p0), m.normals[m.indices[0]]) < 0.0f)
        for (std::size_t k = 0; k < m.indices.size(); k += 3) std::swap(m.indices[k + 1], m.indices[k + 2]);
    return m;
}

// The nearest point of the exact torus on a world ray, by sphere tracing
// its distance function |(|p.xz| - R, p.y)| - r in model space (which never
// steps past the surface).
std::optional<SurfacePoint> hit_torus(const Ray& ray, const glm::dmat4& model) {
    const glm::dmat4 inv = glm::inverse(model);
    const glm::dvec3 o = glm::dvec3(inv * glm::dvec4(ray.origin, 1.0));
    const glm::dvec3 d = glm::normalize(glm::dvec3(inv * glm::dvec4(ray.direction, 0.0)));
    const auto distance = [](glm::dvec3 p) {
        return glm::length(glm::dvec2(glm::length(glm::dvec2(p.x, p.z)) - major_radius, p.y)) - minor_radius;
    };
    double t = 0.0;
    for (int k = 0; k < 4000 && t < 50.0; ++k) {
        const glm::dvec3 p = o + t * d;
        const double s = distance(p);
        if (s < 1e-10) {
            const glm::dvec3 centre = major_radius * glm::normalize(glm::dvec3(p.x, 0.0, p.z));  // of the tube
            const glm::dvec3 n = glm::normalize(p - centre);
            return SurfacePoint{glm::dvec3(model * glm::dvec4(p, 1.0)),
                                glm::normalize(glm::dvec3(model * glm::dvec4(n, 0.0)))};
        }
        t += s;
    }
    return std::nullopt;
}

// A shape drawn, and its exact surface for the checks: the nearest point on a ray, or nothing.
struct Shape {
    const char* name;
    const Mesh* mesh;
    glm::dmat4 model;
    std::function<std::optional<SurfacePoint>(const Ray&)> hit;
};

// A panel's camera and viewport.
struct Panel {
    glm::mat4 view, projection;
    Viewport viewport;
};

// The ray through panel-local window position (px, py) (a pixel centre at + 0.5).
Ray ray_at(const Panel& p, double px, double py) {
    const glm::dmat4 inv = glm::inverse(glm::dmat4(p.projection) * glm::dmat4(p.view));
    const double nx = 2.0 * px / p.viewport.width - 1.0, ny = 2.0 * py / p.viewport.height - 1.0;
    const glm::dvec4 a = inv * glm::dvec4(nx, ny, -1.0, 1.0), b = inv * glm::dvec4(nx, ny, 1.0, 1.0);
    const glm::dvec3 near = glm::dvec3(a) / a.w, far = glm::dvec3(b) / b.w;
    return {near, glm::normalize(far - near)};
}

template <class U> void set_transforms(U& u, const Panel& p, const Shape& s, const Camera& camera) {
    u.model = glm::mat4(s.model);
    u.mvp = p.projection * p.view * u.model;
    u.normal_matrix = glm::transpose(glm::inverse(glm::mat3(u.model)));
    u.eye = camera.eye;
}

// The panel drawn again into a buffer of its own on each path (alpha 0
// where nothing is drawn): the pixels covered on one path and not the
// other, and the largest channel difference where both cover.
struct PathComparison {
    int coverage = 0, covered = 0, differ = 0;  // differ: by more than 1/255 in a channel
    double worst = 0.0;
};
template <class U> PathComparison compare_paths(const Mesh& mesh, const U& u, int w, int h) {
    FramebufferF fb[2] = {FramebufferF(w, h), FramebufferF(w, h)};
    for (int k = 0; k < 2; ++k) {
        fb[k].clear({0.0f, 0.0f, 0.0f, 0.0f}, 1.0f);
        Options o;
        o.path = k == 0 ? Path::reference : Path::fast;
        draw(fb[k], mesh, u, o);
    }
    PathComparison c;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::vec4 a = fb[0].read(x, y), b = fb[1].read(x, y);
            c.coverage += (a.a > 0.0f) != (b.a > 0.0f);
            c.covered += a.a > 0.0f;
            if (a.a > 0.0f && b.a > 0.0f) {
                const double d = max_channel_difference(glm::dvec3(glm::dvec4(a)), b);
                c.worst = std::max(c.worst, d);
                c.differ += d > 1.0 / 255.0;
            }
        }
    return c;
}

}  // namespace

int main(int argc, char** argv) {
    return run(
        argc, argv,
        "15 Non-photorealistic shading: toon bands and Gooch's cool-to-warm tones, outlined where n.v runs out",
        [](Example& ex) {
            const Camera camera{.eye = {0.0f, 0.0f, 3.2f}};
            const Mesh sphere = lecture_sphere();
            const Mesh ring = torus(192, 96);
            const glm::dmat4 tilt = glm::rotate(glm::dmat4(1.0), glm::radians(32.0), glm::dvec3(1.0, 0.0, 0.0));
            const Shape shapes[2] = {
                {"sphere", &sphere, glm::dmat4(1.0), [](const Ray& r) { return hit_sphere(r, glm::dvec3(0.0), 1.0); }},
                {"torus", &ring, tilt, [tilt](const Ray& r) { return hit_torus(r, tilt); }},
            };
            const glm::vec3 light = glm::normalize(glm::vec3(-1.2f, 1.0f, 0.6f));
            const glm::vec3 ink{0.05f, 0.04f, 0.08f};
            const glm::vec3 base{0.95f, 0.55f, 0.2f};
            constexpr int bands = 4;
            constexpr float outline_width = 5.0f;
            ex.say(
                format("directional light towards (%.2f, %.2f, %.2f); %d toon bands; outline where n.v < %.0f x "
                       "fwidth(n.v), fwidth = |ddx| + |ddy|",
                       double(light.x), double(light.y), double(light.z), bands, double(outline_width)));

            Figure fig(2, 2);
            const glm::vec4 backdrop{0.92f, 0.91f, 0.88f, 1.0f};  // paper, as an illustration's
            for (int i = 0; i < 4; ++i) fig.fill(i, backdrop);
            const auto panel = [&](int i) {
                return Panel{camera.view(), camera.projection(fig.aspect()), fig.viewport(i)};
            };
            const auto toon_uniforms = [&](const Shape& s, int i) {
                ToonUniforms u;
                set_transforms(u, panel(i), s, camera);
                u.light = light, u.base = base, u.bands = bands, u.outline_width = outline_width, u.ink = ink;
                return u;
            };
            // Gooch et al.'s values: b = 0.4, y = 0.4, alpha = 0.2, beta = 0.6.
            const auto gooch_uniforms = [&](const Shape& s, int i) {
                GoochUniforms u;
                set_transforms(u, panel(i), s, camera);
                u.light = light, u.kd = glm::vec3(0.75f, 0.2f, 0.15f), u.blue = {0.0f, 0.0f, 0.4f},
                u.yellow = {0.4f, 0.4f, 0.0f}, u.alpha = 0.2f, u.beta = 0.6f, u.outline_width = outline_width,
                u.ink = ink;
                return u;
            };
            const auto draw_panel = [&](int i, const Mesh& mesh, const auto& u) {
                Options o;
                o.viewport = fig.viewport(i);
                draw(fig.framebuffer(), mesh, u, o);
            };
            for (int s = 0; s < 2; ++s) {
                draw_panel(s, *shapes[s].mesh, toon_uniforms(shapes[s], s));
                draw_panel(2 + s, *shapes[s].mesh, gooch_uniforms(shapes[s], 2 + s));
            }

            // The expected colour of a pixel from the analytic surface point it sees.
            const auto toon_expected = [&](const SurfacePoint& sp) {
                const double ln = std::max(glm::dot(sp.normal, glm::dvec3(light)), 0.0);
                const double level = std::min(std::floor(ln * bands), bands - 1.0);
                return glm::dvec3(base) * ((level + 1.0) / bands);
            };
            const GoochUniforms g = gooch_uniforms(shapes[0], 2);
            const auto gooch_expected = [&](const SurfacePoint& sp) {
                const double t = (1.0 + glm::dot(sp.normal, glm::dvec3(light))) / 2.0;
                const glm::dvec3 cool = glm::dvec3(g.blue) + double(g.alpha) * glm::dvec3(g.kd);
                const glm::dvec3 warm = glm::dvec3(g.yellow) + double(g.beta) * glm::dvec3(g.kd);
                return t * warm + (1.0 - t) * cool;
            };
            const auto is_ink = [&](glm::vec4 c) { return glm::vec3(c) == ink; };

            for (int row = 0; row < 2; ++row)
                for (int s = 0; s < 2; ++s) {
                    const int i = 2 * row + s;
                    const Shape& shape = shapes[s];
                    const Panel p = panel(i);
                    const char* style = row == 0 ? "toon" : "Gooch";
                    // Every pixel against the analytic surface: n.v there, and fwidth(n.v) from central differences
                    // over one pixel. Outline expected where n.v / fwidth < outline_width, within a margin (the mesh
                    // interpolates n.v linearly between vertices, the analytic one is curved); the tone expected
                    // elsewhere, except within 0.01 of a band's edge, where the mesh's interpolated normal and the
                    // analytic one may fall on different sides.
                    const auto facing = [&](double px, double py) -> std::optional<double> {
                        const auto sp = shape.hit(ray_at(p, px, py));
                        if (!sp) return std::nullopt;
                        return glm::dot(sp->normal, glm::normalize(glm::dvec3(camera.eye) - sp->position));
                    };
                    int tones = 0, wrong_tone = 0, inks = 0, wrong_ink = 0, stray_ink = 0, edge_skipped = 0;
                    double worst = 0.0;
                    bool band_seen[bands] = {};
                    for (int y = 0; y < fig.panel_height(); ++y)
                        for (int x = 0; x < fig.panel_width(); ++x) {
                            const double cx = x + 0.5, cy = y + 0.5;
                            const auto sp = shape.hit(ray_at(p, cx, cy));
                            const auto l = facing(cx - 0.5, cy), r = facing(cx + 0.5, cy);
                            const auto d = facing(cx, cy - 0.5), u = facing(cx, cy + 0.5);
                            if (!sp || !l || !r || !d || !u) continue;  // at the silhouette: the rim check below
                            const double nv =
                                glm::dot(sp->normal, glm::normalize(glm::dvec3(camera.eye) - sp->position));
                            const double ratio = nv / std::max(std::abs(*r - *l) + std::abs(*u - *d), 1e-12);
                            const glm::vec4 c = fig.read(i, x, y);
                            if (ratio < 0.7 * outline_width) {
                                ++inks;
                                wrong_ink += !is_ink(c);
                                continue;
                            }
                            if (ratio < 1.4 * outline_width) continue;
                            stray_ink += is_ink(c);
                            const double ln = std::max(glm::dot(sp->normal, glm::dvec3(light)), 0.0);
                            if (row == 0 && ln > 0.0 && std::abs(ln * bands - std::round(ln * bands)) < 0.01) {
                                ++edge_skipped;
                                continue;
                            }
                            const double e =
                                max_channel_difference(row == 0 ? toon_expected(*sp) : gooch_expected(*sp), c);
                            worst = std::max(worst, e);
                            wrong_tone += e > 1.0 / 255.0;
                            ++tones;
                            if (row == 0) band_seen[int(std::min(std::floor(ln * bands), bands - 1.0))] = true;
                        }
                    if (row == 0)
                        ex.check(
                            wrong_tone == 0 && tones > 10000 &&
                                std::all_of(band_seen, band_seen + bands, [](bool b) { return b; }),
                            format("toon %s: %d pixels are the quantised Lambert tone of the analytic normal, all "
                                   "%d bands seen (%d wrong, worst %.4f; %d within 0.01 of a band's edge left out)",
                                   shape.name, tones, bands, wrong_tone, worst, edge_skipped));
                    else
                        ex.check(wrong_tone == 0 && tones > 10000,
                                 format("Gooch %s: %d pixels are t k_warm + (1 - t) k_cool, t = (1 + l.n) / 2, of the "
                                        "analytic normal (%d wrong, worst %.4f)",
                                        shape.name, tones, wrong_tone, worst));
                    ex.check(wrong_ink == 0 && stray_ink == 0 && inks > 100,
                             format("%s %s: outline at all %d pixels where the analytic n.v / fwidth(n.v) < %.1f (%d "
                                    "missing), none where it is over %.1f (%d stray)",
                                    style, shape.name, inks, 0.7 * outline_width, wrong_ink, 1.4 * outline_width,
                                    stray_ink));

                    // The silhouette: every drawn pixel next to an undrawn one is outline.
                    const auto drawn = [&](int x, int y) {
                        if (x < 0 || y < 0 || x >= fig.panel_width() || y >= fig.panel_height()) return false;
                        return fig.read(i, x, y) != backdrop;
                    };
                    int rim = 0, rim_ink = 0, inner_ink = 0;
                    for (int y = 0; y < fig.panel_height(); ++y)
                        for (int x = 0; x < fig.panel_width(); ++x) {
                            if (!drawn(x, y)) continue;
                            const bool on_rim =
                                !drawn(x - 1, y) || !drawn(x + 1, y) || !drawn(x, y - 1) || !drawn(x, y + 1);
                            const bool inked = is_ink(fig.read(i, x, y));
                            rim += on_rim, rim_ink += on_rim && inked;
                            // Outline with 8 drawn pixels either way: a contour inside the shape.
                            bool deep = true;
                            for (int k = -8; k <= 8 && deep; ++k) deep = drawn(x + k, y) && drawn(x, y + k);
                            inner_ink += deep && inked;
                        }
                    ex.check(rim > 200 && rim_ink == rim,
                             format("%s %s: all %d pixels on the silhouette are outline", style, shape.name, rim));
                    if (s == 1)
                        ex.check(inner_ink > 100,
                                 format("%s torus: the inner contour, where the tube turns away in front of itself, is "
                                        "outlined too: %d outline pixels 8 or more inside the silhouette",
                                        style, inner_ink));

                    const PathComparison c = row == 0 ? compare_paths(*shape.mesh, toon_uniforms(shape, i),
                                                                      fig.panel_width(), fig.panel_height())
                                                      : compare_paths(*shape.mesh, gooch_uniforms(shape, i),
                                                                      fig.panel_width(), fig.panel_height());
                    // The bands and the outline are thresholds: a pixel whose value falls between the two paths'
                    // float roundings may take the other side, so a few may differ, never the coverage.
                    ex.check(c.coverage == 0 && c.covered > 1000 && c.differ * 1000 <= c.covered,
                             format("%s %s: the fast path covers the reference's %d pixels exactly (%d differ); "
                                    "%d colours differ by more than 1/255 (worst %.1e)",
                                    style, shape.name, c.covered, c.coverage, c.differ, c.worst));
                }

            // Where the outline sits on the sphere: along its equator row, from the left edge inwards.
            {
                const int y = fig.panel_height() / 2;
                int x = 0;
                while (x < fig.panel_width() / 2 && fig.read(0, x, y) == backdrop) ++x;
                int width = 0;
                while (is_ink(fig.read(0, x + width, y))) ++width;
                ex.say(format("on the sphere's equator the outline is %d pixels wide (n.v / fwidth(n.v) < %.0f)", width,
                              double(outline_width)));
            }

            fig.label(0, format("toon, %d bands: sphere", bands));
            fig.label(1, "toon: torus");
            fig.label(2, "Gooch cool-to-warm: sphere");
            fig.label(3, "Gooch: torus");
            ex.write(fig.framebuffer(), "15_toon_outline",
                     "toon bands and Gooch tones, outlined from the derivatives of n.v");
        });
}
