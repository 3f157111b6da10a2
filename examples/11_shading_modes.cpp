// Figure 11: shading modes on a coarse sphere.
//   flat             lighting once per triangle (at its last, "provoking",
//                    vertex): every triangle one colour, the facets show
//   Gouraud          lighting per vertex (the lecture's model), the colours
//                    interpolated across the triangle: smooth, but a
//                    highlight between vertices is lost or smeared, and it
//                    jumps from vertex to vertex as the tessellation changes
//   per-pixel Phong  the normal and eye-space position interpolated, the
//                    lighting evaluated at every pixel: the highlight sits at
//                    the mirror point whatever the tessellation
// The material reflects no red diffusely, so the red channel is the
// specular term alone; the crosshair marks the analytic mirror point.

#include <map>

#include "common.hpp"

using namespace gallery;

namespace {

struct Highlight {
    glm::dvec2 at;  // the brightest red pixel's centre
    double value;   // its red
    double off;     // pixels from the mirror point
};

Highlight highlight(const Figure& fig, int panel, glm::dvec2 mirror) {
    const Peak p = brightest(fig, panel, [](glm::vec4 c) { return double(c.r); });
    const glm::dvec2 at(p.x + 0.5, p.y + 0.5);
    return {at, p.value, glm::length(at - mirror)};
}

}  // namespace

