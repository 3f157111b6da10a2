// Figure 3: the Phong model's three terms, each alone and then summed.
//   ambient   ka Ia                       the same everywhere: no shape
//   diffuse   kd Id max(l.n, 0)           Lambert: depends on the light only
//   specular  ks Is max(r.v, 0)^shininess the highlight: depends on the eye too
//   sum       ambient + diffuse + specular, clamped to [0, 1]

#include "common.hpp"

using namespace gallery;

int main(int argc, char** argv) {
    return run(
        argc, argv, "03 The Phong components: ambient only, diffuse only, specular only, and their sum",
        [](Example& ex) {
            Figure fig(4, 1);
            const Camera camera;
            const Mesh sphere = lecture_sphere();
            const glm::vec3 ka{0.25f, 0.45f, 0.8f}, kd{0.25f, 0.45f, 0.8f}, ks{0.7f, 0.7f, 0.7f};
            const float shininess = 30.0f;
            const glm::vec3 zero(0.0f);
            const Material term[4] = {{ka, zero, zero, zero, shininess},
                                      {zero, kd, zero, zero, shininess},
                                      {zero, zero, ks, zero, shininess},
                                      {ka, kd, ks, zero, shininess}};
            const char* name[4] = {"ambient: ka Ia", "diffuse: kd Id (l.n)", "specular: ks Is (r.v)^30", "sum"};
            Light light = point_light({2.0f, 2.5f, 4.0f}, glm::vec3(1.0f));
            light.ambient = glm::vec3(0.3f);
            for (int i = 0; i < 4; ++i) {
                Pipeline p = lecture_pipeline(camera, fig.aspect());
                p.material = term[i];
                p.lights = {light};
                fig.draw(i, sphere, p);
                fig.label(i, name[i]);
            }
            ex.say(
                "one point light at (2, 2.5, 4), Ia = 0.3, Id = Is = 1; ka = kd = (0.25, 0.45, 0.8), ks = 0.7, "
                "shininess 30; lighting per pixel");

            // Every term against its formula on a grid of sample pixels over the sphere.
            const Pipeline p = lecture_pipeline(camera, fig.aspect());
            const int w = fig.panel_width(), h = fig.panel_height();
            double worst[4] = {0, 0, 0, 0};
            int samples = 0;
            for (int y = 4; y < h; y += 8)
                for (int x = 4; x < w; x += 8) {
                    const auto s =
                        hit_sphere(pixel_ray(p.view, p.projection, fig.viewport(0), x, y), glm::dvec3(0.0), 1.0);
                    // Away from the outline, where the tessellated sphere and the true one see different points.
                    if (!s || glm::dot(s->normal, glm::normalize(glm::dvec3(camera.eye) - s->position)) < 0.2) continue;
                    ++samples;
                    const TermsExpected t = lecture_terms(light, term[3], s->position, s->normal, camera.eye);
                    const glm::dvec3 expected[4] = {t.ambient, t.diffuse, t.specular,
                                                    glm::clamp(t.ambient + t.diffuse + t.specular, 0.0, 1.0)};
                    for (int i = 0; i < 4; ++i)
                        worst[i] = std::max(worst[i], max_channel_difference(expected[i], fig.read(i, x, y)));
                }
            const char* term_name[4] = {"ambient", "diffuse", "specular", "sum"};
            const char* formula[4] = {"ka Ia", "kd Id max(l.n, 0)", "ks Is max(r.v, 0)^30", "the clamped sum"};
            for (int i = 0; i < 4; ++i)
                ex.check(worst[i] < 2.0 / 255.0, format("%s: %d sample pixels match %s (worst difference %.4f)",
                                                        term_name[i], samples, formula[i], worst[i]));

            // Ambient alone has no shape: one colour over the whole sphere.
            const int ambient_pixels = count_pixels(
                fig, 0, [&](glm::vec4 c) { return max_channel_difference(glm::dvec3(ka * light.ambient), c) < 1e-6; });
            const int covered = count_pixels(fig, 3, [](glm::vec4 c) { return c != panel_background; });
            ex.check(ambient_pixels == covered, format("ambient: all %d pixels of the sphere are ka Ia", covered));

            // The sum is the sum: pixel by pixel, the terms add up.
            double worst_sum = 0.0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const glm::dvec3 sum =
                        glm::dvec3(fig.read(0, x, y)) + glm::dvec3(fig.read(1, x, y)) + glm::dvec3(fig.read(2, x, y));
                    worst_sum =
                        std::max(worst_sum, max_channel_difference(glm::clamp(sum, 0.0, 1.0), fig.read(3, x, y)));
                }
            ex.check(worst_sum < 1e-5,
                     format("sum: every pixel is ambient + diffuse + specular (clamped), within %.1e", worst_sum));
            const Peak spec = brightest(fig, 2);
            ex.check(std::abs(spec.value - luminance(glm::vec4(ks, 1.0f))) < 0.02,
                     format("specular: its peak is ks Is = %.2f (%.3f), where r = v", double(ks.g), spec.value));
            ex.write(fig.framebuffer(), "03_phong_components", "ambient, diffuse, specular, and their sum");
        });
}
