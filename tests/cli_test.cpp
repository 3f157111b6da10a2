// The scanrast command: its forms, outputs and its exit code 2 with a
// one-line message for bad arguments and files.

#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

#include "support/images.hpp"

#include <scanrast/io/image.hpp>
#include <scanrast/io/raw.hpp>
#include <scanrast/scanrast.hpp>

namespace {

namespace fs = std::filesystem;

struct Result {
    int exit_code = -1;
    std::string err;
};

// Per process: several builds' tests may run at once.
const fs::path work_dir = fs::temp_directory_path() / ("scanrast_cli_test_" + std::to_string(getpid()));

// Runs the tool with `args` (already shell-quoted where needed).
Result run(const std::string& args) {
    fs::create_directories(work_dir);
    const fs::path err_file = work_dir / "stderr.txt";
    const std::string cmd =
        std::string("\"") + SCANRAST_TOOL + "\" " + args + " >/dev/null 2>\"" + err_file.string() + "\"";
    const int status = std::system(cmd.c_str());
    Result r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err_file);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
}

fs::path write_file(const std::string& name, const std::string& text) {
    fs::create_directories(work_dir);
    const fs::path p = work_dir / name;
    std::ofstream(p) << text;
    return p;
}

int line_count(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

void check_bad(const std::string& args, const std::string& expected_in_message) {
    CAPTURE(args);
    const Result r = run(args);
    CHECK(r.exit_code == 2);
    CHECK(line_count(r.err) == 1);
    CAPTURE(r.err);
    CHECK(r.err.find(expected_in_message) != std::string::npos);
}

}  // namespace

TEST_CASE("raw: writes the picture and depth that the library renders, rows as documented") {
    const std::string in = std::string(SCANRAST_TEST_DATA_DIR) + "/gl-anchor/shared-edge.txt";
    const fs::path png = work_dir / "shared-edge.png", depth = work_dir / "shared-edge.f32";
    const Result r = run("raw \"" + in + "\" \"" + png.string() + "\" --depth \"" + depth.string() + "\"");
    REQUIRE(r.exit_code == 0);
    const scanrast::RawTriangles raw = scanrast::read_raw_triangles(in);
    scanrast::Framebuffer expected(raw.width, raw.height);
    scanrast::render_raw(raw, expected);
    const scanrast::Framebuffer got = scanrast::read_image_rgba8(png.string());
    REQUIRE(got.width() == 8);
    REQUIRE(got.height() == 8);
    CHECK(std::equal(got.colour_pixels().begin(), got.colour_pixels().end(), expected.colour_pixels().begin()));
    // Depth is written bottom row first: window row 0 first.
    const std::vector<float> d = scanrast::read_depth_f32(depth.string(), 8, 8);
    CHECK(fs::file_size(depth) == 8 * 8 * 4);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) CHECK(d[std::size_t(y * 8 + x)] == expected.depth(x, y));
    // The documented picture: a 6 x 6 block at window rows 0-5, columns 0-5.
    CHECK(d[0] < 1.0f);
    CHECK(d[std::size_t(6 * 8 + 0)] == 1.0f);
}

TEST_CASE("scene: renders a standard scene at the requested size and lighting") {
    const fs::path out = work_dir / "sphere-small.png";
    REQUIRE(run("scene sphere --out \"" + out.string() + "\" --size 96x64 --lighting phong").exit_code == 0);
    const scanrast::Framebuffer got = scanrast::read_image_rgba8(out.string());
    CHECK(got.width() == 96);
    CHECK(got.height() == 64);
    scanrast::Framebuffer expected(96, 64);
    scanrast::render(scanrast::make_scene("sphere"), expected, scanrast::LightingModel::phong);
    CHECK(std::equal(got.colour_pixels().begin(), got.colour_pixels().end(), expected.colour_pixels().begin()));
    // phong and opengl differ on the same scene (the specular terms differ).
    scanrast::Framebuffer gl(96, 64);
    scanrast::render(scanrast::make_scene("sphere"), gl, scanrast::LightingModel::opengl);
    CHECK_FALSE(std::equal(gl.colour_pixels().begin(), gl.colour_pixels().end(), expected.colour_pixels().begin()));
}

