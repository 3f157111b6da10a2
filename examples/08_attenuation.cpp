// Figure 8: distance attenuation. A point light's diffuse and specular
// contributions are multiplied by 1 / (a + b d + c d^2), d the distance from
// the light. With a = 1, b = c = 0 the intensity does not depend on distance
// (only l.n makes the floor darker away from the light); linear and
// quadratic terms make distant things darker, as real light (1 / d^2) does.

#include "common.hpp"

using namespace gallery;

int main(int argc, char** argv) {
    return run(
        argc, argv, "08 Attenuation: intensity independent of distance, and 1 / (a + b d + c d^2)", [](Example& ex) {
            Figure fig(2, 2, 320, 200);
            Camera camera;
            camera.eye = {3.8f, 4.6f, 6.6f};
            camera.target = {3.8f, 0.0f, 0.2f};
            const Pipeline base = lecture_pipeline(camera, fig.aspect());
            const Mesh floor = floor_grid(1.0f, 1);
            const glm::mat4 floor_model =
                translation({4.0f, 0.0f, 0.0f}) * glm::scale(glm::mat4(1.0f), {5.5f, 1.0f, 3.0f});
            const Mesh ball = uv_sphere(32, 64, 0.4);
            const Mesh bulb = uv_sphere(8, 16, 0.06);
            const Material floor_material{.ambient = glm::vec3(0.7f), .diffuse = glm::vec3(0.7f)};
            const Material ball_material{.ambient = {0.9f, 0.5f, 0.2f},
                                         .diffuse = {0.9f, 0.5f, 0.2f},
                                         .specular = glm::vec3(0.3f),
                                         .shininess = 20.0f};
            const Material glow{
                .ambient = glm::vec3(0.0f), .diffuse = glm::vec3(0.0f), .emission = {1.0f, 1.0f, 0.85f}};
            const glm::vec3 light_at{0.0f, 1.0f, 0.0f};
            const glm::vec3 global_ambient(0.05f);
            const Attenuation sets[4] = {
                {1.0f, 0.0f, 0.0f}, {1.0f, 0.5f, 0.0f}, {1.0f, 0.0f, 0.2f}, {0.5f, 0.2f, 0.1f}};
            const char* names[4] = {"1 (no attenuation)", "1 / (1 + 0.5 d)", "1 / (1 + 0.2 d^2)",
                                    "1 / (0.5 + 0.2 d + 0.1 d^2)"};
            const float ball_x[5] = {1.5f, 3.0f, 4.5f, 6.0f, 7.5f};
            for (int i = 0; i < 4; ++i) {
                Pipeline p = base;
                p.global_ambient = global_ambient;
                p.lights = {point_light(light_at, glm::vec3(1.0f), sets[i])};
                p.material = floor_material;
                p.model = floor_model;
                fig.draw(i, floor, p);
                p.material = ball_material;
                for (float x : ball_x) {
                    p.model = translation({x, 0.4f, 0.0f});
                    fig.draw(i, ball, p);
                }
                p.material = glow;
                p.model = translation(light_at);
                fig.draw(i, bulb, p);
                fig.label(i, names[i]);
            }
            ex.say(
                "a point light at (0, 1, 0) over a floor, balls at x = 1.5 .. 7.5; global ambient 0.05, no light "
                "ambient");

            // Floor points in front of the balls, from near the light to far away.
            const glm::dvec3 up(0.0, 1.0, 0.0);
            std::vector<glm::dvec3> points;
            for (double x = 0.5; x <= 9.0; x += 0.5)
                if (fig.contains(project(glm::dvec3(x, 0.0, 1.2), base.view, base.projection, fig.viewport(0)), 1.0))
                    points.emplace_back(x, 0.0, 1.2);
            const auto measured = [&](int i, glm::dvec3 at) {
                const glm::dvec2 px = project(at, base.view, base.projection, fig.viewport(i));
                return fig.read(i, int(px.x), int(px.y));
            };
            const double ambient = double(floor_material.ambient.g * global_ambient.g);
            for (int i = 0; i < 4; ++i) {
                const std::vector<Light> lights = {point_light(light_at, glm::vec3(1.0f), sets[i])};
                double worst = 0.0, worst_ratio = 0.0;
                bool darker = true;
                double previous = 2.0, previous_ratio = 2.0;
                for (const glm::dvec3& at : points) {
                    // Compare with what the pixel centre really sees, a fraction of a pixel away.
                    const glm::dvec2 px = project(at, base.view, base.projection, fig.viewport(i));
                    const Ray r = pixel_ray(base.view, base.projection, fig.viewport(i), int(px.x), int(px.y));
                    const glm::dvec3 seen = hit_plane(r, glm::dvec3(0.0), up)->position;
                    const double value = measured(i, at).g;
                    worst = std::max(
                        worst, std::abs(value - lecture_colour(lights, floor_material, glm::dvec3(global_ambient), seen,
                                                               up, camera.eye)
                                                    .g));
                    const double d = glm::length(seen - glm::dvec3(light_at));
                    const double att = 1.0 / (sets[i].constant + sets[i].linear * d + sets[i].quadratic * d * d);
                    // Against the same pixel of the unattenuated scene: the ratio of the diffuse terms is att(d).
                    const double ratio = (value - ambient) / (measured(0, at).g - ambient);
                    worst_ratio = std::max(worst_ratio, std::abs(ratio - att));
                    darker = darker && value < previous && ratio <= previous_ratio + 1e-9;
                    previous = value;
                    previous_ratio = ratio;
                }
                ex.check(points.size() >= 12 && worst < 2.0 / 255.0,
                         format("%s: %d floor points from d = %.1f to %.1f match the formula (worst %.4f)", names[i],
                                int(points.size()), glm::length(points.front() - glm::dvec3(light_at)),
                                glm::length(points.back() - glm::dvec3(light_at)), worst));
                if (i > 0)
                    ex.check(worst_ratio < 0.01 && darker,
                             format("%s: darker with distance by exactly the factor: against the unattenuated scene "
                                    "the floor is 1 / (a + b d + c d^2) as bright (worst %.4f)",
                                    names[i], worst_ratio));
            }
            // The balls: the brightest red of each, down the row. Without attenuation
            // the far balls are as bright as the near ones; with it, darker and darker.
            double b[2][5];
            for (int j = 0; j < 2; ++j)
                for (int k = 0; k < 5; ++k) {
                    const int i = j == 0 ? 0 : 2;
                    b[j][k] = 0.0;
                    const glm::dvec2 c =
                        project(glm::dvec3(ball_x[k], 0.4, 0.0), base.view, base.projection, fig.viewport(i));
                    for (int y = int(c.y) - 12; y <= int(c.y) + 12; ++y)
                        for (int x = int(c.x) - 12; x <= int(c.x) + 12; ++x)
                            b[j][k] = std::max(b[j][k], double(fig.read(i, x, y).r));
                }
            ex.check(b[0][4] >= b[0][0] - 0.02,
                     format("%s: the farthest ball is as bright as the nearest (brightest red %.2f, %.2f)", names[0],
                            b[0][4], b[0][0]));
            ex.check(b[1][0] > b[1][1] && b[1][1] > b[1][2] && b[1][2] > b[1][3] && b[1][3] > b[1][4],
                     format("%s: the balls get darker down the row (brightest red %.2f %.2f %.2f %.2f %.2f)", names[2],
                            b[1][0], b[1][1], b[1][2], b[1][3], b[1][4]));
            ex.write(fig.framebuffer(), "08_attenuation", "no attenuation, then 1 / (a + b d + c d^2)");
        });
}
