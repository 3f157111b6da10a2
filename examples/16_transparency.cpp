// Figure 16: transparency by alpha blending, a user program (README, "User
// programs") lit per pixel by Lambert and Blinn. Three translucent spheres
// and an opaque one over a checkerboard. BlendMode::alpha stores
// src.a src + (1 - src.a) dst: Porter and Duff's OVER, which is right only
// when the surfaces arrive from the back to the front. Left: drawn back to
// front. Right: the same spheres front to back, the wrong order: each
// sphere is composited over the ones in front of it. Both: the opaque
// sphere first with the depth test and write on, then the translucent ones
// with the depth test on (hidden behind the opaque sphere) and the depth
// write off (so that none hides another: blending decides the mix).

#include "common.hpp"

struct TranslucentUniforms {
    glm::mat4 mvp, model;
    glm::mat3 normal_matrix;
    glm::vec3 eye, light;  // world space; light: the unit direction towards it
    glm::vec3 intensity;   // the light's, for ambient, diffuse and specular alike
    glm::vec3 ka, kd, ks;
    float shininess;
    float alpha;
};

#define SCANRAST_PROGRAM Translucent
#define SCANRAST_PROGRAM_FILE "programs/translucent.hpp"
#include <scanrast/program_passes.hpp>

using namespace gallery;

namespace {

struct Ball {
    const char* name;
    glm::dvec3 centre;
    double radius;
    glm::vec3 colour;
    float alpha;  // 1: opaque
};

// The checkerboard behind everything, 16-pixel squares, panel-local.
glm::dvec3 checker(int x, int y) { return glm::dvec3((x / 16 + y / 16) % 2 == 0 ? 0.78 : 0.48); }

}  // namespace