TEST_CASE("bad arguments: exit code 2 and one line naming the problem") {
    const std::string out = (work_dir / "x.png").string();
    check_bad("", "subcommand");
    check_bad("frobnicate", "frobnicate");
    check_bad("scene nosuch --out " + out, "unknown scene 'nosuch'");
    check_bad("scene sphere", "--out");
    check_bad("scene sphere --out " + out + " --lighting gouraud", "--lighting must be phong or opengl");
    check_bad("scene sphere --out " + out + " --size 10", "--size '10'");
    check_bad("scene sphere --out " + out + " --size 0x10", "--size size 0x10");
    check_bad("scene sphere --out " + out + " --size 100000x10", "--size size 100000x10");
    check_bad("scene sphere --out " + (work_dir / "x.unknownformat").string(), "x.unknownformat");
    check_bad("raw", "IN");
    check_bad("raw /nonexistent/in.txt " + out, "cannot read /nonexistent/in.txt");
}

TEST_CASE("bad raw files: exit code 2 and a message with the line number") {
    const std::string out = (work_dir / "x.png").string();
    const std::string tri = "-1 -1 0 1 1 0 0  1 -1 0 1 0 1 0  0 1 0 1 0 0 1\n";
    check_bad("raw " + write_file("short.txt", "4 4\n" + tri + "1 2 3\n").string() + " " + out,
              "short.txt:3: expected 21 numbers");
    check_bad(
        "raw " +
            write_file("word.txt", "# comment\n4 4\n-1 -1 0 1 1 0 0  1 -1 zero 1 0 1 0  0 1 0 1 0 0 1\n").string() +
            " " + out,
        "word.txt:3: 'zero' is not a number");
    check_bad("raw " + write_file("zero.txt", "0 4\n" + tri).string() + " " + out, "zero.txt:1: size must be");
    check_bad("raw " + write_file("empty.txt", "# nothing\n\n").string() + " " + out, "no size line");
}

TEST_CASE("raw reads nan and inf as numbers: such triangles are dropped, the others drawn") {
    const std::string out = (work_dir / "nan.png").string();
    const fs::path in = write_file("nan.txt",
                                   "4 4\n"
                                   "-1 -1 0 1 1 1 1  1 -1 0 nan 1 1 1  -1 1 0 1 1 1 1\n"
                                   "-1 -1 0 1 1 1 1  inf -1 0 1 1 1 1  -1 1 0 1 1 1 1\n"
                                   "1 -1 0 1 0 1 0  1 1 0 1 0 1 0  -1 1 0 1 0 1 0\n");
    REQUIRE(run("raw " + in.string() + " " + out).exit_code == 0);
    const scanrast::Framebuffer got = scanrast::read_image_rgba8(out);
    int green = 0, other = 0;
    for (const scanrast::Rgba8 c : got.colour_pixels()) {
        green += c == scanrast::Rgba8{0, 255, 0, 255};
        other += !(c == scanrast::Rgba8{0, 255, 0, 255}) && !(c == scanrast::Rgba8{0, 0, 0, 255});
    }
    // The upper-right half of a 4x4 framebuffer (the diagonal to the green triangle: it is a bottom/left... edge).
    CHECK(green >= 6);
    CHECK(green <= 10);
    CHECK(other == 0);
}

TEST_CASE("bad raw files: every malformed size or triangle line is refused with its line number") {
    const std::string out = (work_dir / "x.png").string();
    const std::string tri = "-1 -1 0 1 1 0 0  1 -1 0 1 0 1 0  0 1 0 1 0 0 1\n";
    struct Case {
        const char* name;
        std::string text;
        std::string message;
    };
    const Case cases[] = {
        {"long.txt", "4 4\n" + tri + "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22\n",
         "long.txt:3: expected 21 numbers (3 x 'x y z w r g b'), found 22"},
        {"trailing.txt", "4 4\n\n# c\n" + tri.substr(0, tri.size() - 1) + " x\n",
         "trailing.txt:4: 'x' is not a number"},
        {"comma.txt", "4 4\n-1 -1 0 1 1 0 0  1 -1 0 1 0 1 0  0 1 0 1,5 0 0 1\n", "comma.txt:2: '1,5' is not a number"},
        {"fraction.txt", "4.5 4\n" + tri, "fraction.txt:1: size must be two integers in 1..16384"},
        {"huge.txt", "16385 4\n" + tri, "huge.txt:1: size must be"},
        {"huge_h.txt", "4 1e39\n" + tri, "huge_h.txt:1: size must be"},
        {"negative.txt", "-4 4\n" + tri, "negative.txt:1: size must be"},
        {"nan.txt", "nan 4\n" + tri, "nan.txt:1: size must be"},
        {"inf.txt", "4 inf\n" + tri, "inf.txt:1: size must be"},
        {"one.txt", "# size\n\n4\n" + tri, "one.txt:3: expected the size 'W H'"},
        {"three.txt", "4 4 4\n" + tri, "three.txt:1: expected the size 'W H'"},
        {"zero_h.txt", "4 0\n" + tri, "zero_h.txt:1: size must be"},
    };
    for (const Case& c : cases) check_bad("raw " + write_file(c.name, c.text).string() + " " + out, c.message);
}

