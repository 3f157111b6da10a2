#pragma once
// What the numbered examples share. Each example is one figure of the
// lighting and shading lecture: it renders its picture(s) with scanrast,
// writes them as PNG into the directory given as argv[1] (default
// out/gallery), prints what they show, and checks that they show it. A
// failed check makes the example exit with status 1, so every example is
// also a test (examples/CMakeLists.txt registers them with ctest).
//
// Output protocol (read by the gallery program): the first line printed is
// the example's title; every picture written is announced by a line
//   wrote <path>: <caption>
// and every check by a line starting "check ok:" or "CHECK FAILED:".
//
// Conventions are scanrast's: window coordinates with the origin at the
// lower left, y up, pixel centres at +0.5. Panel-local coordinates below are
// window coordinates relative to the panel's lower left corner.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <scanrast/io/image.hpp>
#include <scanrast/scanrast.hpp>

namespace gallery {

using namespace scanrast;

inline constexpr double pi = std::numbers::pi;
inline constexpr const char* font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// ---------------------------------------------------------------------------
// Running an example: title, pictures, checks, exit status.

class Example {
public:
    Example(std::string title, std::filesystem::path out_dir) : out_dir_(std::move(out_dir)) {
        std::filesystem::create_directories(out_dir_);
        std::printf("%s\n", title.c_str());
    }

    const std::filesystem::path& out_dir() const noexcept { return out_dir_; }

    // Prints a line of explanation.
    void say(const std::string& line) const { std::printf("  %s\n", line.c_str()); }

    // Records and prints one check of what the picture is meant to show.
    bool check(bool condition, const std::string& message) {
        std::printf("  %s %s\n", condition ? "check ok:" : "CHECK FAILED:", message.c_str());
        ++checks_;
        if (!condition) ++failures_;
        return condition;
    }

    // Writes `<out_dir>/<name>.png` and announces it with its caption.
    template <class Colour>
    void write(const BasicFramebuffer<Colour>& fb, const std::string& name, const std::string& caption) {
        const std::filesystem::path path = out_dir_ / (name + ".png");
        write_image(path.string(), fb);
        std::printf("  wrote %s: %s\n", path.string().c_str(), caption.c_str());
    }

    int finish() const {
        std::printf("  %d checks, %d failed\n", checks_, failures_);
        std::fflush(stdout);
        return failures_ == 0 ? 0 : 1;
    }

private:
    std::filesystem::path out_dir_;
    int checks_ = 0, failures_ = 0;
};

// main() of an example: `return gallery::run(argc, argv, "01 ...", body);`.
// Exit status 0: every check passed; 1: a check failed; 2: an exception.
inline int run(int argc, char** argv, const std::string& title, const std::function<void(Example&)>& body) {
    try {
        Example ex(title, argc > 1 ? argv[1] : "out/gallery");
        body(ex);
        return ex.finish();
    } catch (const std::exception& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "%s: %s\n", argc > 0 ? argv[0] : "example", e.what());
        return 2;
    }
}

// ---------------------------------------------------------------------------
// Text, drawn with OpenImageIO into a colour buffer (image coordinates: x
// right, y down from the top row, as OIIO takes them).

enum class Align { left, centre, right };

inline int text_width(std::string_view text, int size) {
    const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, size, font_path);
    return r.defined() ? r.width() : int(text.size()) * size / 2;
}

// Draws `text` with its baseline at image row `baseline`. Text is a label,
// not content: a missing font is reported once and the text left out.
template <class Colour>
void draw_text(BasicFramebuffer<Colour>& fb, int x, int baseline, std::string_view text, int size, glm::vec3 colour,
               Align align = Align::left) {
    if (text.empty()) return;
    const OIIO::TypeDesc type = std::is_same_v<Colour, Rgba8> ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT;
    OIIO::ImageBuf buf(OIIO::ImageSpec(fb.width(), fb.height(), 4, type), fb.colour_pixels().data());
    const float c[4] = {colour.r, colour.g, colour.b, 1.0f};
    const auto ax = align == Align::left     ? OIIO::ImageBufAlgo::TextAlignX::Left
                    : align == Align::centre ? OIIO::ImageBufAlgo::TextAlignX::Center
                                             : OIIO::ImageBufAlgo::TextAlignX::Right;
    if (!OIIO::ImageBufAlgo::render_text(buf, x, baseline, text, size, font_path, c, ax)) {
        static bool reported = false;  // say it once
        if (!reported)
            std::fprintf(stderr, "note: no text drawn (%s): is fonts-dejavu-core installed?\n",
                         OIIO::geterror().c_str());
        reported = true;
    }
}

