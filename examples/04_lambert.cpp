// Figure 4: Lambert's cosine law. A matte surface reflects light equally in
// all directions, with an intensity proportional to the cosine of the angle
// between the direction to the light l and the normal n: kd Id max(l.n, 0).
// Left, the law as a curve, with the pixels of the sphere on the right
// plotted over it (their angle computed from the exact sphere).

#include "common.hpp"

using namespace gallery;

int main(int argc, char** argv) {
    return run(
        argc, argv, "04 Lambert's law: diffuse intensity against the angle between l and n, and the lit sphere",
        [](Example& ex) {
            Figure fig(2, 1, 320, 256);
            const Camera camera;
            const Mesh sphere = lecture_sphere();
            const Material matte{.ambient = glm::vec3(0.0f), .diffuse = glm::vec3(1.0f), .specular = glm::vec3(0.0f)};
            const glm::vec3 towards_light = glm::normalize(glm::vec3(1.0f, 0.6f, 0.8f));
            Pipeline p = lecture_pipeline(camera, fig.aspect());
            p.material = matte;
            p.lights = {directional_light(towards_light, glm::vec3(1.0f))};
            fig.fill(1, {0.15f, 0.15f, 0.2f, 1.0f});  // so that the unlit half shows
            fig.draw(1, sphere, p);
            fig.label(1, "kd = Id = 1, directional light");
            ex.say(
                "right: a white matte sphere (kd = 1, no ambient, no specular) under a directional light from "
                "(1, 0.6, 0.8)");

            // The plot: the law, and the sphere's pixels measured against it.
            Plot plot(fig, 0, 0.0, 180.0, 0.0, 1.05);
            plot.axes({0, 30, 60, 90, 120, 150, 180}, {0.0, 0.25, 0.5, 0.75, 1.0}, "%.0f", "%.2f",
                      "angle between l and n (degrees)");
            const glm::vec3 curve_colour(0.85f, 0.2f, 0.1f), sample_colour(0.2f, 0.4f, 0.9f);
            const int w = fig.panel_width(), h = fig.panel_height();
            int samples = 0;
            double worst = 0.0;
            for (int y = 3; y < h; y += 9)
                for (int x = 3; x < w; x += 9) {
                    const auto s =
                        hit_sphere(pixel_ray(p.view, p.projection, fig.viewport(1), x, y), glm::dvec3(0.0), 1.0);
                    if (!s || glm::dot(s->normal, glm::normalize(glm::dvec3(camera.eye) - s->position)) < 0.2) continue;
                    const double angle = std::acos(glm::dot(s->normal, glm::dvec3(towards_light))) * 180.0 / pi;
                    const double measured = fig.read(1, x, y).r;
                    plot.marker(angle, measured, sample_colour, 5.0);
                    worst = std::max(worst, std::abs(measured - std::max(std::cos(angle * pi / 180.0), 0.0)));
                    ++samples;
                }
            plot.curve([](double deg) { return std::max(std::cos(deg * pi / 180.0), 0.0); }, curve_colour, 1.5);
            plot.legend(130, 40, "max(cos angle, 0)", curve_colour);
            plot.legend(130, 56, "pixels of the sphere", sample_colour);
            fig.label(0, "diffuse intensity = max(l.n, 0)");

            ex.check(samples > 400 && worst < 2.0 / 255.0,
                     format("%d pixels of the sphere lie on the curve: intensity = max(cos angle, 0) within %.4f",
                            samples, worst));
            // The curve is drawn where the formula puts it, and nowhere else.
            const auto curve_near = [&](double deg, double value) {
                const glm::dvec2 c = plot.to_pixel(deg, value);
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                        if (glm::vec3(fig.read(0, int(c.x) + dx, int(c.y) + dy)) == curve_colour) return true;
                return false;
            };
            bool on = true, off = false;
            for (double deg : {0.0, 30.0, 60.0, 75.0, 90.0, 120.0, 170.0}) {
                on = on && curve_near(deg, std::max(std::cos(deg * pi / 180.0), 0.0));
                off = off || curve_near(deg, std::max(std::cos(deg * pi / 180.0), 0.0) + 0.08);
            }
            ex.check(on && !off,
                     "the plotted curve passes through (angle, max(cos angle, 0)) at 0, 30, 60, 75, 90, 120 "
                     "and 170 degrees, and not 0.08 above");
            // The terminator: where l.n < 0 the surface gets nothing, where l.n > 0 something.
            int wrong = 0, facing = 0, away = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const auto s =
                        hit_sphere(pixel_ray(p.view, p.projection, fig.viewport(1), x, y), glm::dvec3(0.0), 1.0);
                    if (!s || glm::dot(s->normal, glm::normalize(glm::dvec3(camera.eye) - s->position)) < 0.2) continue;
                    const double ln = glm::dot(s->normal, glm::dvec3(towards_light));
                    const float c = fig.read(1, x, y).r;
                    if (ln > 0.01) ++facing, wrong += !(c > 0.0f);
                    if (ln < -0.01) ++away, wrong += c != 0.0f;
                }
            ex.check(wrong == 0 && facing > 1000 && away > 1000,
                     format("the terminator: %d pixels with l.n > 0 are lit, %d with l.n < 0 are black (%d wrong)",
                            facing, away, wrong));
            ex.write(fig.framebuffer(), "04_lambert", "Lambert's law: the curve, and the sphere's pixels on it");
        });
}