TEST_CASE("raw: every numeric bad-input row from the command line draws what the library draws") {
    // A good triangle, then one line per row of the bad-input table. The
    // lines that must draw nothing leave the good triangle's picture as it
    // is; the others draw what render_raw draws from the same file.
    const std::string good = "8 8\n-1 -1 0.5 1 1 0 0  3 -1 0.5 1 1 0 0  -1 3 0.5 1 1 0 0\n";
    const std::vector<std::string> nothing = {
        "-1 -1 0 nan 0 1 0  1 -1 0 1 0 1 0  0 1 0 1 0 1 0",            // NaN in w
        "nan -1 0 1 0 1 0  1 -1 0 1 0 1 0  0 1 0 1 0 1 0",             // NaN in x
        "-1 -1 0 1 0 1 0  inf -1 0 1 0 1 0  0 1 0 1 0 1 0",            // Inf in x
        "-1 -1 0 1 0 1 0  1 -1 0 -inf 0 1 0  0 1 0 1 0 1 0",           // -Inf in w
        "-1 -1 0 1 0 1 0  1 -1 0 1e39 0 1 0  0 1 0 1 0 1 0",           // beyond float: infinity
        "-1 -1 0 0 0 1 0  1 -1 0 0 0 1 0  0 1 0 0 0 1 0",              // every w = 0
        "-1 -1 0 -1 0 1 0  1 -1 0 -1 0 1 0  0 1 0 -2 0 1 0",           // every w < 0
        "-1 -1 0 -0 0 1 0  1 -1 0 -0 0 1 0  0 1 0 -0 0 1 0",           // every w = -0
        "-0.5 -0.5 0 1 0 1 0  0 0 0 1 0 1 0  0.5 0.5 0 1 0 1 0",       // collinear
        "0.3 0.3 0 1 0 1 0  0.3 0.3 0 1 0 1 0  -0.5 0.2 0 1 0 1 0",    // repeated vertex
        "-1 -0.85 0 1 0 1 0  1 -0.8 0 1 0 1 0  0 -0.65 0 1 0 1 0",     // a sliver between rows of centres
        "-1e38 -1e38 0 1 0 1 0  0 0 0 1 0 1 0  1e38 1e38 0 1 0 1 0",   // collinear through 1e38
        "1 1 1 nan nan inf -inf  1 1 1 1 nan nan nan  1 1 1 1 1 1 1",  // NaN w and colours
    };
    const std::vector<std::string> drawn = {
        "-0.5 -0.5 -0.1 1 0 1 0  0.5 -0.5 -0.1 1 0 1 0  0.3 0.4 0.05 -0.5 0 1 0",     // mixed-sign w
        "-1e38 -1e38 -0.9 1 0 1 0  1e38 -1e38 -0.9 1 0 1 0  1e38 1e38 -0.9 1 0 1 0",  // 1e38: the half plane
        "-1e5 -0.5 -0.9 1 0 0 1  1e5 -0.5 -0.9 1 0 0 1  0 1e5 -0.9 1 0 0 1",          // the guard band
        "-1 -1 -0.9 1 nan inf -inf  1 -1 -0.9 1 nan nan nan  0 1 -0.9 1 -5 5 0.5",    // NaN and inf colours: clamped
    };
    const std::string good_png = (work_dir / "good.png").string();
    REQUIRE(run("raw " + write_file("good.txt", good).string() + " " + good_png).exit_code == 0);
    const scanrast::Framebuffer good_fb = scanrast::read_image_rgba8(good_png);
    for (std::size_t i = 0; i < nothing.size(); ++i) {
        CAPTURE(nothing[i]);
        const std::string png = (work_dir / ("nothing.png")).string();
        const fs::path in = write_file("nothing.txt", good + nothing[i] + "\n");
        REQUIRE(run("raw " + in.string() + " " + png).exit_code == 0);
        const scanrast::Framebuffer got = scanrast::read_image_rgba8(png);
        CHECK(std::equal(got.colour_pixels().begin(), got.colour_pixels().end(), good_fb.colour_pixels().begin()));
    }
    for (std::size_t i = 0; i < drawn.size(); ++i) {
        CAPTURE(drawn[i]);
        const std::string png = (work_dir / ("drawn.png")).string();
        const fs::path in = write_file("drawn.txt", good + drawn[i] + "\n");
        REQUIRE(run("raw " + in.string() + " " + png).exit_code == 0);
        const scanrast::RawTriangles raw = scanrast::read_raw_triangles(in.string());
        scanrast::Framebuffer expected(raw.width, raw.height);
        scanrast::render_raw(raw, expected);
        const scanrast::Framebuffer got = scanrast::read_image_rgba8(png);
        CHECK(std::equal(got.colour_pixels().begin(), got.colour_pixels().end(), expected.colour_pixels().begin()));
        // Something of the second triangle shows (it is drawn in front of the first).
        CHECK(!std::equal(got.colour_pixels().begin(), got.colour_pixels().end(), good_fb.colour_pixels().begin()));
    }
}

