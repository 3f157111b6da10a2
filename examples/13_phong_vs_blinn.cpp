// Figure 13: Phong's mirror term against Blinn's half vector.
//   Phong  ks Is max(r.v, 0)^s, r = 2 (l.n) n - l the mirror direction
//   Blinn  ks Is max(n.h, 0)^s, h = normalize(l + v) the half vector (OpenGL)
// Both peak where n bisects l and v (there r = v and h = n), but the angle
// between n and h is about half the angle between r and v, so at the same
// exponent Blinn's highlight is larger; an exponent about 4 times Phong's
// makes it match (cos^s(2a) ~ cos^(4s)(a) for small a). Top: the light near
// the eye. Bottom: the light far to the side, where the two shapes differ
// (Phong's stretches, Blinn's stays round) and the rule of 4 fails.
// The material reflects no red diffusely: the red channel is the specular
// term alone.

#include "common.hpp"

using namespace gallery;

namespace {

struct Region {
    int area = 0;
    double elongation = 1.0;  // sqrt of the ratio of the principal second moments
    Peak peak;
};

// The shape of the set of pixels (x, y) of a panel for which `in` holds.
Region region_of(int width, int height, const std::function<bool(int, int)>& in) {
    Region r;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            if (in(x, y)) {
                ++r.area;
                sx += x, sy += y, sxx += double(x) * x, syy += double(y) * y, sxy += double(x) * y;
            }
    if (r.area < 3) return r;
    const double n = r.area, mx = sx / n, my = sy / n;
    const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
    const double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
    const double disc = std::sqrt(std::max(tr * tr / 4 - det, 0.0));
    r.elongation = std::sqrt((tr / 2 + disc) / std::max(tr / 2 - disc, 1e-9));
    return r;
}

// The highlight: the pixels whose specular term (red) is at least half its peak ks.
Region highlight(const Figure& fig, int panel, float ks) {
    Region r = region_of(fig.panel_width(), fig.panel_height(),
                         [&](int x, int y) { return fig.read(panel, x, y).r >= 0.5f * ks; });
    r.peak = brightest(fig, panel, [](glm::vec4 c) { return double(c.r); });
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    return run(
        argc, argv,
        "13 Phong's mirror term against Blinn's half vector: highlight shapes at the same shininess, "
        "and the exponent that makes them match",
        [](Example& ex) {
            const Camera camera;
            const Mesh sphere = lecture_sphere();
            const float ks = 0.9f, s = 20.0f;
            const auto material = [&](float shininess) {
                return Material{{0.0f, 0.1f, 0.2f}, {0.0f, 0.3f, 0.6f}, glm::vec3(ks), glm::vec3(0.0f), shininess};
            };
            const glm::vec3 light_at[2] = {{1.0f, 1.2f, 5.0f}, {-3.0f, 1.5f, 0.0f}};
            const char* light_name[2] = {"light near the eye", "light to the side"};
            struct Column {
                LightingModel model;
                float shininess;
                const char* name;
            };
            const Column columns[3] = {{LightingModel::phong, s, "Phong (r.v)^20"},
                                       {LightingModel::opengl, s, "Blinn (n.h)^20"},
                                       {LightingModel::opengl, 4.0f * s, "Blinn (n.h)^80"}};
            Figure fig(3, 2);
            const auto pipeline = [&](int row, LightingModel model, float shininess) {
                Pipeline p = lecture_pipeline(camera, fig.aspect());
                p.lighting_model = model;
                p.material = material(shininess);
                p.lights = {point_light(light_at[row], glm::vec3(1.0f))};
                return p;
            };
            Region region[2][3];
            for (int row = 0; row < 2; ++row)
                for (int c = 0; c < 3; ++c) {
                    const int i = 3 * row + c;
                    fig.draw(i, sphere, pipeline(row, columns[c].model, columns[c].shininess));
                    fig.label(i, format("%s, %s", columns[c].name, row == 0 ? "near" : "side"));
                    region[row][c] = highlight(fig, i, ks);
                }
            ex.say("lights at (1, 1.2, 5) (top) and (-3, 1.5, 0) (bottom); ks = 0.9; no attenuation, no ambient light");

            const Pipeline view = pipeline(0, LightingModel::phong, s);
            for (int row = 0; row < 2; ++row) {
                // Both terms against their formulas.
                double worst[2] = {0.0, 0.0};
                const glm::dvec3 light(light_at[row]);
                for (int y = 2; y < fig.panel_height(); y += 5)
                    for (int x = 2; x < fig.panel_width(); x += 5) {
                        const auto hit = hit_sphere(pixel_ray(view.view, view.projection, fig.viewport(0), x, y),
                                                    glm::dvec3(0.0), 1.0);
                        if (!hit || glm::dot(hit->normal, glm::normalize(glm::dvec3(camera.eye) - hit->position)) < 0.2)
                            continue;
                        const glm::dvec3 n = hit->normal, l = glm::normalize(light - hit->position),
                                         v = glm::normalize(glm::dvec3(camera.eye) - hit->position);
                        if (glm::dot(n, l) < 0.05) continue;  // the specular term is cut off at l.n = 0: a step
                        const glm::dvec3 r = 2.0 * glm::dot(l, n) * n - l, h = glm::normalize(l + v);
                        const double phong = ks * std::pow(std::max(glm::dot(r, v), 0.0), double(s));
                        const double blinn = ks * std::pow(std::max(glm::dot(n, h), 0.0), double(s));
                        worst[0] = std::max(worst[0], std::abs(phong - fig.read(3 * row, x, y).r));
                        worst[1] = std::max(worst[1], std::abs(blinn - fig.read(3 * row + 1, x, y).r));
                    }
                ex.check(worst[0] < 2.0 / 255.0 && worst[1] < 2.0 / 255.0,
                         format("%s: sample pixels match ks (r.v)^20 (worst %.4f) and ks (n.h)^20 (worst %.4f)",
                                light_name[row], worst[0], worst[1]));
                // The highlights' shapes as the formulas draw them on the exact sphere.
                for (int c = 0; c < 2; ++c) {
                    const Region e = region_of(fig.panel_width(), fig.panel_height(), [&](int x, int y) {
                        const auto hit = hit_sphere(pixel_ray(view.view, view.projection, fig.viewport(0), x, y),
                                                    glm::dvec3(0.0), 1.0);
                        if (!hit) return false;
                        const glm::dvec3 n = hit->normal, l = glm::normalize(light - hit->position),
                                         v = glm::normalize(glm::dvec3(camera.eye) - hit->position);
                        if (glm::dot(n, l) <= 0.0) return false;
                        const double k =
                            c == 0 ? glm::dot(2.0 * glm::dot(l, n) * n - l, v) : glm::dot(n, glm::normalize(l + v));
                        return ks * std::pow(std::max(k, 0.0), double(s)) >= 0.5 * ks;
                    });
                    const Region& m = region[row][c];
                    ex.check(
                        std::abs(m.area - e.area) <= 0.03 * e.area + 3 && std::abs(m.elongation - e.elongation) < 0.05,
                        format("%s, %s: the highlight covers %d pixels with elongation %.2f; the formula: %d, %.2f",
                               light_name[row], c == 0 ? "Phong" : "Blinn", m.area, m.elongation, e.area,
                               e.elongation));
                }
                // The same peak: the mirror point.
                const glm::dvec2 mirror =
                    project(mirror_point(glm::dvec3(0.0), 1.0, glm::vec4(light_at[row], 1.0f), camera.eye), view.view,
                            view.projection, fig.viewport(0));
                double off = 0.0;
                for (int c = 0; c < 3; ++c)
                    off = std::max(
                        off,
                        glm::length(glm::dvec2(region[row][c].peak.x + 0.5, region[row][c].peak.y + 0.5) - mirror));
                ex.check(off <= 1.5, format("%s: Phong's and Blinn's highlights peak at the mirror point (within %.2f "
                                            "pixels)",
                                            light_name[row], off));
                ex.say(
                    format("%s: highlight (specular >= ks / 2) areas %d (Phong 20), %d (Blinn 20), %d (Blinn 80) "
                           "pixels; elongation %.2f, %.2f, %.2f",
                           light_name[row], region[row][0].area, region[row][1].area, region[row][2].area,
                           region[row][0].elongation, region[row][1].elongation, region[row][2].elongation));
            }
            ex.check(region[0][1].area > 3 * region[0][0].area,
                     format("near: at the same exponent Blinn's highlight is larger: %d against %d pixels",
                            region[0][1].area, region[0][0].area));
            ex.check(std::abs(region[0][2].area - region[0][0].area) < 0.1 * region[0][0].area,
                     format("near: Blinn with 4 x the exponent matches Phong: %d against %d pixels", region[0][2].area,
                            region[0][0].area));
            ex.check(
                region[1][0].elongation > region[1][1].elongation + 0.5,
                format("side: the shapes differ: Phong's highlight stretches (elongation %.2f), Blinn's stays rounder "
                       "(%.2f)",
                       region[1][0].elongation, region[1][1].elongation));

            // The exponent that makes them match, found by bisection on the highlight's area.
            for (int row = 0; row < 2; ++row) {
                double lo = s, hi = 12.0 * s;
                for (int it = 0; it < 14; ++it) {
                    const double mid = 0.5 * (lo + hi);
                    Figure probe(1, 1);
                    probe.draw(0, sphere, pipeline(row, LightingModel::opengl, float(mid)));
                    (highlight(probe, 0, ks).area > region[row][0].area ? lo : hi) = mid;
                }
                const double e = 0.5 * (lo + hi);
                if (row == 0)
                    ex.check(e > 3.5 * s && e < 4.5 * s,
                             format("near: the Blinn exponent whose highlight has Phong's area is %.1f = %.2f x 20 "
                                    "(the rule of thumb: 4 x)",
                                    e, e / s));
                else
                    ex.check(e < 3.0 * s,
                             format("side: the Blinn exponent with Phong's highlight area is %.1f = %.2f x 20: "
                                    "the rule of thumb holds only when l is near v",
                                    e, e / s));
            }
            ex.write(fig.framebuffer(), "13_phong_vs_blinn", "Phong (r.v)^20, Blinn (n.h)^20 and (n.h)^80");
        });
}
