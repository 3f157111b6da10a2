// Figure 1: why lighting. Without lighting every pixel of the sphere gets
// the same colour and the sphere reads as a flat disc; lit, the colour
// changes with the angle between the surface and the light, and the shape
// appears.

#include "common.hpp"

using namespace gallery;

int main(int argc, char** argv) {
    return run(
        argc, argv, "01 Unlit vs lit: a sphere in one flat colour, and the same sphere lit and shaded",
        [](Example& ex) {
            Figure fig(2, 1);
            const Camera camera;  // eye (0, 0, 3), looking at the sphere at the origin
            const Mesh sphere = lecture_sphere();
            const Material clay{.ambient = {0.8f, 0.35f, 0.15f},
                                .diffuse = {0.8f, 0.35f, 0.15f},
                                .specular = {0.4f, 0.4f, 0.4f},
                                .shininess = 20.0f};
            Light light = point_light({1.0f, 1.5f, 5.0f}, glm::vec3(1.0f));
            light.ambient = glm::vec3(0.15f);

            Pipeline p = lecture_pipeline(camera, fig.aspect());
            p.material = clay;
            p.lights = {light};

            p.lighting = false;  // every vertex gets the material's diffuse colour
            fig.draw(0, sphere, p);
            fig.label(0, "unlit: one colour");
            p.lighting = true;
            fig.draw(1, sphere, p);
            fig.label(1, "lit: ambient + diffuse + specular");
            ex.say(
                "left: lighting off, so the sphere is one colour, kd; right: the lecture's Phong model, light at "
                "(1, 1.5, 5)");

            const int w = fig.panel_width(), h = fig.panel_height();
            const double radius_px = outline_radius(1.0, 3.0, camera.fov_degrees, h);
            int covered_unlit = 0, covered_lit = 0, same_coverage = 0, off_colour = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const bool a = fig.depth(0, x, y) < 1.0f, b = fig.depth(1, x, y) < 1.0f;
                    covered_unlit += a;
                    covered_lit += b;
                    same_coverage += a == b;
                    if (a && max_channel_difference(glm::dvec3(clay.diffuse), fig.read(0, x, y)) > 1e-6) ++off_colour;
                }
            const double disc = pi * radius_px * radius_px;
            ex.check(std::abs(covered_unlit - disc) < 0.03 * disc,
                     format("the sphere covers %d pixels, pi R^2 = %.0f for its outline radius R = %.1f px",
                            covered_unlit, disc, radius_px));
            ex.check(off_colour == 0,
                     format("unlit: all %d sphere pixels are kd (within 1e-6; %d differ)", covered_unlit, off_colour));
            ex.check(same_coverage == w * h && covered_lit == covered_unlit,
                     "lit and unlit cover the same pixels: lighting changes colour, not shape");

            // The lit sphere: bright where it faces the light, dark at the rim.
            const glm::vec4 centre = fig.read(1, w / 2, h / 2);
            double brightest_rim = 0.0;
            for (int k = 0; k < 32; ++k) {
                const double a = 2.0 * pi * k / 32;
                const int x = int(w / 2 + 0.95 * radius_px * std::cos(a)),
                          y = int(h / 2 + 0.95 * radius_px * std::sin(a));
                brightest_rim = std::max(brightest_rim, luminance(fig.read(1, x, y)));
            }
            ex.check(luminance(centre) > brightest_rim + 0.1,
                     format("lit: the centre (luminance %.3f) is brighter than every point of the rim (at most %.3f)",
                            luminance(centre), brightest_rim));
            const Ray ray = pixel_ray(p.view, p.projection, fig.viewport(1), w / 2, h / 2);
            const SurfacePoint s = *hit_sphere(ray, glm::dvec3(0.0), 1.0);
            const glm::dvec3 expected =
                lecture_colour(p.lights, clay, glm::dvec3(0.0), s.position, s.normal, camera.eye);
            ex.check(max_channel_difference(expected, centre) < 2.0 / 255.0,
                     format("lit: the centre pixel is ka Ia + kd Id (l.n) + ks Is (r.v)^s = (%.3f, %.3f, %.3f)",
                            expected.r, expected.g, expected.b));
            ex.write(fig.framebuffer(), "01_unlit_vs_lit", "unlit: one flat colour; lit: the shape appears");
        });
}