namespace {

// The reference program's examples/blend.txt: red, green and blue quads of
// alpha 0.5 (window x, y): red [8, 40]^2 at z = 0.5, green [24, 56]^2 at
// z = 0, blue x in [4, 60], y in [44, 52] at z = 0.25, behind green.
const std::string blend_quads =
    "64 64\n"
    "-0.75 -0.75 0.5 1  1 0 0 0.5   0.25 -0.75 0.5 1  1 0 0 0.5   0.25 0.25 0.5 1  1 0 0 0.5\n"
    "-0.75 -0.75 0.5 1  1 0 0 0.5   0.25 0.25 0.5 1  1 0 0 0.5   -0.75 0.25 0.5 1  1 0 0 0.5\n"
    "-0.25 -0.25 0 1  0 1 0 0.5   0.75 -0.25 0 1  0 1 0 0.5   0.75 0.75 0 1  0 1 0 0.5\n"
    "-0.25 -0.25 0 1  0 1 0 0.5   0.75 0.75 0 1  0 1 0 0.5   -0.25 0.75 0 1  0 1 0 0.5\n"
    "-0.875 0.375 0.25 1  0 0 1 0.5   0.875 0.375 0.25 1  0 0 1 0.5   0.875 0.625 0.25 1  0 0 1 0.5\n"
    "-0.875 0.375 0.25 1  0 0 1 0.5   0.875 0.625 0.25 1  0 0 1 0.5   -0.875 0.625 0.25 1  0 0 1 0.5\n";

// Runs raw on `in` with `options`; the picture (window coordinates: colour(x, y)).
scanrast::Framebuffer raw_picture(const fs::path& in, const std::string& options, const std::string& name) {
    const std::string png = (work_dir / name).string();
    const Result r = run("raw \"" + in.string() + "\" \"" + png + "\" " + options);
    CAPTURE(options);
    CAPTURE(r.err);
    REQUIRE(r.exit_code == 0);
    return scanrast::read_image_rgba8(png);
}

}  // namespace

