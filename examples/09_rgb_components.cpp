// Figure 9: separate RGB components. Light and material coefficients are
// separate for red, green and blue, and the lighting equation is evaluated
// once per channel: the red in the picture comes from the red of the lights
// times the red of the material, and so on.
// Top: a white sphere under a red light (left), a green light (above) and a
// blue light (right), each alone and all three together. Bottom: one
// orange material under a white, a red, a green and a blue light.

#include "common.hpp"

using namespace gallery;

int main(int argc, char** argv) {
    return run(
        argc, argv,
        "09 Separate RGB components: a white sphere under red, green and blue lights; one material "
        "under coloured lights",
        [](Example& ex) {
            Figure fig(4, 2);
            const Camera camera;
            const Mesh sphere = lecture_sphere();
            const Pipeline base = lecture_pipeline(camera, fig.aspect());
            const Material white{.ambient = glm::vec3(0.0f),
                                 .diffuse = glm::vec3(0.8f),
                                 .specular = glm::vec3(0.5f),
                                 .shininess = 40.0f};
            const Light red = point_light({-3.0f, 0.8f, 3.0f}, {1.0f, 0.0f, 0.0f});
            const Light green = point_light({0.0f, 4.0f, 1.0f}, {0.0f, 1.0f, 0.0f});
            const Light blue = point_light({3.0f, 0.8f, 3.0f}, {0.0f, 0.0f, 1.0f});
            const std::vector<Light> top[4] = {{red}, {green}, {blue}, {red, green, blue}};
            const char* top_names[4] = {"red light", "green light", "blue light", "all three"};
            for (int i = 0; i < 4; ++i) {
                Pipeline p = base;
                p.material = white;
                p.lights = top[i];
                fig.draw(i, sphere, p);
                fig.label(i, top_names[i]);
            }
            const Material orange{.ambient = glm::vec3(0.0f),
                                  .diffuse = {0.9f, 0.55f, 0.1f},
                                  .specular = glm::vec3(0.4f),
                                  .shininess = 30.0f};
            const glm::vec3 colours[4] = {
                {1.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
            const char* bottom_names[4] = {"orange, white light", "orange, red light", "orange, green light",
                                           "orange, blue light"};
            for (int i = 0; i < 4; ++i) {
                Pipeline p = base;
                p.material = orange;
                p.lights = {point_light({2.0f, 2.5f, 4.0f}, colours[i])};
                fig.draw(4 + i, sphere, p);
                fig.label(4 + i, bottom_names[i]);
            }
            ex.say("top: kd = 0.8, ks = 0.5 white; lights red (-3, 0.8, 3), green (0, 4, 1), blue (3, 0.8, 3)");
            ex.say("bottom: kd = (0.9, 0.55, 0.1), ks = 0.4; one light at (2, 2.5, 4) in four colours");

            // Top: each channel of the sum is lit by its own light alone.
            const int w = fig.panel_width(), h = fig.panel_height();
            double worst_channel = 0.0, worst_crosstalk = 0.0;
            int yellow = 0, cyan = 0, magenta = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const glm::vec4 r = fig.read(0, x, y), g = fig.read(1, x, y), b = fig.read(2, x, y);
                    const glm::vec4 all = fig.read(3, x, y);
                    worst_channel = std::max({worst_channel, double(std::abs(all.r - r.r)),
                                              double(std::abs(all.g - g.g)), double(std::abs(all.b - b.b))});
                    worst_crosstalk = std::max({worst_crosstalk, double(r.g), double(r.b), double(g.r), double(g.b),
                                                double(b.r), double(b.g)});
                    yellow += all.r > 0.3f && all.g > 0.3f && all.b < 0.02f;
                    cyan += all.g > 0.3f && all.b > 0.3f && all.r < 0.02f;
                    magenta += all.r > 0.3f && all.b > 0.3f && all.g < 0.02f;
                }
            ex.check(worst_crosstalk == 0.0, "top: a red light gives only red, a green only green, a blue only blue");
            ex.check(worst_channel < 1e-6, format("top: in the sum, R is the red light's picture, G the green's, B the "
                                                  "blue's (worst %.1e)",
                                                  worst_channel));
            ex.check(yellow > 100 && cyan > 100 && magenta > 100,
                     format("top: where two lights overlap their colours add: %d yellow, %d cyan, %d magenta pixels",
                            yellow, cyan, magenta));

            // Bottom: under a coloured light, each channel is the white-light picture times the light's channel.
            double worst_product = 0.0;
            for (int i = 1; i < 4; ++i)
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const glm::vec4 white_lit = fig.read(4, x, y), lit = fig.read(4 + i, x, y);
                        const glm::dvec3 expected = glm::dvec3(white_lit) * glm::dvec3(colours[i]);
                        worst_product = std::max(worst_product, max_channel_difference(expected, lit));
                    }
            ex.check(worst_product < 1e-6,
                     format("bottom: under a coloured light every pixel is the white-light pixel times the light's RGB "
                            "(worst %.1e)",
                            worst_product));
            const auto s =
                hit_sphere(pixel_ray(base.view, base.projection, fig.viewport(7), w / 2, h / 2), glm::dvec3(0.0), 1.0);
            const glm::dvec3 expected = lecture_colour({point_light({2.0f, 2.5f, 4.0f}, colours[3])}, orange,
                                                       glm::dvec3(0.0), s->position, s->normal, camera.eye);
            const glm::vec4 centre = fig.read(7, w / 2, h / 2);
            ex.check(
                centre.r == 0.0f && centre.g == 0.0f && max_channel_difference(expected, centre) < 2.0 / 255.0,
                format("bottom: under the blue light the orange sphere is dark blue: B = kd_b Id_b (l.n) + ks_b Is_b "
                       "(r.v)^s = %.3f at the centre, R = G = 0",
                       expected.b));
            ex.write(fig.framebuffer(), "09_rgb_components",
                     "red, green, blue lights add per channel; coloured light on one material");
        });
}
