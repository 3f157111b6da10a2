// Figure 7: kinds of light source, on a matte floor with a shiny sphere.
//   point        light from one position in all directions, falling off
//                with distance (here 1 / (1 + 0.25 d^2)) and with l.n
//   directional  from one direction, as from the sun: the floor is uniform
//   spot         a point light limited to a cone (the cutoff angle), its
//                intensity cos^exponent of the angle from the axis
//   area         a rectangle, sampled as a grid of point lights each with
//                1 / samples of the intensity: softer falloff, and a highlight
//                the shape of the rectangle
// Usage: 07_light_sources [out_dir] [area light samples per side, default 8]

#include <cstdlib>
#include <stdexcept>

#include "common.hpp"

using namespace gallery;

namespace {

struct Marker {
    glm::vec3 at;
    bool rectangle = false;
};

}  // namespace

int main(int argc, char** argv) {
    const int area_samples = argc > 2 ? std::max(1, std::atoi(argv[2])) : 8;
    return run(
        argc, argv, "07 Light sources: point, directional, spot (cutoff, exponent) and an area light",
        [&](Example& ex) {
            Figure fig(3, 2);
            Camera camera;
            camera.eye = {0.0f, 4.2f, 7.0f};
            camera.target = {0.0f, 0.4f, -0.6f};
            const Pipeline base = lecture_pipeline(camera, fig.aspect());
            const Mesh floor = floor_grid(4.0f, 8);
            const Mesh ball = lecture_sphere(0.5);
            const glm::vec3 ball_at{1.0f, 0.5f, 0.8f};
            const Mesh bulb = uv_sphere(8, 16, 0.06);
            const Material floor_material{.ambient = {0.75f, 0.75f, 0.7f}, .diffuse = {0.75f, 0.75f, 0.7f}};
            const Material ball_material{.ambient = {0.7f, 0.7f, 0.75f},
                                         .diffuse = {0.7f, 0.7f, 0.75f},
                                         .specular = glm::vec3(0.8f),
                                         .shininess = 30.0f};
            const Material glow{
                .ambient = glm::vec3(0.0f), .diffuse = glm::vec3(0.0f), .emission = {1.0f, 1.0f, 0.85f}};

            const glm::vec3 white(1.6f), ambient(0.05f);
            const Attenuation falloff{1.0f, 0.0f, 0.25f};
            const glm::vec3 above{0.0f, 1.5f, 0.0f}, spot_at{0.0f, 3.0f, 0.0f};
            const float cutoff = 30.0f, exponent = 20.0f;
            const glm::vec3 rect_u{3.0f, 0.0f, 0.0f}, rect_v{0.0f, 0.0f, 2.0f};
            const auto with_ambient = [&](Light l) {
                l.ambient = ambient;
                return l;
            };
            struct Setup {
                std::string name;
                std::vector<Light> lights;
                std::vector<Marker> markers;
            };
            const Setup setups[6] = {
                {"point", {with_ambient(point_light(above, white, falloff))}, {{above}}},
                {"directional", {with_ambient(directional_light({0.4f, 1.0f, 0.3f}, glm::vec3(1.0f)))}, {}},
                {format("spot: cutoff %.0f", double(cutoff)),
                 {with_ambient(spot_light(spot_at, {0, -1, 0}, cutoff, 0.0f, white, falloff))},
                 {{spot_at}}},
                {format("spot: cutoff %.0f, exponent %.0f", double(cutoff), double(exponent)),
                 {with_ambient(spot_light(spot_at, {0, -1, 0}, cutoff, exponent, white, falloff))},
                 {{spot_at}}},
                {"area: 2 x 2 samples", area_light(above, rect_u, rect_v, 2, white, ambient, falloff), {{above, true}}},
                {format("area: %d x %d samples", area_samples, area_samples),
                 area_light(above, rect_u, rect_v, area_samples, white, ambient, falloff),
                 {{above, true}}},
            };

            for (int i = 0; i < 6; ++i) {
                Pipeline p = base;
                p.lights = setups[i].lights;
                p.material = floor_material;
                fig.draw(i, floor, p);
                p.material = ball_material;
                p.model = translation(ball_at);
                fig.draw(i, ball, p);
                p.material = glow;
                p.options.cull = CullMode::none;
                for (const Marker& m : setups[i].markers) {
                    if (m.rectangle) {  // the rectangle's outline, and a dot at every sample
                        const glm::vec3 c[4] = {
                            m.at - 0.5f * rect_u - 0.5f * rect_v, m.at + 0.5f * rect_u - 0.5f * rect_v,
                            m.at + 0.5f * rect_u + 0.5f * rect_v, m.at - 0.5f * rect_u + 0.5f * rect_v};
                        p.model = glm::mat4(1.0f);
                        for (int k = 0; k < 4; ++k) {
                            const glm::vec3 a = c[k], b = c[(k + 1) % 4];
                            // A strip facing the camera, so that it stays visible however it is foreshortened.
                            const glm::vec3 side =
                                0.02f * glm::normalize(glm::cross(b - a, camera.eye - 0.5f * (a + b)));
                            fig.draw(i, quad(a - side, b - side, b + side, a + side), p);
                        }
                        for (const Light& l : setups[i].lights) {
                            p.model = translation(glm::vec3(l.position)) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
                            fig.draw(i, bulb, p);
                        }
                    } else {
                        p.model = translation(m.at);
                        fig.draw(i, bulb, p);
                    }
                }
                fig.label(i, setups[i].name);
            }
            ex.say(
                format("floor y = 0, matte; lights at height 1.5 (spots at 3, pointing down) with attenuation "
                       "1 / (1 + 0.25 d^2), intensity 1.6; area light 3 x 2, %d x %d samples in the last panel",
                       area_samples, area_samples));

            // What a floor pixel shows, unless the ball or a marker is in front of it.
            const auto floor_point = [&](int panel, int x, int y) -> std::optional<glm::dvec3> {
                const Ray r = pixel_ray(base.view, base.projection, fig.viewport(panel), x, y);
                const auto f = hit_plane(r, glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0));
                if (!f || std::abs(f->position.x) > 3.9 || std::abs(f->position.z) > 3.9) return std::nullopt;
                if (hit_sphere(r, glm::dvec3(ball_at), 0.52)) return std::nullopt;
                for (const Marker& m : setups[panel].markers) {
                    if (!m.rectangle && hit_sphere(r, glm::dvec3(m.at), 0.1)) return std::nullopt;
                    if (m.rectangle) {  // the outline and the dots
                        const auto q = hit_plane(r, glm::dvec3(m.at), glm::dvec3(0.0, 1.0, 0.0));
                        const double hu = 0.5 * glm::length(rect_u), hv = 0.5 * glm::length(rect_v);
                        const double du = q ? std::abs(q->position.x - m.at.x) : 0.0,
                                     dv = q ? std::abs(q->position.z - m.at.z) : 0.0;
                        if (q && du < hu + 0.05 && dv < hv + 0.05 && (du > hu - 0.05 || dv > hv - 0.05))
                            return std::nullopt;
                        for (const Light& l : setups[panel].lights)
                            if (hit_sphere(r, glm::dvec3(l.position), 0.05)) return std::nullopt;
                    }
                }
                return f->position;
            };
            // The pixel showing floor point `at` (which must not be hidden).
            const auto floor_pixel = [&](int panel, glm::dvec3 at) {
                const glm::dvec2 px = project(at, base.view, base.projection, fig.viewport(panel));
                if (!floor_point(panel, int(px.x), int(px.y))) throw std::logic_error("floor point is hidden");
                return fig.read(panel, int(px.x), int(px.y));
            };
            const auto floor_visible = [&](int panel, glm::dvec3 at) {
                const glm::dvec2 px = project(at, base.view, base.projection, fig.viewport(panel));
                return floor_point(panel, int(px.x), int(px.y)).has_value();
            };
            const glm::dvec3 up(0.0, 1.0, 0.0);
            double uniform_lo = 1.0, uniform_hi = 0.0;
            for (int i = 0; i < 6; ++i) {
                double worst = 0.0;
                int samples = 0;
                for (int y = 3; y < fig.panel_height(); y += 7)
                    for (int x = 3; x < fig.panel_width(); x += 7) {
                        const auto at = floor_point(i, x, y);
                        if (!at) continue;
                        const glm::dvec3 e =
                            lecture_colour(setups[i].lights, floor_material, glm::dvec3(0.0), *at, up, camera.eye);
                        const glm::vec4 c = fig.read(i, x, y);
                        worst = std::max(worst, max_channel_difference(e, c));
                        ++samples;
                        if (i == 1)
                            uniform_lo = std::min(uniform_lo, double(c.g)),
                            uniform_hi = std::max(uniform_hi, double(c.g));
                    }
                ex.check(samples > 500 && worst < 2.0 / 255.0,
                         format("%s: %d floor pixels match the lecture's formula for this light (worst %.4f)",
                                setups[i].name.c_str(), samples, worst));
            }
            ex.check(uniform_hi - uniform_lo < 1e-5,
                     format("directional: the floor is uniform (l.n the same everywhere): %.4f .. %.4f", uniform_lo,
                            uniform_hi));

            // The spot's cone on the floor: radius h tan(cutoff).
            const double cone = spot_at.y * std::tan(cutoff * pi / 180.0);
            const double outside_value = double(floor_material.ambient.g * ambient.g);
            bool sharp = true;
            int directions = 0;
            for (int k = 0; k < 8; ++k) {
                const double a = 2.0 * pi * (k + 0.5) / 8;
                const glm::dvec3 dir(std::cos(a), 0.0, std::sin(a));
                if (!floor_visible(2, 0.9 * cone * dir) || !floor_visible(2, 1.1 * cone * dir))
                    continue;  // behind the ball
                const glm::vec4 in = floor_pixel(2, 0.9 * cone * dir), out = floor_pixel(2, 1.1 * cone * dir);
                sharp = sharp && in.g > outside_value + 0.1 && std::abs(out.g - outside_value) < 1e-5;
                ++directions;
            }
            sharp = sharp && directions >= 6;
            ex.check(sharp, format("spot: lit inside the cone (floor radius 3 tan 30 = %.2f), ambient only (%.4f) "
                                   "just outside",
                                   cone, outside_value));
            const glm::dvec3 half_way = 0.5 * cone * glm::dvec3(-1.0, 0.0, 0.0);
            const double angle = std::atan(0.5 * cone / spot_at.y);
            const double ratio =
                (floor_pixel(3, half_way).g - outside_value) / (floor_pixel(2, half_way).g - outside_value);
            ex.check(std::abs(ratio - std::pow(std::cos(angle), exponent)) < 0.02,
                     format("spot exponent: half way out (%.1f degrees off the axis) the light is cos^20 = %.3f of the "
                            "plain spot's (%.3f)",
                            angle * 180.0 / pi, std::pow(std::cos(angle), exponent), ratio));

            // The area light against the point light at its centre: the same total far away, softer close by.
            const glm::dvec3 centre(0.0), near(-1.5, 0.0, 0.0), far(-3.5, 0.0, -3.5);
            const double point_c = floor_pixel(0, centre).g, point_n = floor_pixel(0, near).g;
            const double area_c = floor_pixel(5, centre).g, area_n = floor_pixel(5, near).g;
            const double point_f = floor_pixel(0, far).g, area_f = floor_pixel(5, far).g;
            ex.check(std::abs(area_f - point_f) < 0.05 * point_f,
                     format("area: far from the light it is as bright as the point light (%.4f against %.4f)", area_f,
                            point_f));
            ex.check(area_n / area_c > point_n / point_c + 0.05,
                     format("area: softer falloff: 1.5 from the centre the floor keeps %.0f%% of its brightness under "
                            "the area light, %.0f%% under the point light",
                            100.0 * area_n / area_c, 100.0 * point_n / point_c));
            ex.write(fig.framebuffer(), "07_light_sources", "point, directional, spot (cutoff, exponent), area lights");
        });
}