TEST_CASE("raw options: the llvmpipe reference program's --format, --blend, --depth-test, --depth-write, --clear") {
    const fs::path in = write_file("blend-quads.txt", blend_quads);
    using scanrast::Rgba8;
    // The values the reference program measured for this file (its README): red alone, green over red,
    // green alone, blue alone; blue where green is nearer fails the depth test unless depth writes or the
    // depth test are off.
    const scanrast::Framebuffer a = raw_picture(in, "--format xyzwrgba --blend alpha", "a.png");
    CHECK(a.colour(12, 12) == Rgba8{128, 0, 0, 191});
    CHECK(a.colour(30, 30) == Rgba8{64, 128, 0, 159});
    CHECK(a.colour(50, 30) == Rgba8{0, 128, 0, 191});
    CHECK(a.colour(6, 48) == Rgba8{0, 0, 128, 191});
    CHECK(a.colour(30, 48) == Rgba8{0, 128, 0, 191});
    CHECK(a.colour(62, 2) == Rgba8{0, 0, 0, 255});
    for (const char* o : {"--depth-write off", "--depth-test off"}) {
        const scanrast::Framebuffer b = raw_picture(in, std::string("--format xyzwrgba --blend alpha ") + o, "b.png");
        CHECK(b.colour(30, 48) == Rgba8{0, 64, 128, 159});
        CHECK(b.colour(30, 30) == Rgba8{64, 128, 0, 159});
    }
    // Additive: red 1 + 0, then green on top; alpha 0.5 + 1 clamped.
    const scanrast::Framebuffer add = raw_picture(in, "--format xyzwrgba --blend add --depth-test off", "add.png");
    CHECK(add.colour(12, 12) == Rgba8{255, 0, 0, 255});
    CHECK(add.colour(30, 30) == Rgba8{255, 255, 0, 255});
    CHECK(add.colour(30, 48) == Rgba8{0, 255, 255, 255});
    // No blending: the vertex alpha is stored when the format has alpha, else 1; a --clear alpha too.
    const scanrast::Framebuffer none = raw_picture(in, "--format xyzwrgba --clear 0.2,0.4,0.6,0.5", "none.png");
    CHECK(none.colour(12, 12) == Rgba8{255, 0, 0, 128});
    CHECK(none.colour(62, 2) == Rgba8{51, 102, 153, 128});
    const fs::path opaque = write_file("opaque.txt", "4 4\n-1 -1 0 1 1 0 0  1 -1 0 1 1 0 0  -1 1 0 1 1 0 0\n");
    const scanrast::Framebuffer o = raw_picture(opaque, "--clear 0.2,0.4,0.6,0.5", "opaque.png");
    CHECK(o.colour(0, 0) == Rgba8{255, 0, 0, 255});
    CHECK(o.colour(3, 3) == Rgba8{51, 102, 153, 255});  // alpha 255 as the reference program writes it
    CHECK(raw_picture(opaque, "--clear 0.2,0.4,0.6,0.5 --blend alpha", "o2.png").colour(3, 3) ==
          Rgba8{51, 102, 153, 128});
    // The library's render_raw with the same options draws what the command wrote.
    scanrast::RawOptions ro;
    ro.blend = scanrast::BlendMode::alpha;
    ro.depth_write = false;
    const scanrast::RawTriangles raw = scanrast::read_raw_triangles(in.string(), scanrast::RawFormat::xyzwrgba);
    scanrast::Framebuffer expected(raw.width, raw.height);
    scanrast::render_raw(raw, expected, ro);
    const scanrast::Framebuffer got = raw_picture(in, "--format xyzwrgba --blend alpha --depth-write off", "c.png");
    CHECK(std::equal(got.colour_pixels().begin(), got.colour_pixels().end(), expected.colour_pixels().begin()));
    // --path fast draws the same blended picture: the reference's coverage, colour within 1/255.
    for (const char* threads : {"1", "3"}) {
        const scanrast::Framebuffer fast = raw_picture(
            in, std::string("--format xyzwrgba --blend alpha --depth-write off --path fast --threads ") + threads,
            "cf.png");
        int far = 0;
        for (int y = 0; y < got.height(); ++y)
            for (int x = 0; x < got.width(); ++x) {
                const Rgba8 p = got.colour(x, y), q = fast.colour(x, y);
                far +=
                    std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b), std::abs(p.a - q.a)}) > 1;
            }
        CHECK(far == 0);
    }
    // Depth: --depth-test off and --depth-write off each leave it at the clear value, 1.
    for (const char* opt : {"--depth-test off", "--depth-write off"}) {
        CAPTURE(opt);
        const fs::path depth = work_dir / "d.f32";
        REQUIRE(run("raw " + in.string() + " " + (work_dir / "d.png").string() + " --format xyzwrgba --depth " +
                    depth.string() + " " + opt)
                    .exit_code == 0);
        for (const float d : scanrast::read_depth_f32(depth.string(), 64, 64)) CHECK(d == 1.0f);
    }
}