// ---------------------------------------------------------------------------
// A figure: a grid of panels in one float colour buffer, each panel a
// viewport, with a label strip under every panel. Panel i is column
// i % columns of row i / columns, rows counted from the top.

inline constexpr glm::vec4 panel_background{0.0f, 0.0f, 0.0f, 1.0f};
inline constexpr glm::vec3 paper{1.0f, 1.0f, 1.0f};  // gaps and label strips
inline constexpr glm::vec3 ink{0.1f, 0.1f, 0.1f};    // label text

class Figure {
public:
    static constexpr int gap = 4;

    Figure(int columns, int rows, int panel_width = 256, int panel_height = 256, int label_height = 22)
        : columns_(columns),
          rows_(rows),
          pw_(panel_width),
          ph_(panel_height),
          lh_(label_height),
          fb_(gap + columns * (panel_width + gap), gap + rows * (panel_height + label_height + gap)) {
        fb_.clear(glm::vec4(paper, 1.0f), 1.0f);
        for (int i = 0; i < columns_ * rows_; ++i) fill(i, panel_background);
    }

    int panel_width() const noexcept { return pw_; }
    int panel_height() const noexcept { return ph_; }
    float aspect() const noexcept { return float(pw_) / float(ph_); }
    int panels() const noexcept { return columns_ * rows_; }
    FramebufferF& framebuffer() noexcept { return fb_; }
    const FramebufferF& framebuffer() const noexcept { return fb_; }

    // Panel i as a viewport (its lower left corner in window coordinates).
    Viewport viewport(int i) const noexcept {
        const int c = i % columns_, r = i / columns_;
        const int top = gap + r * (ph_ + lh_ + gap);  // image row of the panel's top
        return {gap + c * (pw_ + gap), fb_.height() - (top + ph_), pw_, ph_};
    }

    void fill(int i, glm::vec4 colour) {
        const Viewport v = viewport(i);
        for (int y = v.y; y < v.y + v.height; ++y)
            for (int x = v.x; x < v.x + v.width; ++x) {
                store_colour(fb_.colour(x, y), colour);
                fb_.depth(x, y) = 1.0f;
            }
    }

    // Draws into panel i: the pipeline's viewport is set to the panel.
    Stats draw(int i, const Mesh& mesh, Pipeline p) {
        p.options.viewport = viewport(i);
        return scanrast::draw(fb_, mesh, p);
    }

    // Is the panel-local point p on the panel (at least `margin` pixels in)?
    bool contains(glm::dvec2 p, double margin = 0.0) const noexcept {
        return p.x >= margin && p.y >= margin && p.x < pw_ - margin && p.y < ph_ - margin;
    }

    // Panel-local pixel (x, y), y up.
    glm::vec4 read(int i, int x, int y) const noexcept {
        const Viewport v = viewport(i);
        return fb_.read(v.x + x, v.y + y);
    }
    float depth(int i, int x, int y) const noexcept {
        const Viewport v = viewport(i);
        return fb_.depth(v.x + x, v.y + y);
    }

    // The label under panel i, centred.
    void label(int i, std::string_view text, int size = 14) {
        const Viewport v = viewport(i);
        const int bottom = fb_.height() - v.y;  // image row just below the panel
        draw_text(fb_, v.x + pw_ / 2, bottom + lh_ - 6, text, size, ink, Align::centre);
    }
    // Text inside panel i at panel-local image position (x right, y down from the panel's top).
    void text(int i, int x, int y, std::string_view s, int size, glm::vec3 colour, Align align = Align::left) {
        const Viewport v = viewport(i);
        draw_text(fb_, v.x + x, fb_.height() - (v.y + ph_) + y, s, size, colour, align);
    }

private:
    int columns_, rows_, pw_, ph_, lh_;
    FramebufferF fb_;
};

// ---------------------------------------------------------------------------
// Cameras and the lecture's pipeline settings.

struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 3.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fov_degrees = 45.0f;

    glm::mat4 view() const { return glm::lookAt(eye, target, up); }
    glm::mat4 projection(float aspect) const {
        return glm::perspective(glm::radians(fov_degrees), aspect, 0.1f, 100.0f);
    }
};

