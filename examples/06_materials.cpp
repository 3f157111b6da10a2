// Figure 6: materials. A material is its reflection coefficients, separate
// for red, green and blue in every term (ka, kd, ks) and the shininess.
// Brass has yellow diffuse and specular coefficients, polished silver grey
// ones with a tight highlight, black plastic almost no diffuse reflection but
// a white highlight. Then the whole classic table (McReynolds and Blythe).

#include "common.hpp"

using namespace gallery;

namespace {

// Every sample pixel of panel i against the formula; returns the worst difference.
double worst_against_formula(const Figure& fig, int i, const Pipeline& p, const Camera& camera, int step) {
    double worst = 0.0;
    for (int y = step / 2; y < fig.panel_height(); y += step)
        for (int x = step / 2; x < fig.panel_width(); x += step) {
            const auto s = hit_sphere(pixel_ray(p.view, p.projection, fig.viewport(i), x, y), glm::dvec3(0.0), 1.0);
            if (!s || glm::dot(s->normal, glm::normalize(glm::dvec3(camera.eye) - s->position)) < 0.2) continue;
            const glm::dvec3 e =
                lecture_colour(p.lights, p.material, glm::dvec3(p.global_ambient), s->position, s->normal, camera.eye);
            worst = std::max(worst, max_channel_difference(e, fig.read(i, x, y)));
        }
    return worst;
}

}  // namespace

int main(int argc, char** argv) {
    return run(
        argc, argv, "06 Materials: brass, polished silver, black plastic, and the classic table", [](Example& ex) {
            const Camera camera;
            const Mesh sphere = lecture_sphere();
            // As the table is meant to be used: OpenGL's global ambient 0.2 and a white light.
            const auto pipeline_for = [&](const Material& m, float aspect) {
                Pipeline p = lecture_pipeline(camera, aspect);
                p.global_ambient = glm::vec3(0.2f);
                p.lights = {point_light({2.0f, 3.0f, 4.0f}, glm::vec3(1.0f))};
                p.material = m;
                return p;
            };
            ex.say("one white point light at (2, 3, 4), global ambient 0.2; the lecture's Phong model per pixel");

            Figure three(3, 1);
            const materials::Named seed[3] = {{"brass", materials::brass},
                                              {"polished silver", materials::polished_silver},
                                              {"black plastic", materials::black_plastic}};
            const glm::vec4 grey{0.3f, 0.3f, 0.32f, 1.0f};  // so that black materials show
            for (int i = 0; i < 3; ++i) {
                const Pipeline p = pipeline_for(seed[i].material, three.aspect());
                three.fill(i, grey);
                three.draw(i, sphere, p);
                three.label(i, seed[i].name);
                const double worst = worst_against_formula(three, i, p, camera, 8);
                ex.check(worst < 2.0 / 255.0, format("%s: sample pixels match the formula with its RGB coefficients "
                                                     "(worst %.4f)",
                                                     std::string(seed[i].name).c_str(), worst));
            }
            // What makes each look like itself.
            const glm::vec4 brass_body = three.read(0, 110, 100);
            ex.check(brass_body.r > brass_body.g && brass_body.g > 2.0f * brass_body.b,
                     format("brass is yellow: R %.2f > G %.2f > 2 B %.2f away from the highlight", double(brass_body.r),
                            double(brass_body.g), double(brass_body.b)));
            const Peak plastic_peak = brightest(three, 2);
            const glm::vec4 plastic_hi = three.read(2, plastic_peak.x, plastic_peak.y);
            const glm::vec4 plastic_body = three.read(2, 100, 80);
            ex.check(plastic_hi.r > 0.45f && plastic_hi.r == plastic_hi.g && plastic_hi.g == plastic_hi.b &&
                         std::max({plastic_body.r, plastic_body.g, plastic_body.b}) < 0.03f,
                     format("black plastic: a grey-white highlight (%.2f in R, G and B) on an almost black body (%.3f)",
                            double(plastic_hi.r), double(plastic_body.g)));
            // Shininess: the highlight of polished silver (89.6) is smaller than brass's (27.9).
            const auto highlight_area = [&](int i) {
                const Peak pk = brightest(three, i);
                const double body = luminance(three.read(i, 90, 90));
                return count_pixels(three, i, [&](glm::vec4 c) { return luminance(c) > 0.5 * (pk.value + body); });
            };
            const int brass_area = highlight_area(0), silver_area = highlight_area(1);
            ex.check(silver_area < brass_area / 2,
                     format("the highlight of polished silver (shininess 89.6) covers %d pixels, brass's (27.9) %d",
                            silver_area, brass_area));
            ex.write(three.framebuffer(), "06_materials", "brass, polished silver, black plastic");

            // The table.
            constexpr int columns = 5;
            const int rows = int(materials::table.size() + columns - 1) / columns;
            Figure table(columns, rows, 160, 160, 20);
            double worst = 0.0;
            std::string worst_name;
            for (std::size_t k = 0; k < materials::table.size(); ++k) {
                const int i = int(k);
                const Pipeline p = pipeline_for(materials::table[k].material, table.aspect());
                table.fill(i, grey);
                table.draw(i, sphere, p);
                table.label(i, materials::table[k].name, 13);
                const double d = worst_against_formula(table, i, p, camera, 10);
                if (d > worst) worst = d, worst_name = std::string(materials::table[k].name);
            }
            for (int i = int(materials::table.size()); i < table.panels(); ++i) table.fill(i, glm::vec4(paper, 1.0f));
            ex.check(worst < 2.0 / 255.0,
                     format("all %d materials of the table match the formula at their sample pixels "
                            "(worst %.4f, %s)",
                            int(materials::table.size()), worst, worst_name.c_str()));
            ex.write(table.framebuffer(), "06_material_table", "the classic material table");
        });
}