TEST_CASE("raw --path fast --threads N: the reference's coverage, colour within 1/255") {
    const std::string in = std::string(SCANRAST_TEST_DATA_DIR) + "/gl-anchor/gradient.txt";
    const scanrast::Framebuffer ref = raw_picture(in, "", "ref.png");
    for (const char* threads : {"1", "2"}) {
        const scanrast::Framebuffer fast = raw_picture(in, std::string("--path fast --threads ") + threads, "fast.png");
        int far = 0;
        for (int y = 0; y < ref.height(); ++y)
            for (int x = 0; x < ref.width(); ++x) {
                const scanrast::Rgba8 p = ref.colour(x, y), q = fast.colour(x, y);
                far +=
                    std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b), std::abs(p.a - q.a)}) > 1;
                far += (p == scanrast::Rgba8{0, 0, 0, 255}) != (q == scanrast::Rgba8{0, 0, 0, 255});
            }
        CHECK(far == 0);
    }
}

TEST_CASE("raw --texture: the texture modulates the colour, the file's bottom row at v = 0, on both paths") {
    // textured-quad.txt: white, the 16 x 16 checker's texels over window
    // [36, 92] x [36, 92], nearest: each texel 3.5 pixels; the image's top-left
    // cell (red) is at the top left of the picture, as the file shows it.
    const std::string dir = std::string(SCANRAST_TEST_DATA_DIR) + "/gl-anchor/";
    const scanrast::Framebuffer image = scanrast::read_image_rgba8(dir + "checker.png");
    const std::string args = "--format xyzwrgbauv --texture " + dir + "checker.png --min nearest --mag nearest";
    const scanrast::Framebuffer ref = raw_picture(dir + "textured-quad.txt", args, "tref.png");
    const scanrast::Framebuffer fast = raw_picture(dir + "textured-quad.txt", args + " --path fast", "tfast.png");
    CHECK(ref.colour(64, 64) == fast.colour(64, 64));
    int same = 0, matches = 0;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) same += ref.colour(x, y) == fast.colour(x, y);
    CHECK(same == 128 * 128);
    // Window pixel centres inside [36, 92] map to texel (x - 36) / 3.5; the
    // window's top row is the PNG's (and the file's) first.
    for (int y = 38; y < 90; y += 7)
        for (int x = 38; x < 90; x += 7) {
            const int s = int((x + 0.5 - 36) / 3.5), t = int((y + 0.5 - 36) / 3.5);  // t from the bottom
            matches += ref.colour(x, y) == image.colour(s, t);
        }
    CHECK(matches == 64);
}