int main(int argc, char** argv) {
    return run(
        argc, argv, "16 Transparency: alpha blending (OVER) back to front, and in the wrong order", [](Example& ex) {
            const Camera camera{.eye = {0.0f, 0.0f, 3.6f}};
            const glm::vec3 light = glm::normalize(glm::vec3(-0.6f, 0.9f, 1.0f));
            // None of the spheres intersects another, so drawing them by the distance of their centres is
            // back to front at every pixel.
            const Ball balls[4] = {
                {"ivory (opaque)", {-0.95, -0.05, 0.1}, 0.45, {0.85f, 0.8f, 0.65f}, 1.0f},
                {"red", {-0.5, 0.3, -1.0}, 0.6, {0.9f, 0.15f, 0.1f}, 0.5f},
                {"green", {0.3, 0.3, 0.0}, 0.55, {0.15f, 0.8f, 0.2f}, 0.6f},
                {"blue", {-0.1, -0.35, 0.9}, 0.5, {0.15f, 0.3f, 0.95f}, 0.4f},
            };
            const int opaque = 0, back_to_front[3] = {1, 2, 3}, front_to_back[3] = {3, 2, 1};
            ex.say(
                "alpha: red 0.5, green 0.6, blue 0.4; Lambert + Blinn (ks 0.6, s 40) per pixel, one white "
                "directional light");

            Figure fig(2, 1, 320, 256);
            const glm::mat4 view = camera.view(), projection = camera.projection(fig.aspect());
            const auto uniforms = [&](const Ball& b) {
                TranslucentUniforms u;
                u.model = glm::mat4(glm::scale(glm::translate(glm::dmat4(1.0), b.centre), glm::dvec3(b.radius)));
                u.mvp = projection * view * u.model;
                u.normal_matrix = glm::transpose(glm::inverse(glm::mat3(u.model)));
                u.eye = camera.eye, u.light = light, u.intensity = glm::vec3(1.0f);
                u.ka = 0.15f * b.colour, u.kd = b.colour, u.ks = glm::vec3(0.6f), u.shininess = 40.0f;
                u.alpha = b.alpha;
                return u;
            };
            const Mesh sphere = lecture_sphere();
            for (int i = 0; i < 2; ++i) {
                const Viewport v = fig.viewport(i);
                for (int y = 0; y < v.height; ++y)
                    for (int x = 0; x < v.width; ++x)
                        store_colour(fig.framebuffer().colour(v.x + x, v.y + y),
                                     glm::vec4(glm::vec3(checker(x, y)), 1));
                Options o;
                o.viewport = v;
                draw(fig.framebuffer(), sphere, uniforms(balls[opaque]), o);
                o.blend = BlendMode::alpha;
                o.depth_write = false;
                for (const int k : i == 0 ? back_to_front : front_to_back)
                    draw(fig.framebuffer(), sphere, uniforms(balls[k]), o);
            }

            // The expected pictures, pixel by pixel: every sphere the pixel's ray meets in front (a sphere is
            // one layer: its back faces are culled), each with the lit colour at the analytic surface point,
            //   c = ka + kd max(n.l, 0) + ks max(n.h, 0)^s  (white light, clamped),
            // then OVER, c_out = a c + (1 - a) c_in, from the checkerboard or the opaque sphere forwards.
            struct Layer {
                int ball;
                double t;
                glm::dvec3 colour;
                double nv;
            };
            const auto lit = [&](const Ball& b, const SurfacePoint& s) {
                const glm::dvec3 n = s.normal, l = glm::dvec3(light);
                const glm::dvec3 v = glm::normalize(glm::dvec3(camera.eye) - s.position), h = glm::normalize(l + v);
                const double ln = glm::dot(n, l);
                const double spec = ln > 0.0 ? std::pow(std::max(glm::dot(n, h), 0.0), 40.0) : 0.0;
                const glm::dvec3 kd(b.colour);
                return glm::clamp(0.15 * kd + kd * std::max(ln, 0.0) + 0.6 * spec, 0.0, 1.0);
            };
            const auto over = [](const Layer& layer, double alpha, glm::dvec3 below) {
                return alpha * layer.colour + (1.0 - alpha) * below;
            };
            int overlap = 0, single = 0, single_differ = 0, hidden = 0, overlap_changed = 0;
            double worst_right = 0.0, worst_wrong = 0.0, worst_single = 0.0, worst_hidden = 0.0;
            double most_changed = 0.0, sum_changed = 0.0;
            for (int y = 0; y < fig.panel_height(); ++y)
                for (int x = 0; x < fig.panel_width(); ++x) {
                    const Ray ray = pixel_ray(view, projection, fig.viewport(0), x, y);
                    std::vector<Layer> layers;  // the translucent ones
                    std::optional<Layer> solid;
                    bool grazing = false;  // near a silhouette the mesh and the exact sphere may differ
                    for (int k = 0; k < 4; ++k)
                        if (const auto s = hit_sphere(ray, balls[k].centre, balls[k].radius)) {
                            const Layer layer{
                                k, glm::dot(s->position - ray.origin, ray.direction), lit(balls[k], *s),
                                glm::dot(s->normal, glm::normalize(glm::dvec3(camera.eye) - s->position))};
                            grazing = grazing || layer.nv < 0.25;
                            if (k == opaque)
                                solid = layer;
                            else
                                layers.push_back(layer);
                        }
                    if (grazing) continue;
                    // The depth test: nothing behind the opaque sphere is seen.
                    const std::size_t all = layers.size();
                    if (solid) std::erase_if(layers, [&](const Layer& l) { return l.t > solid->t; });
                    const glm::dvec3 below = solid ? solid->colour : checker(x, y);
                    // Right: by depth at this pixel, far to near. Wrong: in the order drawn on the right panel.
                    std::sort(layers.begin(), layers.end(), [](const Layer& a, const Layer& b) { return a.t > b.t; });
                    glm::dvec3 right = below, wrong = below;
                    for (const Layer& l : layers) right = over(l, balls[l.ball].alpha, right);
                    for (const int k : front_to_back)
                        for (const Layer& l : layers)
                            if (l.ball == k) wrong = over(l, balls[k].alpha, wrong);
                    const glm::vec4 left_px = fig.read(0, x, y), right_px = fig.read(1, x, y);
                    if (layers.size() >= 2) {
                        ++overlap;
                        worst_right = std::max(worst_right, max_channel_difference(right, left_px));
                        worst_wrong = std::max(worst_wrong, max_channel_difference(wrong, right_px));
                        const double changed = max_channel_difference(glm::dvec3(left_px), right_px);
                        most_changed = std::max(most_changed, changed);
                        sum_changed += changed;
                        overlap_changed += changed > 4.0 / 255.0;
                    } else if (layers.size() == 1) {
                        ++single;
                        single_differ += left_px != right_px;
                        worst_single = std::max(worst_single, max_channel_difference(right, left_px));
                    }
                    if (all > layers.size()) {  // a translucent sphere behind the opaque one
                        ++hidden;
                        worst_hidden = std::max({worst_hidden, max_channel_difference(right, left_px),
                                                 max_channel_difference(wrong, right_px)});
                    }
                }
            ex.check(overlap > 2000 && worst_right <= 2.0 / 255.0,
                     format("back to front: at the %d pixels where two or three translucent spheres overlap, the "
                            "picture is OVER of the layers' lit colours in depth order, computed here (worst %.4f)",
                            overlap, worst_right));
            ex.check(worst_wrong <= 2.0 / 255.0,
                     format("front to back: there it is OVER in the order drawn, the nearer spheres under the "
                            "farther ones (worst %.4f)",
                            worst_wrong));
            ex.check(overlap_changed * 2 > overlap && most_changed > 0.1,
                     format("the order matters: %d of the %d overlap pixels differ by more than 4/255 (mean %.3f, "
                            "most %.3f)",
                            overlap_changed, overlap, sum_changed / std::max(overlap, 1), most_changed));
            ex.check(single > 2000 && worst_single <= 2.0 / 255.0 && single_differ == 0,
                     format("where one translucent sphere covers the pixel alone (%d pixels), both pictures are a c + "
                            "(1 - a) c_below (worst %.4f), the same in both (%d pixels differ)",
                            single, worst_single, single_differ));
            ex.check(hidden > 200 && worst_hidden <= 2.0 / 255.0,
                     format("depth test: at the %d pixels where a translucent sphere is behind the opaque one, it is "
                            "not seen in either order (worst %.4f)",
                            hidden, worst_hidden));

            fig.label(0, "back to front: correct");
            fig.label(1, "front to back: wrong order");
            ex.write(fig.framebuffer(), "16_transparency", "alpha blending back to front, and front to back");
        });
}
