// Figure 18: faking a global effect, shadows, by a shadow map (Williams
// 1978), a user program (README, "User programs" and "Textures"). A
// rasterizer sees one triangle at a time, so whether a point sees the light
// is answered by a second rendering: first the scene drawn from the light,
// keeping only its depth buffer (the depth pass, into a 128 x 128 RGBA32F
// texture); then, lighting a fragment, its depth seen from the light is
// compared with the depth stored in the map there: farther means something
// nearer the light is in the way. Panels: the depth map; the scene without
// shadows; one comparison per fragment (a hard shadow, the map's texels
// showing as stairs along its edge); percentage-closer filtering (Reeves et
// al. 1987: the comparisons of 4 x 4 neighbouring texels averaged, a
// penumbra of about four texels).

#include "common.hpp"

struct ShadowUniforms {
    glm::mat4 mvp, model, light_mvp;  // light_mvp: the light's projection x view x model
    glm::mat3 normal_matrix;
    glm::vec3 light_position;    // world space, a point light
    glm::vec3 ambient, diffuse;  // ka Ia and kd Id
    const scanrast::Texture* shadow_map = nullptr;
    scanrast::Sampler sampler;
    int map_size = 1;
    float z_near = 1.0f, z_far = 10.0f;  // the light's projection
    float texel_angle = 0.0f;            // a map texel's width per unit of distance along the light's axis
    int taps = 0;                        // 0: no shadow; n: n x n comparisons
    float bias = 0.0f;                   // world units along the light's axis
};

#define SCANRAST_PROGRAM Shadowed
#define SCANRAST_PROGRAM_FILE "programs/shadowed.hpp"
#include <scanrast/program_passes.hpp>

using namespace gallery;

namespace {

constexpr int map_size = 128;
constexpr float light_fov = 60.0f, light_near = 1.0f, light_far = 12.0f;
const glm::dvec3 sphere_centre{0.0, 0.9, 0.0};
constexpr double sphere_radius = 0.6;
const glm::dvec3 light_position{-2.5, 3.5, 0.5};
const glm::vec3 sphere_colour{0.85f, 0.35f, 0.25f}, floor_colour{0.8f, 0.78f, 0.72f};
constexpr float ambient_fraction = 0.2f;  // Ia = 0.2, Id = 1 (white)

}  // namespace