TEST_CASE("raw options: a bad value is exit code 2 and one line naming it") {
    const std::string out = (work_dir / "x.png").string();
    const std::string quads = write_file("blend-quads.txt", blend_quads).string();
    const std::string opaque = write_file("opaque.txt", "4 4\n-1 -1 0 1 1 0 0  1 -1 0 1 1 0 0  -1 1 0 1 1 0 0\n");
    const std::string raw = "raw " + opaque + " " + out + " ";
    check_bad(raw + "--format rgb", "--format must be xyzwrgb, xyzwrgba or xyzwrgbauv, not 'rgb'");
    check_bad(raw + "--format xyzwrgbauv", "--format xyzwrgbauv needs --texture");
    const std::string checker = std::string(SCANRAST_TEST_DATA_DIR) + "/gl-anchor/checker.png";
    check_bad(raw + "--texture " + checker, "--texture needs --format xyzwrgbauv");
    check_bad(raw + "--min nearest", "--min, --mag and --wrap need --texture");
    check_bad(raw + "--wrap clamp", "--min, --mag and --wrap need --texture");
    const std::string textured = std::string(SCANRAST_TEST_DATA_DIR) + "/gl-anchor/textured-quad.txt";
    const std::string traw = "raw " + textured + " " + out + " --format xyzwrgbauv --texture ";
    check_bad(traw + checker + " --min bilinear", "--min must be nearest, linear, nearest_mipmap_nearest");
    check_bad(traw + checker + " --mag nearest_mipmap_nearest", "--mag must be nearest or linear");
    check_bad(traw + checker + " --wrap border", "--wrap must be repeat, clamp or mirror, not 'border'");
    check_bad(traw + (work_dir / "missing.png").string(), "missing.png");
    check_bad("raw " + opaque + " " + out + " --format xyzwrgbauv --texture " + checker,
              "opaque.txt:2: expected 30 numbers (3 x 'x y z w r g b a u v'), found 21");
    check_bad(raw + "--blend multiply", "--blend must be none, alpha or add, not 'multiply'");
    check_bad(raw + "--depth-test maybe", "--depth-test must be on or off, not 'maybe'");
    check_bad(raw + "--depth-write 1", "--depth-write must be on or off, not '1'");
    for (const char* clear :
         {"1,1,1", "0,0,0,2", "0,0,0,-0.5", "0,0,0,nan", "0,0,0,1,0", "a,b,c,d", "0,,0,1", "''", "0,0,0,1x"}) {
        CAPTURE(clear);
        check_bad(raw + "--clear " + clear, "is not R,G,B,A (four numbers in [0, 1])");
    }
    check_bad(raw + "--path gpu", "--path must be reference or fast, not 'gpu'");
    check_bad(raw + "--threads -1", "--threads must be >= 0");
    // A line of the other format's length.
    check_bad("raw " + quads + " " + out, "blend-quads.txt:2: expected 21 numbers (3 x 'x y z w r g b'), found 24");
    check_bad(raw + "--format xyzwrgba", "opaque.txt:2: expected 24 numbers (3 x 'x y z w r g b a'), found 21");
}

TEST_CASE("write_image: a BGRA8 framebuffer is written in RGBA order, alpha as stored") {
    scanrast::FramebufferBgra8 fb(3, 2);
    fb.clear({0.2f, 0.4f, 0.6f, 0.5f});
    fb.colour(2, 0) = scanrast::Bgra8{255, 0, 10, 20};  // blue 255, red 10
    const std::string png = (work_dir / "bgra.png").string();
    scanrast::write_image(png, fb);
    const scanrast::Framebuffer got = scanrast::read_image_rgba8(png);
    CHECK(got.colour(0, 0) == scanrast::Rgba8{51, 102, 153, 128});
    CHECK(got.colour(2, 0) == scanrast::Rgba8{10, 0, 255, 20});
}

TEST_CASE("bench --shading flat|gouraud|phong: the reference program's line on stdout, the shading on stderr") {
    fs::create_directories(work_dir);
    const fs::path out_file = work_dir / "bench_stdout.txt", err_file = work_dir / "bench_stderr.txt";
    for (const std::string shading : {"flat", "gouraud", "phong"}) {
        CAPTURE(shading);
        const std::string cmd = std::string("\"") + SCANRAST_TOOL + "\" bench --scene sphere --frames 1 --shading " +
                                shading + " >\"" + out_file.string() + "\" 2>\"" + err_file.string() + "\"";
        const int status = std::system(cmd.c_str());
        REQUIRE(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) == 0);
        std::stringstream out, err;
        out << std::ifstream(out_file).rdbuf();
        err << std::ifstream(err_file).rdbuf();
        CHECK(line_count(out.str()) == 1);
        CHECK(out.str().rfind("scene=sphere w=1024 h=1024 tris=16384 median_ms=", 0) == 0);
        CHECK(out.str().find(" threads=1\n") != std::string::npos);
        CHECK(err.str().find(" shading=" + shading + " ") != std::string::npos);
    }
    check_bad("bench --scene sphere --frames 1 --shading toon", "--shading must be flat, gouraud or phong, not 'toon'");
}