// The settings of the lecture's figures: the lecture's Phong model (mirror
// direction), ambient light only from the lights (no global ambient),
// lighting per fragment unless a figure is about the shading mode.
inline Pipeline lecture_pipeline(const Camera& camera, float aspect, Shading shading = Shading::phong) {
    Pipeline p;
    p.view = camera.view();
    p.projection = camera.projection(aspect);
    p.lighting_model = LightingModel::phong;
    p.global_ambient = glm::vec3(0.0f);
    p.options.shading = shading;
    return p;
}

inline const char* name_of(Shading s) {
    return s == Shading::flat ? "flat" : s == Shading::gouraud ? "Gouraud" : "per-pixel Phong";
}

// The sphere most figures use: smooth at 256 pixels.
inline Mesh lecture_sphere(double radius = 1.0) { return uv_sphere(64, 128, radius); }

// A plane tessellated into n x n quads: y = 0, x and z in [-half, half],
// normal +y (front faces up).
inline Mesh floor_grid(float half, int n) {
    Mesh m;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            m.positions.emplace_back(-half + 2.0f * half * float(j) / float(n), 0.0f,
                                     half - 2.0f * half * float(i) / float(n));
            m.normals.emplace_back(0.0f, 1.0f, 0.0f);
        }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const auto a = std::uint32_t(i * (n + 1) + j), b = a + std::uint32_t(n + 1);
            m.indices.insert(m.indices.end(), {a, a + 1, b + 1, a, b + 1, b});
        }
    return m;
}

inline glm::mat4 translation(glm::vec3 t) { return glm::translate(glm::mat4(1.0f), t); }

// ---------------------------------------------------------------------------
// Geometry for the checks: what a pixel sees, computed analytically.

struct Ray {
    glm::dvec3 origin, direction;  // direction unit
};

// The ray through the centre of panel-local pixel (x, y) of viewport v.
inline Ray pixel_ray(const glm::mat4& view, const glm::mat4& projection, const Viewport& v, int x, int y) {
    const glm::dmat4 inv = glm::inverse(glm::dmat4(projection) * glm::dmat4(view));
    const double nx = 2.0 * (x + 0.5) / v.width - 1.0, ny = 2.0 * (y + 0.5) / v.height - 1.0;
    const glm::dvec4 a = inv * glm::dvec4(nx, ny, -1.0, 1.0), b = inv * glm::dvec4(nx, ny, 1.0, 1.0);
    const glm::dvec3 p = glm::dvec3(a) / a.w, q = glm::dvec3(b) / b.w;
    return {p, glm::normalize(q - p)};
}

struct SurfacePoint {
    glm::dvec3 position, normal;
};

// The nearest intersection of a ray with a sphere.
inline std::optional<SurfacePoint> hit_sphere(const Ray& ray, glm::dvec3 centre, double radius) {
    const glm::dvec3 oc = ray.origin - centre;
    const double b = glm::dot(oc, ray.direction), c = glm::dot(oc, oc) - radius * radius;
    const double disc = b * b - c;
    if (disc < 0.0) return std::nullopt;
    const double t = -b - std::sqrt(disc);
    if (t <= 0.0) return std::nullopt;
    const glm::dvec3 p = ray.origin + t * ray.direction;
    return SurfacePoint{p, (p - centre) / radius};
}

// The intersection of a ray with a plane through `point` with unit `normal`.
inline std::optional<SurfacePoint> hit_plane(const Ray& ray, glm::dvec3 point, glm::dvec3 normal) {
    const double d = glm::dot(ray.direction, normal);
    if (std::abs(d) < 1e-12) return std::nullopt;
    const double t = glm::dot(point - ray.origin, normal) / d;
    if (t <= 0.0) return std::nullopt;
    return SurfacePoint{ray.origin + t * ray.direction, normal};
}

// Where a world point lands in viewport v, panel-local window coordinates
// (pixel (x, y) has its centre at (x + 0.5, y + 0.5)).
inline glm::dvec2 project(glm::dvec3 p, const glm::mat4& view, const glm::mat4& projection, const Viewport& v) {
    const glm::dvec4 c = glm::dmat4(projection) * glm::dmat4(view) * glm::dvec4(p, 1.0);
    return {(c.x / c.w + 1.0) * 0.5 * v.width, (c.y / c.w + 1.0) * 0.5 * v.height};
}

// The radius in pixels of a sphere's outline seen straight on (centre on the
// view axis): tan(asin(r / d)) / tan(fov / 2) x height / 2.
inline double outline_radius(double radius, double distance, double fov_degrees, int height) {
    return std::tan(std::asin(radius / distance)) / std::tan(fov_degrees * pi / 360.0) * height / 2.0;
}