int main(int argc, char** argv) {
    return run(
        argc, argv, "18 Shadow map: a depth pass from the light, hard shadows and percentage-closer filtering",
        [](Example& ex) {
            const Camera camera{.eye = {0.0f, 2.6f, 5.0f}, .target = {0.0f, 0.3f, 0.0f}};
            const glm::vec3 light(light_position);
            const glm::mat4 light_view = glm::lookAt(light, glm::vec3(0.3f, 0.0f, 0.0f), glm::vec3(0, 1, 0));
            const glm::mat4 light_projection = glm::perspective(glm::radians(light_fov), 1.0f, light_near, light_far);
            const float texel_angle = 2.0f * std::tan(glm::radians(light_fov) / 2.0f) / float(map_size);

            const Mesh sphere = lecture_sphere();
            const Mesh ground = floor_grid(3.0f, 1);
            const glm::mat4 sphere_model =
                glm::mat4(glm::scale(glm::translate(glm::dmat4(1.0), sphere_centre), glm::dvec3(sphere_radius)));
            const glm::mat4 floor_model(1.0f);

            // The depth pass: the scene from the light, the built-in pipeline unlit (only depth is kept).
            Framebuffer depth_pass(map_size, map_size);
            depth_pass.clear({0, 0, 0, 1}, 1.0f);
            for (const auto& [mesh, model] : {std::pair{&sphere, sphere_model}, std::pair{&ground, floor_model}}) {
                Pipeline p;
                p.model = model;
                p.view = light_view;
                p.projection = light_projection;
                p.lighting = false;
                p.options.cull = CullMode::none;
                draw(depth_pass, *mesh, p);
            }
            std::vector<glm::vec4> depth_texels;  // texel row j = window row j (t = 0 at the bottom)
            for (int y = 0; y < map_size; ++y)
                for (int x = 0; x < map_size; ++x) depth_texels.emplace_back(glm::vec4(depth_pass.depth(x, y)));
            const Texture shadow_map(map_size, map_size, depth_texels, {.mipmaps = false});
            // Nearest, and outside the map the border: depth 1, the far plane, nothing in the way.
            const Sampler sampler{.min_filter = Filter::nearest,
                                  .mag_filter = Filter::nearest,
                                  .wrap_s = Wrap::clamp_to_border,
                                  .wrap_t = Wrap::clamp_to_border,
                                  .border_colour = glm::vec4(1.0f)};
            ex.say(
                format("point light at (%.1f, %.1f, %.1f); the map %d x %d, %.0f degrees, a texel %.3f units wide at "
                       "the sphere",
                       light.x, light.y, light.z, map_size, map_size, light_fov,
                       texel_angle * glm::length(glm::dvec3(light) - sphere_centre)));

            Figure fig(2, 2, 320, 240), ref(2, 2, 320, 240);  // ref: panels 2 and 3 drawn by Path::reference
            const glm::mat4 view = camera.view(), projection = camera.projection(fig.aspect());
            const int taps[4] = {0, 0, 1, 4};
            const auto uniforms = [&](const glm::mat4& model, glm::vec3 colour, int n) {
                ShadowUniforms u;
                u.model = model;
                u.mvp = projection * view * model;
                u.light_mvp = light_projection * light_view * model;
                u.normal_matrix = glm::transpose(glm::inverse(glm::mat3(model)));
                u.light_position = light;
                u.ambient = ambient_fraction * colour, u.diffuse = colour;
                u.shadow_map = &shadow_map, u.sampler = sampler, u.map_size = map_size;
                u.z_near = light_near, u.z_far = light_far, u.texel_angle = texel_angle;
                u.taps = n, u.bias = 0.02f;
                return u;
            };
            for (int i = 1; i < 4; ++i)
                for (Figure* f : {&fig, &ref}) {
                    if (f == &ref && i == 1) continue;
                    f->fill(i, glm::vec4(0.12f, 0.13f, 0.16f, 1.0f));
                    Options o;
                    o.viewport = f->viewport(i);
                    o.path = f == &fig ? Path::fast : Path::reference;
                    draw(f->framebuffer(), ground, uniforms(floor_model, floor_colour, taps[i]), o);
                    draw(f->framebuffer(), sphere, uniforms(sphere_model, sphere_colour, taps[i]), o);
                }
            // Panel 0: the depth map, as the light's distance (near white, far dark), nearest, enlarged.
            {
                fig.fill(0, glm::vec4(paper, 1.0f));
                const int side = fig.panel_height(), ox = (fig.panel_width() - side) / 2;
                for (int y = 0; y < side; ++y)
                    for (int x = 0; x < side; ++x) {
                        const float z = shadow_map.texel(0, x * map_size / side, y * map_size / side).r;
                        const float d = 2.0f * light_far * light_near /
                                        (light_far + light_near - (2.0f * z - 1.0f) * (light_far - light_near));
                        const float g = std::clamp(1.0f - (d - 2.5f) / 4.0f, 0.0f, 1.0f);
                        store_colour(fig.framebuffer().colour(fig.viewport(0).x + ox + x, fig.viewport(0).y + y),
                                     glm::vec4(g, g, g, 1.0f));
                    }
            }

            // The expected picture on the floor, in double: Q lit by ka Ia + kd Id max(n.l, 0) unless the segment
            // from Q to the light meets the sphere, i.e. the line's distance from the sphere's centre, minus the
            // radius (`clearance`), is negative. The visibility a pixel shows is read back as
            // V = (c - ambient) / (lit - ambient), in luminance.
            struct FloorPixel {
                bool seen = false;  // the pixel's ray meets the floor before the sphere, away from the floor's edges
                double clearance = 0.0, lit = 0.0, dark = 0.0;
                glm::dvec3 lit_colour{0.0}, dark_colour{0.0};
            };
            const int w = fig.panel_width(), h = fig.panel_height();
            std::vector<FloorPixel> floor(std::size_t(w * h));
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const Ray ray = pixel_ray(view, projection, fig.viewport(1), x, y);
                    const auto q = hit_plane(ray, glm::dvec3(0.0), glm::dvec3(0, 1, 0));
                    if (!q || std::abs(q->position.x) > 2.95 || std::abs(q->position.z) > 2.95) continue;
                    // A little larger: the pixels along the mesh's silhouette count as the sphere's.
                    const auto s = hit_sphere(ray, sphere_centre, sphere_radius + 0.01);
                    if (s && glm::length(s->position - ray.origin) < glm::length(q->position - ray.origin)) continue;
                    FloorPixel& f = floor[std::size_t(y * w + x)];
                    f.seen = true;
                    const glm::dvec3 to_light = light_position - q->position, dir = glm::normalize(to_light);
                    const glm::dvec3 oc = sphere_centre - q->position;
                    f.clearance = glm::length(oc - glm::dot(oc, dir) * dir) - sphere_radius;
                    const double ln = std::max(dir.y, 0.0);
                    f.dark_colour = double(ambient_fraction) * glm::dvec3(floor_colour);
                    f.lit_colour = f.dark_colour + glm::dvec3(floor_colour) * ln;
                    f.dark = luminance(glm::vec4(glm::vec3(f.dark_colour), 1));
                    f.lit = luminance(glm::vec4(glm::vec3(f.lit_colour), 1));
                }
            const auto pixel = [&](int x, int y) -> const FloorPixel& { return floor[std::size_t(y * w + x)]; };
            const auto visibility = [&](int panel, int x, int y) {
                const FloorPixel& f = pixel(x, y);
                return (luminance(fig.read(panel, x, y)) - f.dark) / (f.lit - f.dark);
            };
            const double texel_at_sphere = texel_angle * glm::length(light_position - sphere_centre);

            // Without shadows the floor is lit everywhere: the formula, at every floor pixel.
            {
                int n = 0;
                double worst = 0.0;
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x)
                        if (pixel(x, y).seen) {
                            ++n;
                            worst = std::max(worst, max_channel_difference(pixel(x, y).lit_colour, fig.read(1, x, y)));
                        }
                ex.check(n > 20000 && worst <= 2.0 / 255.0,
                         format("no shadow: the %d floor pixels are ka Ia + kd Id max(n.l, 0) (worst %.4f)", n, worst));
            }

            // The shadow's centre: the ray from the light through the sphere's centre, met with the floor.
            const glm::dvec3 centre = light_position + (sphere_centre - light_position) *
                                                           (light_position.y / (light_position.y - sphere_centre.y));
            const glm::dvec2 cpx = project(centre, view, projection, fig.viewport(1));
            const int cx = int(cpx.x), cy = int(cpx.y);
            // Far from it: a floor point the light sees over a long way round the sphere.
            const glm::dvec3 away{-2.0, 0.0, 1.8};
            const glm::dvec2 apx = project(away, view, projection, fig.viewport(1));
            const int ax = int(apx.x), ay = int(apx.y);
            ex.check(
                fig.contains(cpx, 2) && pixel(cx, cy).seen && fig.contains(apx, 2) && pixel(ax, ay).seen &&
                    pixel(ax, ay).clearance > 0.5,
                format("the shadow's centre (%.2f, 0, %.2f), under the sphere as the light sees it, is on screen at "
                       "(%d, %d), a lit floor point (%.1f, 0, %.1f) at (%d, %d)",
                       centre.x, centre.z, cx, cy, away.x, away.z, ax, ay));
            {
                const double lit_there = max_channel_difference(pixel(cx, cy).lit_colour, fig.read(1, cx, cy));
                const double hard = max_channel_difference(pixel(cx, cy).dark_colour, fig.read(2, cx, cy));
                const double pcf = max_channel_difference(pixel(cx, cy).dark_colour, fig.read(3, cx, cy));
                double away_worst = 0.0;
                for (int p = 1; p < 4; ++p)
                    away_worst =
                        std::max(away_worst, max_channel_difference(pixel(ax, ay).lit_colour, fig.read(p, ax, ay)));
                ex.check(
                    lit_there <= 2.0 / 255.0 && hard <= 2.0 / 255.0 && pcf <= 2.0 / 255.0,
                    format("at the shadow's centre the floor is lit without shadows (off by %.4f) and ambient only, "
                           "ka Ia, with one tap (%.4f) and with PCF (%.4f)",
                           lit_there, hard, pcf));
                ex.check(away_worst <= 2.0 / 255.0,
                         format("the far point is fully lit in all three (worst %.4f)", away_worst));
            }

            // One tap: V is 0 or 1, and it is the exact shadow's away from its edge (by two map texels at the
            // sphere: the map samples the sphere's outline that coarsely). PCF: the same away from the edge by
            // the taps' reach, and in between a penumbra of intermediate values.
            {
                int hard_between = 0, hard_wrong = 0, hard_sure = 0, pcf_between = 0, pcf_wrong = 0, pcf_sure = 0;
                int hard_umbra = 0;
                double pcf_most_between = 0.0;
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const FloorPixel& f = pixel(x, y);
                        if (!f.seen || f.lit - f.dark < 0.1) continue;
                        const double vh = visibility(2, x, y), vp = visibility(3, x, y);
                        const bool hard_binary = std::abs(vh) < 0.02 || std::abs(vh - 1.0) < 0.02;
                        hard_between += !hard_binary;
                        if (std::abs(f.clearance) > 2.0 * texel_at_sphere) {
                            ++hard_sure;
                            hard_wrong += std::abs(vh - (f.clearance > 0.0 ? 1.0 : 0.0)) > 0.02;
                            hard_umbra += f.clearance < 0.0;
                        }
                        if (std::abs(f.clearance) > 4.0 * texel_at_sphere) {
                            ++pcf_sure;
                            pcf_wrong += std::abs(vp - (f.clearance > 0.0 ? 1.0 : 0.0)) > 0.02;
                        }
                        if (vp > 0.1 && vp < 0.9) {
                            ++pcf_between;
                            pcf_most_between = std::max(pcf_most_between, std::abs(f.clearance) / texel_at_sphere);
                        }
                    }
                ex.check(
                    hard_umbra > 1000 && hard_wrong == 0 && hard_between == 0,
                    format("one tap: every floor pixel is lit or in shadow, none between (%d); at the %d pixels more "
                           "than two map texels from the exact shadow's edge (%d of them in shadow) it is the exact "
                           "shadow (%d wrong)",
                           hard_between, hard_sure, hard_umbra, hard_wrong));
                ex.check(
                    pcf_between > 300 && pcf_wrong == 0,
                    format("4 x 4 PCF: %d floor pixels in a penumbra of 0.1 < V < 0.9 (all within %.1f map texels of "
                           "the edge); at the %d pixels farther than four it is the exact shadow (%d wrong)",
                           pcf_between, pcf_most_between, pcf_sure, pcf_wrong));
            }

            // The fast path against the reference (panels 2 and 3): the same pixels, the same comparisons but
            // where float rounding moves a fragment across a map texel's edge or the bias.
            {
                const PanelComparison c = compare_panels(fig, ref, 2, 4, w, h);
                ex.check(
                    c.covered > 50000 && c.coverage_differs == 0 && c.off * 1000 <= c.covered,
                    format("fast path against Path::reference (one tap and PCF): %d pixels covered, %d by one only; "
                           "%d differ by more than 1/255 (worst %.3f)",
                           c.covered, c.coverage_differs, c.off, c.worst));
            }

            draw_crosshair(fig, 2, cpx, glm::vec3(0.2f, 0.9f, 1.0f));
            draw_crosshair(fig, 3, cpx, glm::vec3(0.2f, 0.9f, 1.0f));
            fig.label(0, format("depth from the light, %d x %d", map_size, map_size));
            fig.label(1, "no shadow");
            fig.label(2, "shadow map, 1 tap: hard");
            fig.label(3, "percentage-closer filtering, 4 x 4");
            ex.write(fig.framebuffer(), "18_shadow_map",
                     "shadow map: the light's depth, no shadow, one comparison, percentage-closer filtering");
        });
}
