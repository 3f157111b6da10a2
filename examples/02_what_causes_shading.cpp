// Figure 2: what causes shading. The colour of a surface point depends on
// where the light is (top row: the same sphere, the light on the left, above,
// on the right) and, for the specular highlight only, on where the eye is
// (bottom row: the light fixed, the camera at three positions). The diffuse
// shading stays put on the surface when the camera moves; the highlight
// follows the camera.

#include "common.hpp"

using namespace gallery;

int main(int argc, char** argv) {
    return run(
        argc, argv, "02 What causes shading: the light at three positions, then the camera at three positions",
        [](Example& ex) {
            Figure fig(3, 2);
            const Mesh sphere = lecture_sphere();
            const Material plaster{.ambient = {0.6f, 0.6f, 0.65f},
                                   .diffuse = {0.6f, 0.6f, 0.65f},
                                   .specular = {0.5f, 0.5f, 0.5f},
                                   .shininess = 40.0f};
            const auto make_light = [](glm::vec3 at) {
                Light l = point_light(at, glm::vec3(1.0f));
                l.ambient = glm::vec3(0.1f);
                return l;
            };

            // Top row: the camera fixed, the light moving.
            const Camera front;
            const glm::vec3 light_at[3] = {{-4.0f, 1.0f, 3.0f}, {0.0f, 4.0f, 3.0f}, {4.0f, 1.0f, 3.0f}};
            const char* light_name[3] = {"light left", "light above", "light right"};
            for (int i = 0; i < 3; ++i) {
                Pipeline p = lecture_pipeline(front, fig.aspect());
                p.material = plaster;
                p.lights = {make_light(light_at[i])};
                fig.draw(i, sphere, p);
                fig.label(i, light_name[i]);
            }
            ex.say("top: camera at (0, 0, 3), light at (-4, 1, 3), (0, 4, 3), (4, 1, 3)");

            // Bottom row: the light fixed at (2, 2, 4), the camera at -50, 0 and +50 degrees around the sphere.
            const Light fixed = make_light({2.0f, 2.0f, 4.0f});
            const double camera_angle[3] = {-50.0, 0.0, 50.0};
            Camera cameras[3];
            for (int i = 0; i < 3; ++i) {
                const double a = camera_angle[i] * pi / 180.0;
                cameras[i].eye = glm::vec3(float(3.0 * std::sin(a)), 0.0f, float(3.0 * std::cos(a)));
                Pipeline p = lecture_pipeline(cameras[i], fig.aspect());
                p.material = plaster;
                p.lights = {fixed};
                fig.draw(3 + i, sphere, p);
                fig.label(3 + i, format("camera at %+.0f degrees", camera_angle[i]));
            }
            ex.say("bottom: light at (2, 2, 4), camera at distance 3 at -50, 0 and +50 degrees about the y axis");

            // The highlight is where the brightest pixel is: its surface normal
            // (from the ray through that pixel) points between light and eye.
            const auto highlight_normal = [&](int panel, const Camera& c) {
                const Peak b = brightest(fig, panel);
                const Pipeline p = lecture_pipeline(c, fig.aspect());
                return hit_sphere(pixel_ray(p.view, p.projection, fig.viewport(panel), b.x, b.y), glm::dvec3(0.0), 1.0)
                    ->normal;
            };
            const auto degrees_between = [](glm::dvec3 a, glm::dvec3 b) {
                return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180.0 / pi;
            };
            for (int i = 0; i < 3; ++i) {
                const glm::dvec3 n = highlight_normal(i, front);
                const glm::dvec3 m = mirror_point(glm::dvec3(0.0), 1.0, glm::vec4(light_at[i], 1.0f), front.eye);
                double nearest_other = 180.0;
                for (int j = 0; j < 3; ++j)
                    if (j != i)
                        nearest_other = std::min(
                            nearest_other, degrees_between(n, mirror_point(glm::dvec3(0.0), 1.0,
                                                                           glm::vec4(light_at[j], 1.0f), front.eye)));
                // The diffuse term, rising towards the light, pulls the brightest point a little off the mirror point.
                ex.check(degrees_between(n, m) < 3.0 && nearest_other > 20.0,
                         format("%s: the brightest point is at that light's mirror point (%.2f degrees off; the other "
                                "lights' are %.0f+ degrees away)",
                                light_name[i], degrees_between(n, m), nearest_other));
            }

            // A point seen by all three cameras, far from every highlight: its
            // colour (ambient + diffuse) is the same from everywhere.
            const glm::dvec3 point = glm::normalize(glm::dvec3(0.0, -0.5, 0.866));
            glm::vec4 seen[3];
            for (int i = 0; i < 3; ++i) {
                const Pipeline p = lecture_pipeline(cameras[i], fig.aspect());
                const glm::dvec2 px = project(point, p.view, p.projection, fig.viewport(3 + i));
                seen[i] = fig.read(3 + i, int(px.x), int(px.y));
                const glm::dvec3 spec = lecture_terms(fixed, plaster, point, point, cameras[i].eye).specular;
                const double facing = glm::dot(point, glm::normalize(glm::dvec3(cameras[i].eye) - point));
                ex.check(spec.g < 0.5 / 255.0 && facing > 0.2,
                         format("camera %+.0f: the test point faces the camera (n.v = %.2f), its specular term %.1e is "
                                "negligible",
                                camera_angle[i], facing, spec.g));
            }
            double spread = 0.0;
            for (int i = 1; i < 3; ++i) spread = std::max(spread, max_channel_difference(glm::dvec3(seen[0]), seen[i]));
            const TermsExpected t = lecture_terms(fixed, plaster, point, point, cameras[0].eye);
            const glm::dvec3 view_independent = t.ambient + t.diffuse;
            ex.check(spread < 3.0 / 255.0 && max_channel_difference(view_independent, seen[1]) < 3.0 / 255.0,
                     format("bottom: the point (0, -0.5, 0.866) looks the same from all three cameras (spread "
                            "%.4f), ka Ia + kd Id (l.n) = %.3f",
                            spread, view_independent.g));

            // The highlight moves over the surface with the camera.
            glm::dvec3 n[3];
            for (int i = 0; i < 3; ++i) {
                n[i] = highlight_normal(3 + i, cameras[i]);
                const glm::dvec3 m = mirror_point(glm::dvec3(0.0), 1.0, fixed.position, cameras[i].eye);
                ex.check(
                    degrees_between(n[i], m) < 3.0,
                    format("camera %+.0f: the brightest point is at the mirror point for this eye (%.2f degrees off)",
                           camera_angle[i], degrees_between(n[i], m)));
            }
            ex.check(degrees_between(n[0], n[2]) > 30.0,
                     format("bottom: the highlight moved %.0f degrees over the surface between the outer cameras",
                            degrees_between(n[0], n[2])));

            ex.write(fig.framebuffer(), "02_what_causes_shading",
                     "shading follows the light; the highlight also follows the eye");
        });
}
