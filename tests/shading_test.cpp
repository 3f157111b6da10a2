// Per-pixel Phong shading (shading.hpp, Shading::phong in draw()): against
// the per-vertex model at the vertices, against an analytic sphere between
// them, and against the same shader given to draw_indexed by hand.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <scanrast/scanrast.hpp>

namespace {

using namespace scanrast;

double max_difference(glm::vec4 a, glm::vec4 b) {
    return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

// Lights of every kind, with attenuation and ambient, in world space.
std::vector<Light> mixed_lights() {
    Light a = point_light({2.0f, 3.0f, 4.0f}, {1.0f, 0.9f, 0.8f}, {1.0f, 0.05f, 0.01f});
    a.ambient = glm::vec3(0.1f);
    Light b = directional_light({-1.0f, 0.5f, 0.3f}, {0.2f, 0.3f, 0.6f});
    Light c = spot_light({0.0f, 0.0f, 4.0f}, {0.0f, 0.0f, -1.0f}, 25.0f, 6.0f, {0.5f, 0.5f, 0.2f});
    return {a, b, c};
}

Material shiny() { return {{0.2f, 0.1f, 0.05f}, {0.7f, 0.5f, 0.3f}, {0.8f, 0.8f, 0.8f}, {0.02f, 0.0f, 0.0f}, 40.0f}; }

// A bumpy height field whose vertices sit exactly on pixel centres under an
// orthographic projection onto a W x H framebuffer: vertex (i, j) at pixel
// (step i, step j), normals varying.
Mesh pixel_grid(int n, int step) {
    Mesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float x = float(step * i) + 0.5f, y = float(step * j) + 0.5f;
            const float z = 4.0f * std::sin(0.3f * float(i)) * std::cos(0.2f * float(j));
            m.positions.emplace_back(x, y, z - 10.0f);
            m.normals.push_back(glm::normalize(glm::vec3(std::sin(0.7f * float(i)), std::cos(0.5f * float(j)), 1.5f)));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const auto a = std::uint32_t(j * (n + 1) + i), b = a + std::uint32_t(n + 1);
            m.indices.insert(m.indices.end(), {a, a + 1, b + 1, a, b + 1, b});
        }
    return m;
}

struct SphereView {
    int size = 256;
    glm::vec3 eye{0.0f, 0.0f, 3.0f};
    glm::mat4 view = glm::lookAt(glm::vec3(0.0f, 0.0f, 3.0f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    glm::mat4 projection = glm::perspective(glm::radians(45.0f), 1.0f, 0.1f, 100.0f);
};

// The eye-space point and normal of the unit sphere seen at the centre of
// pixel (x, y), or false where the ray misses it.
bool sphere_at_pixel(const SphereView& s, int x, int y, glm::dvec3& p, glm::dvec3& n) {
    const glm::dmat4 inv_p = glm::inverse(glm::dmat4(s.projection));
    const double nx = 2.0 * (x + 0.5) / s.size - 1.0, ny = 2.0 * (y + 0.5) / s.size - 1.0;
    const glm::dvec4 far = inv_p * glm::dvec4(nx, ny, 1.0, 1.0);
    const glm::dvec3 d = glm::normalize(glm::dvec3(far) / far.w);  // from the eye at the origin
    const glm::dvec3 c = glm::dvec3(glm::dmat4(s.view) * glm::dvec4(0.0, 0.0, 0.0, 1.0));
    const double b = glm::dot(d, c), disc = b * b - (glm::dot(c, c) - 1.0);
    if (disc < 0.0) return false;
    p = (b - std::sqrt(disc)) * d;
    n = p - c;
    return true;
}

}  // namespace

TEST_CASE("PhongShader at a vertex gives the vertex stage's colour, for both lighting models") {
    const std::vector<Light> world = mixed_lights();
    const glm::mat4 view = glm::lookAt(glm::vec3(1.0f, 2.0f, 5.0f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    std::vector<Light> eye;
    for (const Light& l : world) eye.push_back(to_eye_space(l, view));
    const Material m = shiny();
    const Mesh sphere = uv_sphere(12, 24);
    const Transform t{glm::rotate(glm::mat4(1.0f), 0.4f, glm::vec3(1.0f, 0.0f, 0.0f)), view,
                      glm::perspective(glm::radians(45.0f), 1.0f, 0.1f, 100.0f)};
    for (LightingModel model : {LightingModel::phong, LightingModel::opengl}) {
        CAPTURE(int(model));
        const VertexShading s{true, &m, {eye, glm::vec3(0.2f), model}};
        std::vector<ClipVertex> v;
        vertex_stage(sphere, t, s, v);
        const PhongShader shade{s.environment, &m};
        double worst = 0.0, worst_scaled = 0.0;
        for (const ClipVertex& cv : v) {
            Fragment f;
            f.eye_position = cv.eye_position;
            f.eye_normal = cv.eye_normal;
            worst = std::max(worst, max_difference(shade(f), cv.colour));
            f.eye_normal = 0.6f * cv.eye_normal;  // interpolated normals are short: renormalised
            worst_scaled = std::max(worst_scaled, max_difference(shade(f), cv.colour));
        }
        CHECK(worst < 1e-5);  // renormalising a unit normal may move it by an ulp
        CHECK(worst_scaled < 1e-5);
    }
}

TEST_CASE("a zero interpolated normal gets emission and ambient only") {
    const std::vector<Light> lights = mixed_lights();
    const Material m = shiny();
    const PhongShader shade{{lights, glm::vec3(0.3f), LightingModel::phong}, &m};
    Fragment f;
    f.eye_position = {0.1f, 0.2f, -3.0f};
    f.eye_normal = glm::vec3(0.0f);
    glm::vec3 expected = m.emission + glm::vec3(0.3f) * m.ambient;
    for (const Light& l : lights) expected += m.ambient * l.ambient;
    CHECK(max_difference(shade(f), glm::vec4(expected, 1.0f)) < 1e-6);
}

TEST_CASE("draw() with Shading::phong equals Gouraud at every pixel that holds a vertex") {
    const int step = 7, n = 30, size = step * n + 8;
    const Mesh grid = pixel_grid(n, step);
    Pipeline p;
    p.projection = glm::ortho(0.0f, float(size), 0.0f, float(size), 0.0f, 100.0f);
    p.lights = mixed_lights();
    p.lights[0].position = {100.0f, 120.0f, 40.0f, 1.0f};
    p.lights[2] = spot_light({100.0f, 100.0f, 30.0f}, {0.0f, 0.0f, -1.0f}, 60.0f, 2.0f, {0.5f, 0.5f, 0.2f});
    p.material = shiny();
    for (LightingModel model : {LightingModel::phong, LightingModel::opengl}) {
        CAPTURE(int(model));
        p.lighting_model = model;
        FramebufferF gouraud(size, size), phong(size, size);
        gouraud.clear({0.0f, 0.0f, 0.0f, 0.0f});
        phong.clear({0.0f, 0.0f, 0.0f, 0.0f});
        p.options.shading = Shading::gouraud;
        draw(gouraud, grid, p);
        p.options.shading = Shading::phong;
        draw(phong, grid, p);
        double at_vertices = 0.0, elsewhere = 0.0;
        int vertices = 0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const double d = max_difference(gouraud.read(x, y), phong.read(x, y));
                // Each pixel on a vertex belongs to one of the triangles around it (the
                // fill rule); those on the right and top borders to none.
                const bool on_vertex = x % step == 0 && y % step == 0 && x < step * n && y < step * n;
                if (on_vertex) {
                    at_vertices = std::max(at_vertices, d);
                    ++vertices;
                    CHECK(gouraud.read(x, y).a == 1.0f);  // covered
                } else {
                    elsewhere = std::max(elsewhere, d);
                }
            }
        CHECK(vertices == n * n);
        CHECK(at_vertices < 1e-5);
        CHECK(elsewhere > 0.02);  // between the vertices the two modes differ
    }
}

TEST_CASE("per-pixel Phong on a coarse sphere matches the analytic sphere; Gouraud does not") {
    const SphereView s;
    Pipeline p;
    p.view = s.view;
    p.projection = s.projection;
    p.lighting_model = LightingModel::phong;
    p.global_ambient = glm::vec3(0.1f);
    p.lights = {point_light({2.0f, 2.5f, 4.0f}, glm::vec3(1.0f))};
    p.material = {{0.2f, 0.2f, 0.2f}, {0.5f, 0.4f, 0.3f}, {0.5f, 0.5f, 0.5f}, {0.0f, 0.0f, 0.0f}, 40.0f};
    const Mesh sphere = uv_sphere(24, 48);
    const std::vector<Light> eye_lights = eye_space_lights(p);
    const LightingEnvironment env{eye_lights, p.global_ambient, p.lighting_model};

    const auto errors = [&](Shading mode, double& worst, double& mean) {
        FramebufferF fb(s.size, s.size);
        fb.clear({0.0f, 0.0f, 0.0f, 1.0f});
        p.options.shading = mode;
        draw(fb, sphere, p);
        worst = mean = 0.0;
        int n = 0;
        for (int y = 0; y < s.size; ++y)
            for (int x = 0; x < s.size; ++x) {
                glm::dvec3 q, nrm;
                if (!sphere_at_pixel(s, x, y, q, nrm) || fb.depth(x, y) == 1.0f) continue;
                // Away from the outline, where the facets' sag moves what a pixel sees.
                if (glm::dot(nrm, -glm::normalize(q)) < 0.5) continue;
                const glm::vec3 expected = illuminate(env, p.material, glm::vec3(q), glm::vec3(nrm));
                const double d = max_difference(fb.read(x, y), glm::vec4(expected, 1.0f));
                worst = std::max(worst, d);
                mean += d;
                ++n;
            }
        mean /= n;
        CHECK(n > 20000);
    };
    double phong_worst = 0, phong_mean = 0, gouraud_worst = 0, gouraud_mean = 0;
    errors(Shading::phong, phong_worst, phong_mean);
    errors(Shading::gouraud, gouraud_worst, gouraud_mean);
    INFO("phong: worst " << phong_worst << " mean " << phong_mean << "; gouraud: worst " << gouraud_worst << " mean "
                         << gouraud_mean);
    CHECK(phong_worst < 0.02);
    CHECK(phong_mean < 0.002);
    CHECK(gouraud_worst > 5.0 * phong_worst);
}

TEST_CASE("per-pixel Phong's highlight peaks within a pixel of the sphere's mirror point") {
    const SphereView s;
    Pipeline p;
    p.view = s.view;
    p.projection = s.projection;
    p.lighting_model = LightingModel::phong;
    p.global_ambient = glm::vec3(0.0f);
    p.material = {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.8f, 0.8f, 0.8f}, {0.0f, 0.0f, 0.0f}, 60.0f};
    const glm::dvec3 light(1.5, 2.0, 4.0), eye(s.eye);
    p.lights = {point_light(glm::vec3(light), glm::vec3(1.0f))};
    // The mirror point: the normal bisects the directions to light and eye.
    glm::dvec3 n = glm::normalize(eye);
    for (int k = 0; k < 100; ++k) n = glm::normalize(glm::normalize(light - n) + glm::normalize(eye - n));
    const glm::dvec4 c = glm::dmat4(s.projection) * glm::dmat4(s.view) * glm::dvec4(n, 1.0);
    const glm::dvec2 mirror((c.x / c.w + 1.0) * 0.5 * s.size, (c.y / c.w + 1.0) * 0.5 * s.size);
    // From 12 stacks on: coarser facets lie so far inside the sphere (1 -
    // cos(pi / 16) = 0.02 at 8 stacks) that the surface itself, not the
    // shading, moves the peak by a pixel or two.
    for (int stacks : {12, 16, 32, 64}) {
        CAPTURE(stacks);
        FramebufferF fb(s.size, s.size);
        fb.clear({0.0f, 0.0f, 0.0f, 1.0f});
        p.options.shading = Shading::phong;
        draw(fb, uv_sphere(stacks, 2 * stacks), p);
        int bx = 0, by = 0;
        for (int y = 0; y < s.size; ++y)
            for (int x = 0; x < s.size; ++x)
                if (fb.read(x, y).g > fb.read(bx, by).g) bx = x, by = y;
        const double dist = glm::length(glm::dvec2(bx + 0.5, by + 0.5) - mirror);
        CAPTURE(dist);
        CHECK(dist <= 1.0);
        CHECK(fb.read(bx, by).g > 0.97f * 0.8f);  // the peak of ks Is (r.v)^s is ks Is
    }
}

TEST_CASE("draw() with Shading::phong is PhongShader given to draw_indexed with the eye-space lights") {
    const SphereView s;
    Pipeline p;
    p.view = s.view;
    p.projection = s.projection;
    p.lights = mixed_lights();
    p.material = shiny();
    p.options.shading = Shading::phong;
    // draw_indexed is the reference; the fast path's per-pixel Phong is held to it in renderer_test.
    p.options.path = scanrast::Path::reference;
    const Mesh sphere = uv_sphere(16, 32);
    for (LightingModel model : {LightingModel::phong, LightingModel::opengl}) {
        p.lighting_model = model;
        Framebuffer a(128, 128), b(128, 128);
        a.clear({0.0f, 0.0f, 0.0f, 1.0f});
        b.clear({0.0f, 0.0f, 0.0f, 1.0f});
        draw(a, sphere, p);
        const std::vector<Light> eye = eye_space_lights(p);
        const VertexShading vs{true, &p.material, {eye, p.global_ambient, model}};
        std::vector<ClipVertex> v;
        vertex_stage(sphere, {p.model, p.view, p.projection}, vs, v);
        draw_indexed(b, std::span<const ClipVertex>(v), std::span<const std::uint32_t>(sphere.indices), p.options,
                     PhongShader{vs.environment, &p.material});
        CHECK(std::equal(a.colour_pixels().begin(), a.colour_pixels().end(), b.colour_pixels().begin()));
    }
}

TEST_CASE("Shading::phong without lighting draws the interpolated vertex colours, as Gouraud does") {
    Mesh tri;
    tri.positions = {{-0.8f, -0.8f, 0.0f}, {0.8f, -0.7f, 0.0f}, {0.0f, 0.9f, 0.0f}};
    tri.colours = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
    tri.indices = {0, 1, 2};
    Pipeline p;
    p.lighting = false;
    p.options.path = Path::reference;  // the reference's Gouraud, as Shading::phong is always drawn by the reference
    Framebuffer a(64, 64), b(64, 64);
    a.clear({0.0f, 0.0f, 0.0f, 1.0f});
    b.clear({0.0f, 0.0f, 0.0f, 1.0f});
    p.options.shading = Shading::gouraud;
    draw(a, tri, p);
    p.options.shading = Shading::phong;
    draw(b, tri, p);
    CHECK(std::equal(a.colour_pixels().begin(), a.colour_pixels().end(), b.colour_pixels().begin()));
}

// Tiny triangles lit per pixel: with AVX-512 they are drawn 16 at a time
// (the group rasterizer, which records each pixel's triangle instead of a
// colour); at every width the coverage is the reference's exactly and the
// colours agree within 1/255. Two overlapping dense spheres, so that runs of
// tiny triangles hide each other, with depth less and lequal.
TEST_CASE("Shading::phong on tiny triangles (the group rasterizer, lit per pixel): as the reference") {
    const Mesh dense = uv_sphere(96, 192);  // at 160 x 120, triangles of a pixel or two
    for (const DepthFunc func : {DepthFunc::less, DepthFunc::lequal}) {
        CAPTURE(int(func));
        Framebuffer fast(160, 120), ref(160, 120);
        Stats sf, sr;
        for (Framebuffer* fb : {&fast, &ref}) {
            fb->clear({0.1f, 0.1f, 0.1f, 1.0f}, 1.0f);
            Pipeline p;
            p.view = glm::lookAt(glm::vec3(0.0f, 0.0f, 4.0f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
            p.projection = glm::perspective(glm::radians(40.0f), 160.0f / 120.0f, 0.5f, 10.0f);
            p.lights = mixed_lights();
            p.material = shiny();
            p.options.shading = Shading::phong;
            p.options.depth_func = func;
            p.options.path = fb == &fast ? Path::fast : Path::reference;
            Stats& s = fb == &fast ? sf : sr;
            for (const float dx : {-0.4f, 0.4f}) {
                p.model = glm::translate(glm::mat4(1.0f), glm::vec3(dx, 0.1f * dx, 0.0f));
                s += draw(*fb, dense, p);
            }
        }
        CHECK(sf.fragments_passed == sr.fragments_passed);
        int worst = 0, coverage = 0;
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 160; ++x) {
                const Rgba8 a = fast.colour(x, y), b = ref.colour(x, y);
                worst = std::max({worst, std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
                coverage += (fast.depth(x, y) < 1.0f) != (ref.depth(x, y) < 1.0f);
            }
        CHECK(coverage == 0);
        CHECK(worst <= 1);
        CHECK(sf.fragments_passed > 10000);  // both spheres drawn
    }
}