// The point of a sphere where the normal bisects the directions to the
// light and to the eye: the peak of the specular term in both Phong's form
// (r = v there) and Blinn's (n = h there). Found by fixed-point iteration.
inline glm::dvec3 mirror_point(glm::dvec3 centre, double radius, const glm::vec4& light, glm::dvec3 eye) {
    glm::dvec3 n = glm::normalize(eye - centre);
    for (int k = 0; k < 200; ++k) {
        const glm::dvec3 p = centre + radius * n;
        const glm::dvec3 l =
            light.w == 0.0f ? glm::normalize(glm::dvec3(light)) : glm::normalize(glm::dvec3(light) - p);
        n = glm::normalize(l + glm::normalize(eye - p));
    }
    return centre + radius * n;
}

// ---------------------------------------------------------------------------
// The lecture's lighting written out once more, in world space and double,
// as the expected value of the checks (independent of lighting.hpp):
//   sum over lights of  ka Ia + att spot (kd Id max(l.n, 0) + ks Is max(r.v, 0)^s),
//   r = 2 (l.n) n - l, specular 0 where l.n <= 0, att = 1 / (a + b d + c d^2),
// plus ke + global ambient x ka, clamped to [0, 1].

struct TermsExpected {
    glm::dvec3 ambient{0.0}, diffuse{0.0}, specular{0.0};
};

inline TermsExpected lecture_terms(const Light& light, const Material& m, glm::dvec3 p, glm::dvec3 n, glm::dvec3 eye) {
    TermsExpected t;
    t.ambient = glm::dvec3(m.ambient) * glm::dvec3(light.ambient);
    const bool directional = light.position.w == 0.0f;
    const glm::dvec3 to_light = directional ? glm::dvec3(light.position) : glm::dvec3(light.position) - p;
    const double d = glm::length(to_light);
    const glm::dvec3 l = to_light / d;
    const double ln = glm::dot(l, n);
    if (ln <= 0.0) return t;
    double k =
        directional
            ? 1.0
            : 1.0 / (light.attenuation.constant + light.attenuation.linear * d + light.attenuation.quadratic * d * d);
    if (light.spot_cutoff != 180.0f && !directional) {
        const double c = glm::dot(-l, glm::normalize(glm::dvec3(light.spot_direction)));
        k *= c < std::cos(light.spot_cutoff * pi / 180.0) ? 0.0 : std::pow(std::max(c, 0.0), light.spot_exponent);
    }
    const glm::dvec3 r = 2.0 * ln * n - l;
    const glm::dvec3 v = glm::normalize(eye - p);
    t.diffuse = k * glm::dvec3(m.diffuse) * glm::dvec3(light.diffuse) * ln;
    t.specular = k * glm::dvec3(m.specular) * glm::dvec3(light.specular) *
                 std::pow(std::max(glm::dot(r, v), 0.0), double(m.shininess));
    return t;
}

inline glm::dvec3 lecture_colour(const std::vector<Light>& lights, const Material& m, glm::dvec3 global_ambient,
                                 glm::dvec3 p, glm::dvec3 n, glm::dvec3 eye) {
    glm::dvec3 c = glm::dvec3(m.emission) + global_ambient * glm::dvec3(m.ambient);
    for (const Light& l : lights) {
        const TermsExpected t = lecture_terms(l, m, p, n, eye);
        c += t.ambient + t.diffuse + t.specular;
    }
    return glm::clamp(c, 0.0, 1.0);
}

// ---------------------------------------------------------------------------
// Small measurements over a panel.

inline double luminance(glm::vec4 c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }
inline double max_channel_difference(glm::dvec3 a, glm::vec4 b) {
    return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// Panels [first, last) of a figure drawn on the fast path against the same
// drawn on the reference: pixels covered (depth written) by both, by one
// only, those whose colours differ by more than 1/255, and the worst difference.
struct PanelComparison {
    int covered = 0, coverage_differs = 0, off = 0;
    double worst = 0.0;
};
inline PanelComparison compare_panels(const Figure& fast, const Figure& ref, int first, int last, int w, int h) {
    PanelComparison c;
    for (int p = first; p < last; ++p)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const bool a = fast.depth(p, x, y) < 1.0f, b = ref.depth(p, x, y) < 1.0f;
                c.coverage_differs += a != b;
                if (!a || !b) continue;
                ++c.covered;
                const double d = max_channel_difference(glm::dvec3(ref.read(p, x, y)), fast.read(p, x, y));
                c.off += d > 1.0 / 255.0;
                c.worst = std::max(c.worst, d);
            }
    return c;
}