int main(int argc, char** argv) {
    return run(argc, argv, "11 Shading modes on a coarse sphere: flat, Gouraud and per-pixel Phong", [](Example& ex) {
        const Camera camera;
        const float ks = 0.9f;
        const Material blue{.ambient = {0.0f, 0.25f, 0.6f},
                            .diffuse = {0.0f, 0.35f, 0.8f},
                            .specular = glm::vec3(ks),
                            .shininess = 30.0f};
        Light light = point_light({1.2f, 1.9f, 4.0f}, glm::vec3(1.0f));
        light.ambient = glm::vec3(0.15f);
        const glm::dvec3 mirror_world = mirror_point(glm::dvec3(0.0), 1.0, light.position, camera.eye);
        const glm::vec3 mark(1.0f, 0.85f, 0.0f);

        // The coarse sphere in the three modes.
        const int stacks = 12;
        const Mesh coarse = uv_sphere(stacks, 2 * stacks);
        Figure fig(3, 1);
        const Shading modes[3] = {Shading::flat, Shading::gouraud, Shading::phong};
        Pipeline base = lecture_pipeline(camera, fig.aspect());
        base.material = blue;
        base.lights = {light};
        const glm::dvec2 mirror = project(mirror_world, base.view, base.projection, fig.viewport(0));
        for (int i = 0; i < 3; ++i) {
            Pipeline p = base;
            p.options.shading = modes[i];
            fig.draw(i, coarse, p);
            fig.label(i, name_of(modes[i]));
        }
        const Highlight gouraud = highlight(fig, 1, mirror), phong = highlight(fig, 2, mirror);
        ex.say(
            format("uv sphere %d x %d; shininess 30, ks = %.1f; light at (1.2, 1.9, 4); the mirror point "
                   "projects to (%.1f, %.1f)",
                   stacks, 2 * stacks, double(ks), mirror.x, mirror.y));

        // Flat: one colour per triangle, the lighting at its last vertex. Which
        // triangle a pixel belongs to comes from drawing the same triangles
        // again, unlit, each in a colour that encodes its index.
        Figure ids(1, 1);
        {
            Mesh soup;
            for (std::size_t t = 0; t + 2 < coarse.indices.size(); t += 3) {
                const auto id = std::uint32_t(t / 3) + 1;
                const glm::vec3 code(float(id & 0xff) / 255.0f, float((id >> 8) & 0xff) / 255.0f, 0.0f);
                for (int k = 0; k < 3; ++k) {
                    soup.positions.push_back(coarse.positions[coarse.indices[t + std::size_t(k)]]);
                    soup.colours.push_back(code);
                    soup.indices.push_back(std::uint32_t(soup.positions.size() - 1));
                }
            }
            Pipeline p = base;
            p.lighting = false;
            p.options.shading = Shading::flat;
            ids.fill(0, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
            ids.draw(0, soup, p);
        }
        std::map<int, std::pair<glm::vec4, int>> per_triangle;  // first colour seen, pixels differing from it
        double worst_vertex = 0.0;
        for (int y = 0; y < fig.panel_height(); ++y)
            for (int x = 0; x < fig.panel_width(); ++x) {
                const glm::vec4 code = ids.read(0, x, y);
                const int id = int(std::lround(code.r * 255.0f)) + 256 * int(std::lround(code.g * 255.0f));
                if (id == 0) continue;
                const glm::vec4 c = fig.read(0, x, y);
                auto [it, fresh] = per_triangle.try_emplace(id, c, 0);
                if (!fresh && c != it->second.first) ++it->second.second;
                if (fresh) {
                    const std::size_t t = std::size_t(id - 1) * 3;
                    const glm::dvec3 v(coarse.positions[coarse.indices[t + 2]]);  // the provoking vertex: the last
                    const glm::dvec3 n(coarse.normals[coarse.indices[t + 2]]);
                    const glm::dvec3 e = lecture_colour(base.lights, blue, glm::dvec3(0.0), v, n, camera.eye);
                    worst_vertex = std::max(worst_vertex, max_channel_difference(e, c));
                }
            }
        int uneven = 0;
        for (const auto& [id, v] : per_triangle) uneven += v.second != 0;
        ex.check(per_triangle.size() > 100 && uneven == 0,
                 format("flat: each of the %d visible triangles is one colour (%d are not)", int(per_triangle.size()),
                        uneven));
        ex.check(worst_vertex < 1e-5,
                 format("flat: that colour is the formula at the triangle's last vertex (worst %.1e)", worst_vertex));

        // Gouraud cannot be brighter than its brightest vertex: the highlight between vertices is lost.
        double brightest_vertex = 0.0;
        for (std::size_t k = 0; k < coarse.positions.size(); ++k) {
            const glm::dvec3 v(coarse.positions[k]), n(coarse.normals[k]);
            if (glm::dot(n, glm::dvec3(camera.eye) - v) <= 0.0) continue;
            brightest_vertex = std::max(brightest_vertex, lecture_terms(light, blue, v, n, camera.eye).specular.r);
        }
        ex.check(gouraud.value <= brightest_vertex + 1e-5 && gouraud.value < 0.85 * ks,
                 format("Gouraud: the highlight peaks at %.3f, the brightest vertex's specular term (%.3f), short of "
                        "ks Is = %.1f",
                        gouraud.value, brightest_vertex, double(ks)));
        ex.check(phong.value > 0.97 * ks,
                 format("per-pixel Phong: the highlight peaks at %.3f, the formula's ks Is = %.1f", phong.value,
                        double(ks)));
        ex.check(phong.off <= 1.0, format("per-pixel Phong: the peak is %.2f pixels from the mirror point", phong.off));
        ex.check(gouraud.off > 2.0, format("Gouraud: the peak is %.2f pixels from the mirror point", gouraud.off));
        for (int i = 1; i < 3; ++i) draw_crosshair(fig, i, mirror, mark);
        ex.write(fig.framebuffer(), "11_shading_modes", "flat, Gouraud and per-pixel Phong on a 12 x 24 sphere");

        // The highlight against tessellation: Gouraud (top) wanders and fades, per-pixel Phong (bottom) stays.
        const int levels[4] = {8, 12, 16, 32};
        Figure tess(4, 2);
        double gouraud_min = 1.0, gouraud_max = 0.0, gouraud_off_max = 0.0, phong_off_max = 0.0, phong_min = 1.0;
        for (int k = 0; k < 4; ++k) {
            const Mesh m = uv_sphere(levels[k], 2 * levels[k]);
            for (int row = 0; row < 2; ++row) {
                const int i = row * 4 + k;
                Pipeline p = base;
                p.options.shading = row == 0 ? Shading::gouraud : Shading::phong;
                tess.draw(i, m, p);
                const Highlight h = highlight(tess, i, mirror);
                ex.say(format("%s, %d x %d: peak %.3f at %.2f pixels from the mirror point", name_of(p.options.shading),
                              levels[k], 2 * levels[k], h.value, h.off));
                if (row == 0) {
                    gouraud_min = std::min(gouraud_min, h.value);
                    gouraud_max = std::max(gouraud_max, h.value);
                    gouraud_off_max = std::max(gouraud_off_max, h.off);
                } else if (levels[k] >= 12) {
                    phong_off_max = std::max(phong_off_max, h.off);
                    phong_min = std::min(phong_min, h.value);
                }
                tess.label(i, format("%s, %d x %d", row == 0 ? "Gouraud" : "Phong", levels[k], 2 * levels[k]));
                draw_crosshair(tess, i, mirror, mark);
            }
        }
        ex.check(gouraud_max - gouraud_min > 0.15,
                 format("Gouraud: the highlight fades and returns with tessellation (peak %.3f .. %.3f)", gouraud_min,
                        gouraud_max));
        ex.check(gouraud_off_max > 3.0,
                 format("Gouraud: the highlight wanders, up to %.1f pixels from the mirror point", gouraud_off_max));
        ex.check(phong_off_max <= 1.0 && phong_min > 0.97 * ks,
                 format("per-pixel Phong from 12 x 24 on: the peak within %.2f pixels of the mirror point, at least "
                        "%.3f bright",
                        phong_off_max, phong_min));
        ex.write(tess.framebuffer(), "11_highlight_vs_tessellation",
                 "the highlight at 8, 12, 16, 32 stacks: Gouraud wanders, Phong stays");
    });
}
