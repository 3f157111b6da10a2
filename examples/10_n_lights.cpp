// Figure 10: several lights. Light adds up: the colour under N lights is the
// sum of the colours under each light alone (then clamped to [0, 1]), and
// every light brings its own highlight. 1, 2, 4 and 8 coloured lights on a
// ring in front of the sphere.

#include "common.hpp"

using namespace gallery;

namespace {

// A fully saturated colour around the colour wheel (HSV with s = v = 1), h in [0, 1).
glm::vec3 hue(double h) {
    const auto c = [](double v) { return float(std::clamp(v, 0.0, 1.0)); };
    return {c(std::abs(6.0 * h - 3.0) - 1.0), c(2.0 - std::abs(6.0 * h - 2.0)), c(2.0 - std::abs(6.0 * h - 4.0))};
}

}  // namespace

int main(int argc, char** argv) {
    return run(argc, argv, "10 N lights summed: 1, 2, 4 and 8 lights", [](Example& ex) {
        Figure fig(4, 1);
        const Camera camera;
        const Mesh sphere = lecture_sphere();
        const Pipeline base = lecture_pipeline(camera, fig.aspect());
        const Material white{
            .ambient = glm::vec3(0.5f), .diffuse = glm::vec3(0.5f), .specular = glm::vec3(0.8f), .shininess = 50.0f};
        std::vector<Light> ring;
        for (int k = 0; k < 8; ++k) {
            const double a = 2.0 * pi * k / 8.0;
            Light l = point_light({float(2.5 * std::cos(a)), float(2.5 * std::sin(a)), 3.0f}, 0.45f * hue(k / 8.0));
            l.ambient = glm::vec3(0.02f);
            ring.push_back(l);
        }
        const std::vector<int> subsets[4] = {{0}, {0, 4}, {0, 2, 4, 6}, {0, 1, 2, 3, 4, 5, 6, 7}};
        for (int i = 0; i < 4; ++i) {
            Pipeline p = base;
            p.material = white;
            for (int k : subsets[i]) p.lights.push_back(ring[std::size_t(k)]);
            fig.draw(i, sphere, p);
            fig.label(i, format(subsets[i].size() == 1 ? "%d light" : "%d lights", int(subsets[i].size())));
        }
        ex.say("lights on a circle of radius 2.5 at z = 3 around the view axis, each of intensity 0.45 in its own hue");

        // Each light alone, for the sums.
        Figure alone(8, 1);
        for (int k = 0; k < 8; ++k) {
            Pipeline p = base;
            p.material = white;
            p.lights = {ring[std::size_t(k)]};
            alone.draw(k, sphere, p);
        }
        const int w = fig.panel_width(), h = fig.panel_height();
        double mean[4] = {0, 0, 0, 0};
        for (int i = 0; i < 4; ++i) {
            double worst = 0.0;
            int covered = 0, clamped = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    if (fig.depth(i, x, y) == 1.0f) continue;
                    ++covered;
                    mean[i] += luminance(fig.read(i, x, y));
                    glm::dvec3 sum(0.0);
                    for (int k : subsets[i]) sum += glm::dvec3(alone.read(k, x, y));
                    clamped += glm::any(glm::greaterThan(sum, glm::dvec3(1.0)));
                    worst = std::max(worst, max_channel_difference(glm::min(sum, 1.0), fig.read(i, x, y)));
                }
            mean[i] /= covered;
            ex.check(worst < 1e-5, format("%d light(s): each of %d pixels is the sum of the lights' pictures alone, "
                                          "clamped to 1 (%d clamped; worst %.1e)",
                                          int(subsets[i].size()), covered, clamped, worst));
        }
        ex.check(mean[0] < mean[1] && mean[1] < mean[2] && mean[2] < mean[3],
                 format("more lights, more light: mean luminance %.3f < %.3f < %.3f < %.3f", mean[0], mean[1], mean[2],
                        mean[3]));
        // Every light brings its own highlight, at its own mirror point, in its own colour.
        bool all_there = true;
        for (int k = 0; k < 8; ++k) {
            const glm::dvec3 m = mirror_point(glm::dvec3(0.0), 1.0, ring[std::size_t(k)].position, camera.eye);
            const glm::dvec2 px = project(m, base.view, base.projection, fig.viewport(3));
            const int x = int(px.x), y = int(px.y);
            const glm::vec4 c = fig.read(3, x, y);
            const glm::vec3 d = ring[std::size_t(k)].diffuse;
            const int channel = d.r >= d.g && d.r >= d.b ? 0 : d.g >= d.b ? 1 : 2;  // the light's strongest
            const int r = 14;  // pixels: beyond the highlight's half width
            const float around = std::max({fig.read(3, x + r, y)[channel], fig.read(3, x - r, y)[channel],
                                           fig.read(3, x, y + r)[channel], fig.read(3, x, y - r)[channel]});
            all_there = all_there && c[channel] > around + 0.03f;
        }
        ex.check(all_there, "8 lights: at each light's mirror point a highlight peaks in that light's colour");
        ex.write(fig.framebuffer(), "10_n_lights", "1, 2, 4, 8 lights: their contributions add");
    });
}
