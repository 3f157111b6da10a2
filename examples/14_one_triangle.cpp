// Figure 14: one triangle through the pipeline, stage by stage, printed:
// the vertex stage (eye-space position and normal, the lit colour, the
// clip-space position), clipping (outcodes), the perspective divide, the
// viewport transform, the snap to 16.8 fixed point, triangle setup (the
// edge functions with the fill rule's bias) and the spans of covered pixels.
// Pictures of a 32 x 24 framebuffer, each pixel drawn as a 12 x 12 block:
// the lit triangle, its coverage (pixel centres dotted, the snapped edges
// drawn), its barycentric coordinates as red, green and blue, and its depth.

#include "common.hpp"

using namespace gallery;

int main(int argc, char** argv) {
    return run(
        argc, argv,
        "14 One triangle through the pipeline: every stage's output, and its coverage, "
        "barycentric coordinates and depth",
        [](Example& ex) {
            constexpr int W = 32, H = 24, S = 12;  // framebuffer size, picture scale
            const Camera camera{.eye = {0.0f, 0.0f, 3.2f}};
            const glm::mat4 view = camera.view(), projection = camera.projection(float(W) / float(H));
            const glm::vec3 position[3] = {{-1.1f, -0.75f, 0.2f}, {1.25f, -0.45f, -0.6f}, {-0.25f, 0.95f, 0.3f}};
            const Material material{.ambient = {0.2f, 0.1f, 0.05f},
                                    .diffuse = {0.9f, 0.5f, 0.2f},
                                    .specular = glm::vec3(0.5f),
                                    .shininess = 20.0f};
            const Light light = point_light({0.5f, 1.0f, 4.0f}, glm::vec3(1.0f));

            // Vertex stage.
            const Transform transform{glm::mat4(1.0f), view, projection};
            const std::vector<Light> eye_lights = {to_eye_space(light, view)};
            const VertexShading shading{true, &material, {eye_lights, glm::vec3(0.0f), LightingModel::phong}};
            const VertexTransform vt(transform);
            ClipVertex v[3];
            double worst_colour = 0.0;
            ex.say(
                "vertex stage (model = identity, camera at (0, 0, 3.2), light at (0.5, 1, 4), lecture's Phong model):");
            for (int i = 0; i < 3; ++i) {
                const glm::vec3 normal = glm::normalize(position[i] + glm::vec3(0.0f, 0.0f, 1.5f));
                v[i] = shade_vertex(vt, shading, position[i], normal, glm::vec3(1.0f));
                ex.say(format(
                    "  v%d  world (%6.3f, %6.3f, %6.3f)   eye (%6.3f, %6.3f, %6.3f)  normal (%6.3f, %6.3f, %6.3f)", i,
                    position[i].x, position[i].y, position[i].z, v[i].eye_position.x, v[i].eye_position.y,
                    v[i].eye_position.z, v[i].eye_normal.x, v[i].eye_normal.y, v[i].eye_normal.z));
                ex.say(format("      lit colour (%.4f, %.4f, %.4f)   clip (%7.4f, %7.4f, %7.4f, %7.4f)", v[i].colour.r,
                              v[i].colour.g, v[i].colour.b, v[i].position.x, v[i].position.y, v[i].position.z,
                              v[i].position.w));
                const glm::dvec3 e = lecture_colour({light}, material, glm::dvec3(0.0), glm::dvec3(position[i]),
                                                    glm::dvec3(normal), camera.eye);
                worst_colour = std::max(worst_colour, max_channel_difference(e, v[i].colour));
            }
            ex.check(worst_colour < 1e-5,
                     format("the lit colours are the formula at the vertices, in world space (worst "
                            "%.1e)",
                            worst_colour));

            // Cull and clip.
            const ClipVolume volume = clip_volume(0, 0, W, H);
            std::uint32_t codes[3];
            for (int i = 0; i < 3; ++i) codes[i] = outcode(volume, v[i].position);
            ex.say(
                format("clip: outcodes %#x %#x %#x: all inside (w > 0, between near and far, in the frustum), no "
                       "clipping",
                       codes[0], codes[1], codes[2]));
            ex.check((codes[0] | codes[1] | codes[2]) == 0, "clip: the triangle needs no clipping");

            // Divide, viewport, snap.
            const Viewport viewport{0, 0, W, H};
            NdcVertex ndc[3];
            ex.say("perspective divide, viewport transform, snap to 16.8 fixed point (relative to pixel centres):");
            double worst_snap = 0.0;
            for (int i = 0; i < 3; ++i) {
                ndc[i] = perspective_divide(v[i].position);
                const double wx = (ndc[i].ndc.x + 1.0) * 0.5 * W, wy = (ndc[i].ndc.y + 1.0) * 0.5 * H;
                const std::int64_t fx = snap_to_fixed(ndc[i].ndc.x, 0, W), fy = snap_to_fixed(ndc[i].ndc.y, 0, H);
                ex.say(format("  v%d  ndc (%7.4f, %7.4f, %7.4f) 1/w %.4f   window (%8.4f, %8.4f) depth %.5f", i,
                              ndc[i].ndc.x, ndc[i].ndc.y, ndc[i].ndc.z, ndc[i].inv_w, wx, wy,
                              window_depth(ndc[i].ndc.z)));
                ex.say(format("      fixed (%lld, %lld): window (%lld/256 + 0.5, %lld/256 + 0.5) = (%.4f, %.4f)",
                              (long long)fx, (long long)fy, (long long)fx, (long long)fy, double(fx) / 256.0 + 0.5,
                              double(fy) / 256.0 + 0.5));
                // The snap moves a vertex by at most half a step, 1/512 pixel.
                worst_snap = std::max(
                    {worst_snap, std::abs(double(fx) / 256.0 + 0.5 - wx), std::abs(double(fy) / 256.0 + 0.5 - wy)});
            }
            ex.check(worst_snap <= 1.0 / 512.0 + 1e-9,
                     format("snap: each vertex moves at most 1/512 pixel (%.5f)", worst_snap));

            // Setup.
            TriangleSetup t;
            const PixelRect scissor{0, 0, W, H};
            const SetupStatus status = setup_triangle({ndc[0], &v[0]}, {ndc[1], &v[1]}, {ndc[2], &v[2]}, viewport,
                                                      scissor, CullMode::back, FrontFace::ccw, t);
            ex.check(status == SetupStatus::visible && t.front_facing,
                     "setup: the triangle is visible and front facing");
            ex.say(format(
                "setup: twice the area %lld (in 1/65536 pixel^2) = %.2f pixels^2; bounds x [%d, %d) y [%d, %d)",
                (long long)t.area, double(t.area) / 65536.0 / 2.0, t.bounds.x0, t.bounds.x1, t.bounds.y0, t.bounds.y1));
            for (int i = 0; i < 3; ++i) {
                const EdgeFunction& e = t.edges[std::size_t(i)];
                ex.say(format("  edge %d (opposite v%d): E(px, py) = %lld px + %lld py + %lld, bias %lld (%s)", i, i,
                              (long long)e.a, (long long)e.b, (long long)e.c, (long long)e.bias,
                              e.bias == 0 ? "left or bottom edge: owns pixel centres on it" : "right or top edge"));
            }

            // Spans.
            std::vector<Span> spans;
            for_each_span(t, [&](const Span& s) { spans.push_back(s); });
            ex.say("spans (window rows, bottom first):");
            int span_pixels = 0;
            for (const Span& s : spans) {
                ex.say(format("  y %2d: x %2d .. %2d (%d pixels)", s.y, s.x0, s.x1 - 1, s.x1 - s.x0));
                span_pixels += s.x1 - s.x0;
            }

            // Raster into a framebuffer: the lit triangle (Gouraud) and its depth.
            FramebufferF fb(W, H);
            fb.clear({0.0f, 0.0f, 0.0f, 1.0f}, 1.0f);
            const FragmentCounts counts = rasterize(t, fb, RasterState{});
            ex.check(counts.fragments == std::uint64_t(span_pixels) && span_pixels > 100,
                     format("raster: %llu fragments, the %d pixels of the spans", (unsigned long long)counts.fragments,
                            span_pixels));

            // Coverage, independently: the pixel centre (256 px, 256 py) against the snapped edges, the fill rule for
            // ties.
            std::vector<char> covered(std::size_t(W) * H, 0);
            for (const Span& s : spans)
                for (int x = s.x0; x < s.x1; ++x) covered[std::size_t(s.y) * W + std::size_t(x)] = 1;
            int disagree = 0;
            for (int py = 0; py < H; ++py)
                for (int px = 0; px < W; ++px) {
                    bool inside = true;
                    for (int i = 0; i < 3; ++i) {
                        const std::size_t a = std::size_t((i + 1) % 3), b = std::size_t((i + 2) % 3);
                        const double dx = double(t.x[b] - t.x[a]), dy = double(t.y[b] - t.y[a]);
                        const double e = dx * (256.0 * py - double(t.y[a])) - dy * (256.0 * px - double(t.x[a]));
                        const bool owns_ties = dy < 0 || (dy == 0 && dx > 0);  // left or bottom (counter-clockwise)
                        inside = inside && (e > 0 || (e == 0 && owns_ties));
                    }
                    disagree += inside != bool(covered[std::size_t(py) * W + std::size_t(px)]);
                }
            ex.check(disagree == 0,
                     format("coverage: the spans are exactly the pixels whose centre is inside the snapped "
                            "triangle, ties by the top-left rule (%d disagree)",
                            disagree));

            // Barycentrics, depth and colour at every covered pixel, against their definitions.
            double worst_bary = 0.0, worst_depth = 0.0, worst_gouraud = 0.0;
            for (const Span& s : spans)
                for (int x = s.x0; x < s.x1; ++x) {
                    const std::array<double, 3> l = barycentrics(t, x, s.y);
                    glm::dvec2 p(0.0);
                    double depth = 0.0, q = 0.0;
                    glm::dvec4 colour(0.0);
                    for (int i = 0; i < 3; ++i) {
                        p += l[std::size_t(i)] * glm::dvec2(double(t.x[std::size_t(i)]), double(t.y[std::size_t(i)]));
                        depth += l[std::size_t(i)] * t.depth[std::size_t(i)];
                        q += l[std::size_t(i)] * t.inv_w[std::size_t(i)];
                        colour +=
                            l[std::size_t(i)] * t.inv_w[std::size_t(i)] * glm::dvec4(t.vertices[std::size_t(i)].colour);
                        worst_bary = std::max(worst_bary, -l[std::size_t(i)]);  // none negative
                    }
                    worst_bary = std::max({worst_bary, std::abs(l[0] + l[1] + l[2] - 1.0),
                                           glm::length(p - glm::dvec2(256.0 * x, 256.0 * s.y)) / 256.0});
                    worst_depth = std::max(worst_depth, std::abs(depth - fb.depth(x, s.y)));
                    worst_gouraud =
                        std::max(worst_gouraud, max_channel_difference(glm::dvec3(colour / q), fb.read(x, s.y)));
                }
            ex.check(worst_bary < 1e-9, format("barycentrics: at every covered pixel they are >= 0, sum to 1 and "
                                               "reproduce the pixel centre (worst %.1e)",
                                               worst_bary));
            ex.check(worst_depth < 1e-6,
                     format("depth: the barycentric mix of the vertices' window depths (worst %.1e)", worst_depth));
            ex.check(worst_gouraud < 1e-6,
                     format("colour: the perspective-correct mix (lambda_i / w_i, renormalised) of "
                            "the vertices' lit colours (worst %.1e)",
                            worst_gouraud));

            // The pictures.
            Figure fig(2, 2, W * S, H * S);
            float dmin = 1.0f, dmax = 0.0f;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x)
                    if (covered[std::size_t(y) * W + std::size_t(x)])
                        dmin = std::min(dmin, fb.depth(x, y)), dmax = std::max(dmax, fb.depth(x, y));
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    const bool in = covered[std::size_t(y) * W + std::size_t(x)];
                    const std::array<double, 3> l = barycentrics(t, x, y);
                    const float d = in ? (fb.depth(x, y) - dmin) / std::max(dmax - dmin, 1e-6f) : 0.0f;
                    const glm::vec3 block[4] = {
                        glm::vec3(fb.read(x, y)),
                        in ? glm::vec3(0.85f) : glm::vec3(0.12f),
                        in ? glm::vec3(float(l[0]), float(l[1]), float(l[2])) : glm::vec3(0.0f),
                        in ? glm::vec3(1.0f - 0.8f * d) : glm::vec3(0.0f),
                    };
                    for (int i = 0; i < 4; ++i)
                        draw_rectangle(fig, i, {x * S, y * S}, {(x + 1) * S, (y + 1) * S}, block[i]);
                }
            const glm::vec3 edge_colour(0.9f, 0.2f, 0.1f), grid(0.3f);
            // Coverage: the pixel grid, the pixel centres (red where covered), the snapped triangle.
            for (int x = 0; x <= W; ++x) draw_polyline(fig, 1, {{x * S, 0.0}, {x * S, H * S}}, grid, 1.0);
            for (int y = 0; y <= H; ++y) draw_polyline(fig, 1, {{0.0, y * S}, {W * S, y * S}}, grid, 1.0);
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    const glm::dvec2 c((x + 0.5) * S, (y + 0.5) * S);
                    draw_rectangle(fig, 1, c - 1.5, c + 1.5,
                                   covered[std::size_t(y) * W + std::size_t(x)] ? edge_colour : glm::vec3(0.5f));
                }
            for (int i : {1, 2, 3}) {
                std::vector<glm::dvec2> outline;
                for (int k = 0; k <= 3; ++k)
                    outline.emplace_back((double(t.x[std::size_t(k % 3)]) / 256.0 + 0.5) * S,
                                         (double(t.y[std::size_t(k % 3)]) / 256.0 + 0.5) * S);
                draw_polyline(fig, i, outline, i == 1 ? glm::vec3(0.1f, 0.3f, 0.9f) : glm::vec3(1.0f), 1.5);
            }
            fig.label(0, "the lit triangle (Gouraud), 32 x 24 pixels");
            fig.label(1, format("coverage: %d pixels, centres inside", span_pixels));
            fig.label(2, "barycentric coordinates as (R, G, B)");
            fig.label(3, format("depth %.4f (light) .. %.4f (dark)", double(dmin), double(dmax)));
            ex.write(fig.framebuffer(), "14_one_triangle", "one triangle: lit, coverage, barycentrics, depth");
        });
}
