// Figure 12: interpolation across a triangle. Attributes given at the
// vertices (here a colour (u, v, 0), u across the quad and v along it) can be
// interpolated linearly in screen space - the lecture's "assume linear
// change" - or perspective-correctly: linearly in the eye's 3D space, which
// on screen means interpolating a/w and 1/w and dividing. On a large quad
// receding from the eye, screen-linear interpolation puts the middle of the
// quad at the middle of its image and bends straight lines at the diagonal;
// a checkerboard computed from (u, v) shows it.

#include "common.hpp"

using namespace gallery;

namespace {

constexpr int cells_u = 4, cells_v = 16;

bool checker_white(double u, double v) {
    return (int(std::floor(u * cells_u)) + int(std::floor(v * cells_v))) % 2 == 0;
}

}  // namespace

int main(int argc, char** argv) {
    return run(
        argc, argv, "12 Interpolation: screen-linear against perspective-correct, on a large receding quad",
        [](Example& ex) {
            Figure fig(2, 2, 320, 240);
            Camera camera;
            camera.eye = {0.0f, 1.0f, 3.0f};
            camera.target = {0.0f, 0.0f, -3.0f};
            const glm::mat4 view = camera.view(), projection = camera.projection(fig.aspect());
            // The quad y = 0, x in [-1.5, 1.5], z from 1.5 (near) to -14 (far); colour (u, v, 0).
            const float x0 = -1.5f, x1 = 1.5f, z_near = 1.5f, z_far = -14.0f;
            Mesh quad_mesh = quad({x0, 0.0f, z_near}, {x1, 0.0f, z_near}, {x1, 0.0f, z_far}, {x0, 0.0f, z_far});
            quad_mesh.normals.clear();
            quad_mesh.colours = {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
            const auto uv_of = [&](glm::dvec3 p) {
                return glm::dvec2((p.x - x0) / (x1 - x0), (z_near - p.z) / (z_near - z_far));
            };

            std::vector<ClipVertex> vertices;
            vertex_stage(quad_mesh, {glm::mat4(1.0f), view, projection}, VertexShading{.lighting = false}, vertices);
            const Interpolation modes[2] = {Interpolation::screen_linear, Interpolation::perspective};
            const char* mode_names[2] = {"screen-linear", "perspective-correct"};
            const glm::vec4 dark{0.15f, 0.15f, 0.2f, 1.0f}, light{0.95f, 0.95f, 0.9f, 1.0f};
            for (int m = 0; m < 2; ++m) {
                Options o;
                o.cull = CullMode::none;
                o.interpolation = modes[m];
                o.viewport = fig.viewport(m);
                draw_indexed(fig.framebuffer(), std::span<const ClipVertex>(vertices),
                             std::span<const std::uint32_t>(quad_mesh.indices), o);
                o.viewport = fig.viewport(2 + m);
                o.path = Path::reference;  // a custom shader
                draw_indexed(fig.framebuffer(), std::span<const ClipVertex>(vertices),
                             std::span<const std::uint32_t>(quad_mesh.indices), o,
                             [&](const Fragment& f) { return checker_white(f.colour.r, f.colour.g) ? light : dark; });
                fig.label(m, format("%s: colour (u, v, 0)", mode_names[m]));
                fig.label(2 + m, format("%s: checker of (u, v)", mode_names[m]));
            }
            ex.say(
                "the quad y = 0, x in [-1.5, 1.5], z in [-14, 1.5], seen from (0, 1, 3); corners coloured (u, v, 0)");

            // The corners on screen, for the screen-linear expectation.
            glm::dvec2 corner[4];
            for (int k = 0; k < 4; ++k)
                corner[k] = project(glm::dvec3(quad_mesh.positions[std::size_t(k)]), view, projection, fig.viewport(0));
            const glm::dvec2 corner_uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            const auto screen_linear_uv = [&](glm::dvec2 p) -> std::optional<glm::dvec2> {
                for (const auto& t : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
                    const glm::dvec2 a = corner[t[0]], b = corner[t[1]], c = corner[t[2]];
                    const auto cross = [](glm::dvec2 u, glm::dvec2 v) { return u.x * v.y - u.y * v.x; };
                    const double area = cross(b - a, c - a);
                    const double la = cross(b - p, c - p) / area, lb = cross(c - p, a - p) / area, lc = 1.0 - la - lb;
                    if (la > 1e-3 && lb > 1e-3 && lc > 1e-3)
                        return la * corner_uv[t[0]] + lb * corner_uv[t[1]] + lc * corner_uv[t[2]];
                }
                return std::nullopt;  // outside, or too close to an edge to say which triangle
            };
            double worst[2] = {0.0, 0.0};
            int samples = 0, checker_wrong[2] = {0, 0}, checker_samples = 0;
            for (int y = 1; y < fig.panel_height(); y += 3)
                for (int x = 1; x < fig.panel_width(); x += 3) {
                    const auto hit = hit_plane(pixel_ray(view, projection, fig.viewport(0), x, y), glm::dvec3(0.0),
                                               glm::dvec3(0.0, 1.0, 0.0));
                    const auto linear = screen_linear_uv({x + 0.5, y + 0.5});
                    if (!hit || !linear) continue;
                    const glm::dvec2 uv = uv_of(hit->position);
                    ++samples;
                    worst[0] = std::max(worst[0], glm::length(glm::dvec2(fig.read(0, x, y)) - *linear));
                    worst[1] = std::max(worst[1], glm::length(glm::dvec2(fig.read(1, x, y)) - uv));
                    // The checker where the true (u, v) is not too near a square's edge.
                    const glm::dvec2 cell = uv * glm::dvec2(cells_u, cells_v);
                    const glm::dvec2 frac = cell - glm::floor(cell);
                    if (glm::any(glm::lessThan(frac, glm::dvec2(0.05))) ||
                        glm::any(glm::greaterThan(frac, glm::dvec2(0.95))))
                        continue;
                    ++checker_samples;
                    const bool expected = checker_white(uv.x, uv.y);
                    for (int m = 0; m < 2; ++m) checker_wrong[m] += (fig.read(2 + m, x, y).r > 0.5f) != expected;
                }
            ex.check(samples > 3000 && worst[1] < 2e-3,
                     format("perspective-correct: at %d pixels the colour is the (u, v) of the point of the quad seen "
                            "there (worst %.1e)",
                            samples, worst[1]));
            ex.check(worst[0] < 2e-3,
                     format("screen-linear: the colour is the 2D barycentric mix of the corners on screen (worst %.1e)",
                            worst[0]));
            ex.check(checker_wrong[1] == 0 && checker_wrong[0] > checker_samples / 5,
                     format("the checker: perspective-correct draws the quad's squares (%d of %d samples wrong), "
                            "screen-linear does not (%d wrong)",
                            checker_wrong[1], checker_samples, checker_wrong[0]));
            // Halfway up the quad's image, the two disagree about how far along it is.
            const glm::dvec2 mid = 0.5 * (0.5 * (corner[0] + corner[1]) + 0.5 * (corner[2] + corner[3]));
            const double v_linear = fig.read(0, int(mid.x), int(mid.y)).g,
                         v_perspective = fig.read(1, int(mid.x), int(mid.y)).g;
            const auto centre_hit = hit_plane(pixel_ray(view, projection, fig.viewport(0), int(mid.x), int(mid.y)),
                                              glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0));
            ex.check(
                std::abs(v_linear - 0.5) < 0.02 && v_perspective < v_linear - 0.2,
                format("halfway up the image: screen-linear says v = %.2f, perspective-correct %.2f, the point seen "
                       "there is at v = %.2f",
                       v_linear, v_perspective, uv_of(centre_hit->position).y));
            ex.write(fig.framebuffer(), "12_interpolation", "screen-linear against perspective-correct interpolation");
        });
}
