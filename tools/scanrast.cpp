// The scanrast command:
//   scanrast scene NAME --out FILE [--lighting phong|opengl] [--size WxH] [--path reference|fast] [--threads N]
//   scanrast raw IN.txt OUT.png [--depth OUT.f32] [--format xyzwrgb|xyzwrgba|xyzwrgbauv] [--texture FILE]
//                [--min FILTER] [--mag nearest|linear] [--wrap repeat|clamp|mirror] [--blend none|alpha|add]
//                [--depth-test on|off] [--depth-write on|off] [--clear R,G,B,A] [--path reference|fast] [--threads N]
//   scanrast bench [--scene NAME]... [--frames N] [--threads N] [--path reference|fast] [--lighting phong|opengl]
//                  [--shading flat|gouraud|phong]
//   scanrast bench --model FILE [--size WxH] [--frames N] [--threads N] [--path ...] [--lighting ...] [--shading ...]
//   scanrast render MODEL --out FILE [--size WxH] [--shading flat|gouraud|phong] [--lighting phong|opengl]
//                   [--eye X,Y,Z] [--at X,Y,Z] [--fov DEG] [--threads N] [--path reference|fast] [--depth FILE]
// Bad arguments or files: one line on stderr naming the problem, exit code 2.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include <exception>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <scanrast/io/image.hpp>
#include <scanrast/io/model.hpp>
#include <scanrast/io/raw.hpp>
#include <scanrast/scanrast.hpp>