TEST_CASE("render: a model file to an image of the given size, and its depth; bad arguments exit 2 with one line") {
    const std::string box = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
    if (!fs::exists(box)) {
        MESSAGE("assimp-testmodels is not installed: skipped");
        return;
    }
    const fs::path out = work_dir / "box.png", depth = work_dir / "box-depth.exr";
    REQUIRE(run("render \"" + box + "\" --out \"" + out.string() + "\" --size 96x64 --depth \"" + depth.string() +
                "\" --shading phong --lighting phong --threads 2")
                .exit_code == 0);
    const scanrast::Framebuffer got = scanrast::read_image_rgba8(out.string());
    CHECK(got.width() == 96);
    CHECK(got.height() == 64);
    // The box fills the middle: its pixel differs from the background in the corner.
    CHECK(got.colour(48, 32) != got.colour(0, 0));
    const scanrast::Framebuffer d = scanrast::read_image_rgba8(depth.string());
    CHECK(d.width() == 96);
    CHECK(d.colour(0, 0).r == 255);   // cleared depth 1
    CHECK(d.colour(48, 32).r < 255);  // the box is nearer
    // The same camera given by hand (the default's direction, far away) draws the box smaller.
    const fs::path far = work_dir / "box-far.png";
    REQUIRE(run("render \"" + box + "\" --out \"" + far.string() + "\" --size 96x64 --eye 5,3.5,10 --at 0,0,0 --fov 30 "
                "--path reference").exit_code == 0);
    const scanrast::Framebuffer small = scanrast::read_image_rgba8(far.string());
    const auto covered = [](const scanrast::Framebuffer& fb) {
        int n = 0;
        for (const scanrast::Rgba8 p : fb.colour_pixels()) n += p != fb.colour_pixels()[0];
        return n;
    };
    CHECK(covered(small) > 0);
    CHECK(covered(small) < covered(got));

    const std::string o = " --out \"" + (work_dir / "x.png").string() + "\"";
    check_bad("render \"" + box + "\"", "--out");
    check_bad("render /no/such/model.obj" + o, "/no/such/model.obj: no such file");
    check_bad("render /usr/share/assimp/models/glTF2/RecursiveNodes/RecursiveNodes.gltf" + o, "its own ancestor");
    check_bad("render /usr/share/assimp/models/invalid/empty.obj" + o, "empty.obj: is empty");
    check_bad("render \"" + box + "\"" + o + " --size 0x3", "--size");
    check_bad("render \"" + box + "\"" + o + " --eye 1,2", "--eye '1,2' is not X,Y,Z");
    check_bad("render \"" + box + "\"" + o + " --at 1,2,nan", "--at '1,2,nan' is not X,Y,Z");
    check_bad("render \"" + box + "\"" + o + " --fov 180", "--fov must be in (0, 180)");
    check_bad("render \"" + box + "\"" + o + " --eye 1,1,1 --at 1,1,1", "--eye and --at are the same point");
    check_bad("render \"" + box + "\"" + o + " --shading toon", "--shading must be flat, gouraud or phong");
    check_bad("render \"" + box + "\"" + o + " --path slow", "--path must be reference or fast");
    check_bad("render \"" + box + "\"" + o + " --threads -1", "--threads must be >= 0");
    check_bad("render \"" + box + "\" --out \"" + (work_dir / "x.unknownformat").string() + "\"", "x.unknownformat");
}

TEST_CASE("bench --model: the scenes' line, scene= the file's base name, the model's triangles") {
    const std::string box = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
    if (!fs::exists(box)) {
        MESSAGE("assimp-testmodels is not installed: skipped");
        return;
    }
    fs::create_directories(work_dir);
    const fs::path out_file = work_dir / "bench_model.txt";
    const std::string cmd = std::string("\"") + SCANRAST_TOOL + "\" bench --model \"" + box +
                            "\" --size 64x48 --frames 2 --threads 1 >\"" + out_file.string() + "\" 2>/dev/null";
    const int status = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    std::stringstream out;
    out << std::ifstream(out_file).rdbuf();
    CHECK(line_count(out.str()) == 1);
    // 12 triangles: the box's 36 indices (its .gltf's accessor 0).
    CHECK(out.str().rfind("scene=BoxTextured w=64 h=48 tris=12 median_ms=", 0) == 0);
    CHECK(out.str().find(" threads=1\n") != std::string::npos);
    check_bad("bench --model /no/such.glb --frames 1", "/no/such.glb: no such file");
    check_bad("bench --model \"" + box + "\" --scene sphere", "--scene or --model, not both");
    check_bad("bench --scene sphere --size 64x48", "bench --size needs --model");
}