struct Peak {
    int x = 0, y = 0;
    double value = -1.0;
};

// The brightest pixel of panel i by `measure` (luminance by default).
inline Peak brightest(const Figure& fig, int i, const std::function<double(glm::vec4)>& measure = luminance) {
    Peak p;
    for (int y = 0; y < fig.panel_height(); ++y)
        for (int x = 0; x < fig.panel_width(); ++x) {
            const double v = measure(fig.read(i, x, y));
            if (v > p.value) p = {x, y, v};
        }
    return p;
}

// How many pixels of panel i satisfy `pred`.
inline int count_pixels(const Figure& fig, int i, const std::function<bool(glm::vec4)>& pred) {
    int n = 0;
    for (int y = 0; y < fig.panel_height(); ++y)
        for (int x = 0; x < fig.panel_width(); ++x) n += pred(fig.read(i, x, y));
    return n;
}

// printf into a std::string (for check messages and labels).
template <class... Args> std::string format(const char* f, Args... args) {
    const int n = std::snprintf(nullptr, 0, f, args...);
    std::string s(std::size_t(std::max(n, 0)), '\0');
    std::snprintf(s.data(), s.size() + 1, f, args...);
    return s;
}

// ---------------------------------------------------------------------------
// Flat 2D drawing onto a panel, by scanrast itself: unlit thin triangles in
// panel pixel coordinates (an orthographic projection onto the panel).

inline void draw_pixels(Figure& fig, int panel, const Mesh& m) {
    Pipeline p;
    p.lighting = false;
    p.projection = glm::ortho(0.0f, float(fig.panel_width()), 0.0f, float(fig.panel_height()), -1.0f, 1.0f);
    p.options.cull = CullMode::none;
    p.options.depth_test = false;
    fig.draw(panel, m, p);
}

// A polyline through panel-local points, `width` pixels wide: one strip of
// quads with mitred joins.
inline void draw_polyline(Figure& fig, int panel, const std::vector<glm::dvec2>& px, glm::vec3 colour, double width) {
    if (px.size() < 2) return;
    const auto unit = [](glm::dvec2 d) {
        const double l = glm::length(d);
        return l > 0.0 ? d / l : glm::dvec2(1.0, 0.0);
    };
    Mesh m;
    const std::size_t n = px.size();
    for (std::size_t k = 0; k < n; ++k) {
        const glm::dvec2 t0 = unit(k > 0 ? px[k] - px[k - 1] : px[k + 1] - px[k]);
        const glm::dvec2 t1 = unit(k + 1 < n ? px[k + 1] - px[k] : px[k] - px[k - 1]);
        const glm::dvec2 n0(-t0.y, t0.x), n1(-t1.y, t1.x);
        const glm::dvec2 miter = glm::dot(n0 + n1, n0 + n1) < 1e-12 ? n1 : unit(n0 + n1);
        const double len = width / 2 / std::max(glm::dot(miter, n1), 0.5);  // the miter at most twice the half width
        for (double s : {-1.0, 1.0}) {
            const glm::dvec2 p = px[k] + s * len * miter;
            m.positions.emplace_back(float(p.x), float(p.y), 0.0f);
            m.colours.push_back(colour);
        }
    }
    for (std::uint32_t k = 0; k + 1 < std::uint32_t(n); ++k) {
        const std::uint32_t a = 2 * k;
        m.indices.insert(m.indices.end(), {a, a + 2, a + 3, a, a + 3, a + 1});
    }
    draw_pixels(fig, panel, m);
}

// A filled axis-aligned rectangle [x0, x1] x [y0, y1], panel-local.
inline void draw_rectangle(Figure& fig, int panel, glm::dvec2 lo, glm::dvec2 hi, glm::vec3 colour) {
    Mesh m = quad({float(lo.x), float(lo.y), 0.0f}, {float(hi.x), float(lo.y), 0.0f}, {float(hi.x), float(hi.y), 0.0f},
                  {float(lo.x), float(hi.y), 0.0f});
    m.normals.clear();
    m.colours.assign(4, colour);
    draw_pixels(fig, panel, m);
}

