// Figure 5: the specular exponent. The highlight term ks Is max(r.v, 0)^a
// falls off with the angle between the mirror direction r and the direction
// to the eye v; the larger the shininess a, the faster, and the smaller and
// sharper the highlight. The curves cos^a over -90..90 degrees, then spheres
// with shininess 10, 30, 90 and 270.

#include "common.hpp"

using namespace gallery;

int main(int argc, char** argv) {
    return run(
        argc, argv, "05 Specular falloff: cos^a for a = 1, 10, 30, 90, 270, and spheres of growing shininess",
        [](Example& ex) {
            // The curves.
            Figure plot_fig(1, 1, 480, 300);
            Plot plot(plot_fig, 0, -90.0, 90.0, 0.0, 1.05);
            plot.axes({-90, -60, -30, 0, 30, 60, 90}, {0.0, 0.25, 0.5, 0.75, 1.0}, "%.0f", "%.2f",
                      "angle between r and v (degrees)");
            const double exponents[5] = {1, 10, 30, 90, 270};
            const glm::vec3 colours[5] = {
                {0.1f, 0.1f, 0.1f}, {0.15f, 0.35f, 0.9f}, {0.1f, 0.6f, 0.2f}, {0.9f, 0.5f, 0.0f}, {0.85f, 0.1f, 0.1f}};
            for (int k = 0; k < 5; ++k) {
                const double a = exponents[k];
                plot.curve([a](double deg) { return std::pow(std::max(std::cos(deg * pi / 180.0), 0.0), a); },
                           colours[k], 2.0, 1800);
                plot.legend(372, 26 + 16 * k, format("cos^%.0f", a), colours[k]);
            }
            plot_fig.label(0, "specular falloff max(r.v, 0)^a = max(cos angle, 0)^a");
            // Each curve is at half height where cos^a = 1/2, at +-acos(2^(-1/a)).
            for (int k = 0; k < 5; ++k) {
                const double half = std::acos(std::pow(0.5, 1.0 / exponents[k])) * 180.0 / pi;
                bool found = true;
                for (double deg : {-half, half}) {
                    const glm::dvec2 c = plot.to_pixel(deg, 0.5);
                    bool here = false;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx)
                            here = here || glm::vec3(plot_fig.read(0, int(c.x) + dx, int(c.y) + dy)) == colours[k];
                    found = found && here;
                }
                ex.check(found, format("the curve cos^%.0f is at half height at +-%.1f degrees = acos(2^(-1/a))",
                                       exponents[k], half));
            }
            ex.write(plot_fig.framebuffer(), "05_specular_curves", "cos^a for a = 1, 10, 30, 90, 270");

            // The spheres. The red channel holds the specular term alone: the
            // material reflects no red diffusely or ambiently.
            Figure fig(4, 1);
            const Camera camera;
            const Mesh sphere = lecture_sphere();
            Light light = point_light({1.0f, 1.5f, 5.0f}, glm::vec3(1.0f));
            light.ambient = glm::vec3(1.0f);
            const float shininess[4] = {10.0f, 30.0f, 90.0f, 270.0f};
            const float ks = 0.9f;
            int area[4] = {0, 0, 0, 0}, expected_area[4] = {0, 0, 0, 0};
            const Pipeline view = lecture_pipeline(camera, fig.aspect());
            for (int i = 0; i < 4; ++i) {
                Pipeline p = view;
                p.material = {{0.0f, 0.05f, 0.15f}, {0.0f, 0.25f, 0.6f}, glm::vec3(ks), glm::vec3(0.0f), shininess[i]};
                p.lights = {light};
                fig.draw(i, sphere, p);
                fig.label(i, format("shininess %.0f", double(shininess[i])));
                // The highlight: where the specular term is at least half its peak ks Is.
                area[i] = count_pixels(fig, i, [&](glm::vec4 c) { return c.r >= 0.5f * ks; });
                for (int y = 0; y < fig.panel_height(); ++y)
                    for (int x = 0; x < fig.panel_width(); ++x) {
                        const auto s = hit_sphere(pixel_ray(view.view, view.projection, fig.viewport(i), x, y),
                                                  glm::dvec3(0.0), 1.0);
                        if (s &&
                            lecture_terms(light, p.material, s->position, s->normal, camera.eye).specular.r >= 0.5 * ks)
                            ++expected_area[i];
                    }
                const Peak peak = brightest(fig, i, [](glm::vec4 c) { return double(c.r); });
                ex.check(std::abs(peak.value - ks) < 0.01 * ks,
                         format("shininess %.0f: the highlight peaks at ks Is = %.2f (%.4f)", double(shininess[i]),
                                double(ks), peak.value));
                ex.check(std::abs(area[i] - expected_area[i]) <= 0.03 * expected_area[i] + 3,
                         format("shininess %.0f: the highlight (specular >= ks Is / 2) covers %d pixels, the formula's "
                                "%d",
                                double(shininess[i]), area[i], expected_area[i]));
            }
            ex.say("red = the specular term alone (ks = 0.9 white, kd and ka without red); point light at (1, 1.5, 5)");
            ex.check(area[0] > area[1] && area[1] > area[2] && area[2] > area[3] && area[3] > 0,
                     format("the highlight shrinks as shininess grows: %d > %d > %d > %d pixels", area[0], area[1],
                            area[2], area[3]));
            ex.write(fig.framebuffer(), "05_specular_spheres",
                     "shininess 10, 30, 90, 270: smaller, sharper highlights");
        });
}