namespace {

constexpr int exit_bad_input = 2;

struct Size {
    int width = 0, height = 0;
};

// "WxH" with both in 1..max_framebuffer_size.
Size parse_size(const std::string& s) {
    const std::size_t x = s.find('x');
    std::size_t used_w = 0, used_h = 0;
    Size size;
    try {
        if (x == std::string::npos) throw std::invalid_argument("no x");
        const std::string w = s.substr(0, x), h = s.substr(x + 1);
        size.width = std::stoi(w, &used_w);
        size.height = std::stoi(h, &used_h);
        if (used_w != w.size() || used_h != h.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
        throw scanrast::error("--size '" + s + "' is not WxH (e.g. 640x480)");
    }
    scanrast::validate_size(size.width, size.height, "--size");
    return size;
}

// One value of an option that takes a name: the name, its value, and for a
// name that is known but not drawn yet, why (the error says so instead).
template <class T> struct Choice {
    const char* name;
    T value;
    const char* refused = nullptr;
};

constexpr Choice<scanrast::LightingModel> lightings[] = {{"phong", scanrast::LightingModel::phong},
                                                         {"opengl", scanrast::LightingModel::opengl}};
constexpr Choice<scanrast::Shading> shadings[] = {
    {"flat", scanrast::Shading::flat}, {"gouraud", scanrast::Shading::gouraud}, {"phong", scanrast::Shading::phong}};
constexpr Choice<scanrast::Path> paths[] = {{"reference", scanrast::Path::reference}, {"fast", scanrast::Path::fast}};

// The llvmpipe reference program's raw-mode options, with its meanings.
constexpr Choice<scanrast::RawFormat> raw_formats[] = {{"xyzwrgb", scanrast::RawFormat::xyzwrgb},
                                                       {"xyzwrgba", scanrast::RawFormat::xyzwrgba},
                                                       {"xyzwrgbauv", scanrast::RawFormat::xyzwrgbauv}};
constexpr Choice<scanrast::Filter> min_filters[] = {
    {"nearest", scanrast::Filter::nearest},
    {"linear", scanrast::Filter::linear},
    {"nearest_mipmap_nearest", scanrast::Filter::nearest_mipmap_nearest},
    {"linear_mipmap_nearest", scanrast::Filter::linear_mipmap_nearest},
    {"nearest_mipmap_linear", scanrast::Filter::nearest_mipmap_linear},
    {"linear_mipmap_linear", scanrast::Filter::linear_mipmap_linear}};
constexpr Choice<scanrast::Filter> mag_filters[] = {{"nearest", scanrast::Filter::nearest},
                                                    {"linear", scanrast::Filter::linear}};
constexpr Choice<scanrast::Wrap> wraps[] = {{"repeat", scanrast::Wrap::repeat},
                                            {"clamp", scanrast::Wrap::clamp_to_edge},
                                            {"mirror", scanrast::Wrap::mirrored_repeat}};
constexpr Choice<scanrast::BlendMode> blends[] = {
    {"none", scanrast::BlendMode::none}, {"alpha", scanrast::BlendMode::alpha}, {"add", scanrast::BlendMode::additive}};
constexpr Choice<bool> on_off[] = {{"on", true}, {"off", false}};

// The value named `s`; else "OPTION must be A, B or C, not 'S'".
template <class T, std::size_t N>
T parse_choice(const std::string& option, const Choice<T> (&choices)[N], const std::string& s) {
    for (const Choice<T>& c : choices) {
        if (s != c.name) continue;
        if (c.refused) throw scanrast::error(option + " " + s + " " + c.refused);
        return c.value;
    }
    std::string names;
    for (std::size_t i = 0; i < N; ++i)
        names += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(choices[i].name);
    throw scanrast::error(option + " must be " + names + ", not '" + s + "'");
}

// The name of `value`, as parse_choice reads it.
template <class T, std::size_t N> const char* choice_name(const Choice<T> (&choices)[N], T value) {
    for (const Choice<T>& c : choices)
        if (!c.refused && c.value == value) return c.name;
    return "?";
}

// Exactly `count` comma-separated numbers, each one `accept` takes, into out.
template <class Accept> bool parse_numbers(const std::string& s, int count, float* out, Accept&& accept) {
    std::size_t start = 0;
    for (int n = 0; n < count; ++n) {
        const std::size_t comma = s.find(',', start);
        if ((comma == std::string::npos) != (n == count - 1)) return false;
        const std::string part = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        char* end = nullptr;
        const double v = std::strtod(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !accept(v)) return false;
        out[n] = float(v);
        start = comma + 1;
    }
    return true;
}

// "R,G,B,A": four numbers in [0, 1].
glm::vec4 parse_clear(const std::string& s) {
    glm::vec4 c(0.0f);
    if (!parse_numbers(s, 4, &c[0], [](double v) { return v >= 0.0 && v <= 1.0; }))  // NaN fails the comparisons
        throw scanrast::error("--clear '" + s + "' is not R,G,B,A (four numbers in [0, 1])");
    return c;
}

// "X,Y,Z": three finite numbers.
glm::vec3 parse_vec3(const std::string& option, const std::string& s) {
    glm::vec3 v(0.0f);
    if (!parse_numbers(s, 3, &v[0], [](double x) { return std::isfinite(x) && std::abs(x) < 1e30; }))
        throw scanrast::error(option + " '" + s + "' is not X,Y,Z (three finite numbers)");
    return v;
}

// How `scanrast render` and `bench --model` look at a model. Unless given,
// the camera looks at the centre of the model's bounding sphere from the
// direction (0.5, 0.35, 1) (front, right, above, for a y-up model), far
// enough for the sphere to fill the smaller field of view with a 5% margin;
// near and far planes enclose the sphere. Lit by a rig fixed to the camera,
// two white directional lights: a key light (0.8) from the upper left behind
// the camera, a fill light (0.35) from the lower right; global ambient 0.2.
struct ModelCamera {
    std::optional<glm::vec3> eye, at;
    float fov_degrees = 45.0f;
};

scanrast::Pipeline model_view(const scanrast::Model& model, int width, int height, const ModelCamera& camera,
                              scanrast::LightingModel lighting, const scanrast::Options& options) {
    const scanrast::BoundingSphere sphere = scanrast::bounding_sphere(model);
    const float r = sphere.radius > 0.0f ? sphere.radius : 1.0f;
    const float aspect = float(width) / float(height);
    const float fovy = glm::radians(camera.fov_degrees);
    const float fov_smaller = aspect >= 1.0f ? fovy : 2.0f * std::atan(std::tan(0.5f * fovy) * aspect);
    const glm::vec3 at = camera.at.value_or(sphere.centre);
    const glm::vec3 eye = camera.eye.value_or(at + glm::normalize(glm::vec3(0.5f, 0.35f, 1.0f)) * 1.05f * r /
                                                       std::sin(0.5f * fov_smaller));
    if (glm::distance(eye, at) == 0.0f) throw scanrast::error("--eye and --at are the same point");
    const glm::vec3 back = glm::normalize(eye - at);
    const glm::vec3 up = std::abs(back.y) > 0.999f ? glm::vec3(0.0f, 0.0f, -1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    const glm::vec3 right = glm::normalize(glm::cross(up, back)), true_up = glm::cross(back, right);
    const float dist = glm::distance(eye, sphere.centre);
    const float far_plane = dist + 1.01f * r;
    const float near_plane = std::max({dist - 1.01f * r, far_plane * 1e-4f});
    scanrast::Pipeline p;
    p.view = glm::lookAt(eye, at, up);
    p.projection = glm::perspective(fovy, aspect, near_plane, far_plane);
    p.lights = {scanrast::directional_light(glm::normalize(-0.5f * right + 0.8f * true_up + back), glm::vec3(0.8f)),
                scanrast::directional_light(glm::normalize(0.7f * right - 0.2f * true_up + 0.6f * back),
                                            glm::vec3(0.35f))};
    p.lighting_model = lighting;
    p.options = options;
    return p;
}

constexpr glm::vec4 model_background{0.2f, 0.2f, 0.22f, 1.0f};

scanrast::Stats render_model(const scanrast::Model& model, scanrast::Framebuffer& fb, const scanrast::Pipeline& p) {
    fb.clear(model_background, 1.0f);
    return scanrast::draw(fb, model, p);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// 3 warm-up frames, then `frames` timed ones; the reference program's line.
template <class Frame>
void time_frames(const std::string& name, int width, int height, std::size_t tris, int frames, int threads,
                 const Frame& frame) {
    for (int f = 0; f < 3; ++f) frame();
    std::vector<double> ms;
    for (int f = 0; f < frames; ++f) {
        const auto t0 = std::chrono::steady_clock::now();
        frame();
        const auto t1 = std::chrono::steady_clock::now();
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    const double med = median(ms), mn = *std::min_element(ms.begin(), ms.end());
    std::printf("scene=%s w=%d h=%d tris=%zu median_ms=%.3f min_ms=%.3f mtris_per_s=%.6g threads=%d\n", name.c_str(),
                width, height, tris, med, mn, double(tris) / (med * 1e-3) / 1e6, threads);
    std::fflush(stdout);
}

// The benchmark scenes as the llvmpipe reference program times them: 3
// warm-up frames, then `frames` timed whole frames (clear to the pixels in
// memory), one line per scene in the same format.
void run_bench(const std::vector<std::string>& names, int frames, int threads, scanrast::Path path,
               scanrast::LightingModel model, scanrast::Shading shading) {
    scanrast::Renderer renderer(threads);
    scanrast::Options options;
    options.path = path;
    options.shading = shading;
    options.threads = renderer.threads();
    // Which of the fast path's compiled variants runs (stdout keeps the reference program's lines).
    std::string runnable;
    for (const int w : scanrast::available_simd_widths()) runnable += (runnable.empty() ? "" : " ") + std::to_string(w);
    std::fprintf(stderr,
                 "scanrast bench: simd=%s width=%d shading=%s (this CPU and build run widths %s; "
                 "SCANRAST_SIMD_WIDTH chooses)\n",
                 renderer.simd_name(), renderer.simd_width(), choice_name(shadings, shading), runnable.c_str());
    for (const std::string& name : names) {
        const scanrast::Scene s = scanrast::make_scene(name);
        scanrast::Framebuffer fb(s.width, s.height);
        const auto frame = [&] {
            if (path == scanrast::Path::fast)
                scanrast::render(s, fb, renderer, model, options);
            else
                scanrast::render(s, fb, model, options);
        };
        time_frames(name, s.width, s.height, s.triangle_count(), frames, renderer.threads(), frame);
    }
}

// `bench --model`: the same line, scene= the file's base name, the frame as
// `scanrast render` draws it.
void run_bench_model(const std::string& file, Size size, int frames, int threads, scanrast::Path path,
                     scanrast::LightingModel lighting, scanrast::Shading shading) {
    const scanrast::Model model = scanrast::load_model(file);
    scanrast::Options options;
    options.path = path;
    options.shading = shading;
    options.threads = scanrast::fast::thread_count(threads);
    const scanrast::Pipeline p = model_view(model, size.width, size.height, {}, lighting, options);
    scanrast::Framebuffer fb(size.width, size.height);
    std::fprintf(stderr, "scanrast bench: model %s, %zu draws, shading=%s\n", file.c_str(), model.draws.size(),
                 choice_name(shadings, shading));
    time_frames(std::filesystem::path(file).stem().string(), size.width, size.height, model.triangle_count(), frames,
                options.threads, [&] { render_model(model, fb, p); });
}

void print_stats(const std::string& what, int w, int h, const scanrast::Stats& s) {
    std::printf(
        "%s: %dx%d triangles=%llu rasterized=%llu culled=%llu clipped=%llu outside=%llu degenerate=%llu "
        "non_finite=%llu fragments=%llu passed=%llu\n",
        what.c_str(), w, h, (unsigned long long)s.triangles_in, (unsigned long long)s.rasterized,
        (unsigned long long)s.culled, (unsigned long long)s.clipped, (unsigned long long)s.outside,
        (unsigned long long)s.degenerate, (unsigned long long)s.dropped_non_finite,
        (unsigned long long)s.fragments_shaded, (unsigned long long)s.fragments_passed);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"scanrast: a software rasterizer for lit triangle meshes"};
    app.require_subcommand(1);

    std::string scene_name, out_file, lighting = "opengl", size;
    CLI::App* scene = app.add_subcommand("scene", "render one of the standard scenes");
    scene->add_option("NAME", scene_name, "sphere | sphere-8lights | dense | fill | field | textured | blend")->required();
    scene->add_option("--out", out_file, "output image; the format follows the extension")->required();
    scene->add_option("--lighting", lighting, "phong | opengl (default opengl)");
    scene->add_option("--size", size, "framebuffer size WxH (default: the scene's)");
    std::string path = "fast";
    int threads = 1;
    scene->add_option("--path", path, "reference | fast (default fast)");
    scene->add_option("--threads", threads, "fast path threads, 0 = every hardware thread (default 1)");

    std::string raw_in, raw_out, raw_depth, raw_format = "xyzwrgb", raw_blend = "none", raw_depth_test = "on",
                                            raw_depth_write = "on", raw_clear = "0,0,0,1", raw_path = "reference";
    CLI::App* raw = app.add_subcommand("raw", "render raw clip-space triangles (no lighting, no culling, depth LESS)");
    std::string raw_texture, raw_min, raw_mag, raw_wrap;
    raw->add_option("IN", raw_in,
                    "input: 'W H', then 21 numbers per triangle (24, 30 with --format xyzwrgba, xyzwrgbauv)")
        ->required();
    raw->add_option("OUT", raw_out, "output image")->required();
    raw->add_option("--depth", raw_depth, "also write depth: W x H float32, bottom row first");
    raw->add_option("--format", raw_format, "xyzwrgb | xyzwrgba | xyzwrgbauv (per vertex; default xyzwrgb, alpha 1)");
    raw->add_option("--texture", raw_texture,
                    "texture image (needed by xyzwrgbauv): colour x texel, file's bottom row v = 0");
    raw->add_option("--min", raw_min, "nearest | linear | {nearest,linear}_mipmap_{nearest,linear}; default linear");
    raw->add_option("--mag", raw_mag, "nearest | linear; default linear");
    raw->add_option("--wrap", raw_wrap, "repeat | clamp | mirror (s and t); default repeat");
    raw->add_option("--blend", raw_blend, "none | alpha (src alpha, 1 - src alpha) | add (1, 1); default none");
    raw->add_option("--depth-test", raw_depth_test, "on | off (off also stops depth writes); default on");
    raw->add_option("--depth-write", raw_depth_write, "on | off; default on");
    raw->add_option("--clear", raw_clear, "clear colour R,G,B,A, each in [0, 1]; default 0,0,0,1");
    raw->add_option("--path", raw_path, "reference | fast (default reference)");
    raw->add_option("--threads", threads, "fast path threads, 0 = every hardware thread (default 1)");

    const std::string first = argc >= 2 ? argv[1] : "";
    if (!first.empty() && first[0] != '-' && first != "scene" && first != "raw" && first != "bench" &&
        first != "render") {
        std::fprintf(stderr, "scanrast: unknown command '%s' (scene, raw, bench, render)\n", argv[1]);
        return exit_bad_input;
    }
    std::vector<std::string> bench_scenes;
    int frames = 20;
    CLI::App* bench = app.add_subcommand("bench", "time the standard scenes (lines as the llvmpipe reference prints)");
    bench->add_option("--scene", bench_scenes, "a scene to time (repeatable; default all seven)");
    bench->add_option("--frames", frames, "timed frames after 3 warm-up frames (default 20)");
    bench->add_option("--threads", threads, "threads, 0 = every hardware thread (default 1)");
    bench->add_option("--path", path, "reference | fast (default fast)");
    bench->add_option("--lighting", lighting, "phong | opengl (default opengl)");
    std::string shading = "gouraud";
    bench->add_option("--shading", shading, "flat | gouraud | phong (per pixel; default gouraud)");
    std::string bench_model;
    bench->add_option("--model", bench_model, "time a model file (.obj, .gltf, .glb) as `render` draws it");
    bench->add_option("--size", size, "with --model: framebuffer size WxH (default 800x600)");

    std::string model_file, render_out, render_depth, eye, at;
    float fov = 45.0f;
    CLI::App* render = app.add_subcommand("render", "render a model file (.obj, .gltf, .glb)");
    render->add_option("MODEL", model_file, "the model file")->required();
    render->add_option("--out", render_out, "output image; the format follows the extension")->required();
    render->add_option("--size", size, "framebuffer size WxH (default 800x600)");
    render->add_option("--shading", shading, "flat | gouraud | phong (per pixel; default gouraud)");
    render->add_option("--lighting", lighting, "phong | opengl (default opengl)");
    render->add_option("--eye", eye, "camera position X,Y,Z (default: framing the model's bounding sphere)");
    render->add_option("--at", at, "point looked at X,Y,Z (default: the bounding sphere's centre)");
    render->add_option("--fov", fov, "vertical field of view in degrees, in (0, 180) (default 45)");
    render->add_option("--threads", threads, "fast path threads, 0 = every hardware thread (default 1)");
    render->add_option("--path", path, "reference | fast (default fast)");
    render->add_option("--depth", render_depth, "also write the depth as a float image (EXR, TIFF keep floats)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "scanrast: %s\n", e.what());
        return exit_bad_input;
    }

    try {
        if (*scene) {
            const scanrast::LightingModel model = parse_choice("--lighting", lightings, lighting);
            const scanrast::Scene s = scanrast::make_scene(scene_name);
            const Size fb_size = size.empty() ? Size{s.width, s.height} : parse_size(size);
            scanrast::Framebuffer fb(fb_size.width, fb_size.height);
            scanrast::Options options;
            options.path = parse_choice("--path", paths, path);
            options.threads = threads;
            if (threads < 0) throw scanrast::error("--threads must be >= 0");
            const scanrast::Stats stats = scanrast::render(s, fb, model, options);
            scanrast::write_image(out_file, fb);
            print_stats(out_file, fb.width(), fb.height(), stats);
        } else if (*raw) {
            const scanrast::RawFormat format = parse_choice("--format", raw_formats, raw_format);
            scanrast::RawOptions options;
            options.blend = parse_choice("--blend", blends, raw_blend);
            options.depth_test = parse_choice("--depth-test", on_off, raw_depth_test);
            options.depth_write = parse_choice("--depth-write", on_off, raw_depth_write);
            options.clear = parse_clear(raw_clear);
            options.path = parse_choice("--path", paths, raw_path);
            options.threads = threads;
            if (threads < 0) throw scanrast::error("--threads must be >= 0");
            const bool textured = format == scanrast::RawFormat::xyzwrgbauv;
            if (textured != !raw_texture.empty())
                throw scanrast::error(textured ? "--format xyzwrgbauv needs --texture"
                                               : "--texture needs --format xyzwrgbauv");
            if (raw_texture.empty() && !(raw_min.empty() && raw_mag.empty() && raw_wrap.empty()))
                throw scanrast::error("--min, --mag and --wrap need --texture");
            scanrast::Sampler& sampler = options.sampler;
            if (!raw_min.empty()) sampler.min_filter = parse_choice("--min", min_filters, raw_min);
            if (!raw_mag.empty()) sampler.mag_filter = parse_choice("--mag", mag_filters, raw_mag);
            if (!raw_wrap.empty()) sampler.wrap_s = sampler.wrap_t = parse_choice("--wrap", wraps, raw_wrap);
            std::optional<scanrast::Texture> texture;
            if (textured) {  // mip levels only where the min filter reads them (as glGenerateMipmap there)
                const bool mipmaps =
                    sampler.min_filter != scanrast::Filter::nearest && sampler.min_filter != scanrast::Filter::linear;
                texture = scanrast::read_texture(raw_texture, {.mipmaps = mipmaps});
                options.texture = &*texture;
            }
            const scanrast::RawTriangles tris = scanrast::read_raw_triangles(raw_in, format);
            scanrast::Framebuffer fb(tris.width, tris.height);
            const scanrast::Stats stats = scanrast::render_raw(tris, fb, options);
            scanrast::write_image(raw_out, fb);
            if (!raw_depth.empty()) scanrast::write_depth_f32(raw_depth, fb);
            print_stats(raw_out, fb.width(), fb.height(), stats);
        } else if (*render) {
            const scanrast::LightingModel model = parse_choice("--lighting", lightings, lighting);
            scanrast::Options options;
            options.shading = parse_choice("--shading", shadings, shading);
            options.path = parse_choice("--path", paths, path);
            if (threads < 0) throw scanrast::error("--threads must be >= 0");
            options.threads = threads;
            if (!(fov > 0.0f && fov < 180.0f)) throw scanrast::error("--fov must be in (0, 180) degrees");
            ModelCamera camera;
            camera.fov_degrees = fov;
            if (!eye.empty()) camera.eye = parse_vec3("--eye", eye);
            if (!at.empty()) camera.at = parse_vec3("--at", at);
            const Size fb_size = size.empty() ? Size{800, 600} : parse_size(size);
            const scanrast::Model m = scanrast::load_model(model_file);
            for (const std::string& w : m.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
            scanrast::Framebuffer fb(fb_size.width, fb_size.height);
            const scanrast::Stats stats =
                render_model(m, fb, model_view(m, fb_size.width, fb_size.height, camera, model, options));
            scanrast::write_image(render_out, fb);
            if (!render_depth.empty()) scanrast::write_depth_image(render_depth, fb);
            print_stats(render_out, fb.width(), fb.height(), stats);
        } else if (*bench) {
            if (frames < 1) throw scanrast::error("--frames must be >= 1");
            if (threads < 0) throw scanrast::error("--threads must be >= 0");
            if (!bench_model.empty()) {
                if (!bench_scenes.empty()) throw scanrast::error("bench takes --scene or --model, not both");
                const Size fb_size = size.empty() ? Size{800, 600} : parse_size(size);
                run_bench_model(bench_model, fb_size, frames, threads, parse_choice("--path", paths, path),
                                parse_choice("--lighting", lightings, lighting),
                                parse_choice("--shading", shadings, shading));
                return 0;
            }
            if (!size.empty()) throw scanrast::error("bench --size needs --model (the scenes have their sizes)");
            std::vector<std::string> names = bench_scenes;
            if (names.empty()) names.assign(scanrast::scene_names.begin(), scanrast::scene_names.end());
            for (const std::string& n : names) scanrast::make_scene(n);  // unknown names fail before any timing
            const scanrast::Shading sh = parse_choice("--shading", shadings, shading);
            run_bench(names, frames, threads, parse_choice("--path", paths, path),
                      parse_choice("--lighting", lightings, lighting), sh);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return exit_bad_input;
    }
    return 0;
}