// Four ticks around a point, leaving the point itself uncovered: marks a
// position without hiding the pixel there.
inline void draw_crosshair(Figure& fig, int panel, glm::dvec2 at, glm::vec3 colour, double gap = 4.0,
                           double arm = 6.0) {
    for (glm::dvec2 d : {glm::dvec2(1, 0), glm::dvec2(-1, 0), glm::dvec2(0, 1), glm::dvec2(0, -1)})
        draw_polyline(fig, panel, {at + gap * d, at + (gap + arm) * d}, colour, 1.5);
}

// ---------------------------------------------------------------------------
// Plots, drawn by scanrast itself with the 2D drawing above: axes and
// ticks as thin quads, a curve as a strip of thin quads through its samples.

class Plot {
public:
    static constexpr int left = 44, right = 12, bottom = 30, top = 14;  // margins, pixels

    Plot(Figure& fig, int panel, double x0, double x1, double y0, double y1)
        : fig_(fig), panel_(panel), x0_(x0), x1_(x1), y0_(y0), y1_(y1) {
        fig.fill(panel, glm::vec4(paper, 1.0f));
    }

    // Data (x, y) to panel-local window coordinates.
    glm::dvec2 to_pixel(double x, double y) const {
        const double w = fig_.panel_width() - left - right, h = fig_.panel_height() - bottom - top;
        return {left + (x - x0_) / (x1_ - x0_) * w, bottom + (y - y0_) / (y1_ - y0_) * h};
    }

    // A straight line from a to b (data coordinates), `width` pixels wide.
    void line(glm::dvec2 a, glm::dvec2 b, glm::vec3 colour, double width = 1.0) { polyline({a, b}, colour, width); }

    // Axes through (x0, y0) with ticks at the given data values, labelled.
    void axes(const std::vector<double>& xticks, const std::vector<double>& yticks, const char* xformat,
              const char* yformat, std::string_view xlabel = {}) {
        const glm::vec3 grid(0.85f), axis(0.2f);
        for (double y : yticks) line({x0_, y}, {x1_, y}, grid, 1.0);
        for (double x : xticks) line({x, y0_}, {x, y1_}, grid, 1.0);
        line({x0_, y0_}, {x1_, y0_}, axis, 1.5);
        line({x0_, y0_}, {x0_, y1_}, axis, 1.5);
        const int h = fig_.panel_height();
        for (double x : xticks) {
            const glm::dvec2 p = to_pixel(x, y0_);
            fig_.text(panel_, int(std::lround(p.x)), h - bottom + 14, format(xformat, x), 11, axis, Align::centre);
        }
        for (double y : yticks) {
            const glm::dvec2 p = to_pixel(x0_, y);
            fig_.text(panel_, left - 4, h - int(std::lround(p.y)) + 4, format(yformat, y), 11, axis, Align::right);
        }
        if (!xlabel.empty())
            fig_.text(panel_, fig_.panel_width() - right, h - bottom + 27, xlabel, 11, axis, Align::right);
    }

    // The curve y = f(x) over [x0, x1], sampled at n + 1 points.
    void curve(const std::function<double(double)>& f, glm::vec3 colour, double width = 2.0, int n = 400) {
        std::vector<glm::dvec2> pts;
        for (int k = 0; k <= n; ++k) {
            const double x = x0_ + (x1_ - x0_) * k / n;
            pts.emplace_back(x, std::clamp(f(x), y0_, y1_));
        }
        polyline(pts, colour, width);
    }

    // A filled square marker of `size` pixels at data point (x, y).
    void marker(double x, double y, glm::vec3 colour, double size = 3.0) {
        const glm::dvec2 c = to_pixel(x, y);
        draw_rectangle(fig_, panel_, c - size / 2, c + size / 2, colour);
    }

    // A legend entry (line sample and text) at panel-local image position (x, y down).
    void legend(int x, int y, std::string_view text, glm::vec3 colour) {
        const int h = fig_.panel_height();
        const glm::dvec2 a(x, h - y + 4.0), b(x + 16.0, h - y + 4.0);  // through the middle of the text
        draw_polyline(fig_, panel_, {a, b}, colour, 2.0);
        fig_.text(panel_, x + 20, y, text, 11, glm::vec3(0.2f));
    }

    // A polyline through data points, as one strip of quads with mitred joins.
    void polyline(const std::vector<glm::dvec2>& data, glm::vec3 colour, double width) {
        std::vector<glm::dvec2> px;
        for (const glm::dvec2& d : data) px.push_back(to_pixel(d.x, d.y));
        draw_polyline(fig_, panel_, px, colour, width);
    }

private:
    Figure& fig_;
    int panel_;
    double x0_, x1_, y0_, y1_;
};

}  // namespace gallery
