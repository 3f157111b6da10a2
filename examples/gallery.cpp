// The gallery: runs every numbered example found next to this program,
// writing their pictures into one directory, then makes the contact sheet
// index.png there: every picture as a tile with its caption under it.
//
//   gallery [out_dir]        (default out/gallery)
//
// The captions come from the examples' own output (see common.hpp): the
// line "wrote <path>: <caption>" for every picture. Exit status 0 when every
// example ran and all its checks passed, 1 otherwise (the sheet is made
// either way, from whatever was written).

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "common.hpp"

namespace fs = std::filesystem;
using namespace gallery;

namespace {

struct Picture {
    fs::path path;
    std::string example;  // "07", the example's number
    std::string caption;
};

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

fs::path own_directory(const char* argv0) {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::absolute(argv0).parent_path() : self.parent_path();
}

// The numbered example programs in dir: NN_name, executable, in order.
std::vector<fs::path> find_examples(const fs::path& dir) {
    std::vector<fs::path> found;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        const bool numbered = name.size() > 3 && std::isdigit(static_cast<unsigned char>(name[0])) &&
                              std::isdigit(static_cast<unsigned char>(name[1])) && name[2] == '_';
        if (!numbered || !e.is_regular_file() || e.path().has_extension()) continue;
        if ((e.status().permissions() & fs::perms::owner_exec) == fs::perms::none) continue;
        found.push_back(e.path());
    }
    std::sort(found.begin(), found.end());
    return found;
}

// Runs one example, echoing its output; collects the pictures it announces.
bool run_example(const fs::path& program, const fs::path& out_dir, std::vector<Picture>& pictures) {
    const std::string command = shell_quote(program.string()) + " " + shell_quote(out_dir.string());
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) {
        std::fprintf(stderr, "gallery: cannot run %s\n", program.c_str());
        return false;
    }
    const std::string number = program.filename().string().substr(0, 2);
    std::string line;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, pipe)) {
        line += buf;
        if (line.empty() || line.back() != '\n') continue;
        std::fputs(line.c_str(), stdout);
        line.pop_back();
        const std::string marker = "  wrote ";
        const std::size_t colon = line.find(": ", marker.size());
        if (line.rfind(marker, 0) == 0 && colon != std::string::npos)
            pictures.push_back({line.substr(marker.size(), colon - marker.size()), number, line.substr(colon + 2)});
        line.clear();
    }
    const int status = pclose(pipe);
    const bool ok = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) std::printf("gallery: %s FAILED\n", program.filename().c_str());
    std::fflush(stdout);
    return ok;
}

// Copies src into the rectangle of dst at (x, y) (image coordinates, top
// left), shrunk by box filtering to fit w x h with its aspect kept, centred.
void paste_fitted(Framebuffer& dst, int x, int y, int w, int h, const Framebuffer& src) {
    const double scale = std::max({1.0, double(src.width()) / w, double(src.height()) / h});
    const int tw = int(src.width() / scale), th = int(src.height() / scale);
    const int ox = x + (w - tw) / 2, oy = y + (h - th) / 2;
    const auto sp = src.colour_pixels();
    auto dp = dst.colour_pixels();
    for (int j = 0; j < th; ++j)
        for (int i = 0; i < tw; ++i) {
            // The source box [i s, (i + 1) s) x [j s, (j + 1) s), partial pixels weighted.
            const double x0 = i * scale, x1 = (i + 1) * scale, y0 = j * scale, y1 = (j + 1) * scale;
            glm::dvec4 sum(0.0);
            double weight = 0.0;
            for (int sy = int(y0); sy < std::min(int(std::ceil(y1)), src.height()); ++sy) {
                const double wy = std::min(y1, sy + 1.0) - std::max(y0, double(sy));
                for (int sx = int(x0); sx < std::min(int(std::ceil(x1)), src.width()); ++sx) {
                    const double wx = std::min(x1, sx + 1.0) - std::max(x0, double(sx));
                    const Rgba8 p = sp[std::size_t(sy) * std::size_t(src.width()) + std::size_t(sx)];
                    sum += wx * wy * glm::dvec4(p.r, p.g, p.b, p.a);
                    weight += wx * wy;
                }
            }
            const glm::dvec4 c = sum / (255.0 * weight);
            dp[std::size_t(oy + j) * std::size_t(dst.width()) + std::size_t(ox + i)] = to_rgba8(glm::vec4(c));
        }
}

// Splits text into lines no wider than `width` pixels at font size `size`.
std::vector<std::string> wrap(const std::string& text, int width, int size) {
    std::vector<std::string> lines;
    std::string current;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find(' ', start);
        if (end == std::string::npos) end = text.size();
        const std::string word = text.substr(start, end - start);
        const std::string tried = current.empty() ? word : current + " " + word;
        if (!current.empty() && text_width(tried, size) > width) {
            lines.push_back(current);
            current = word;
        } else {
            current = tried;
        }
        start = end + 1;
    }
    if (!current.empty()) lines.push_back(current);
    return lines;
}

void make_sheet(const std::vector<Picture>& pictures, const fs::path& out) {
    constexpr int columns = 4, tile_w = 300, tile_h = 190, caption_h = 36, margin = 14, title_h = 44;
    constexpr int caption_size = 12;
    const int rows = std::max(1, int(pictures.size() + columns - 1) / columns);
    Framebuffer sheet(margin + columns * (tile_w + margin), title_h + rows * (tile_h + caption_h + margin) + margin);
    sheet.clear({1.0f, 1.0f, 1.0f, 1.0f});
    draw_text(sheet, margin, 30, "scanrast: the figures of the lighting and shading lecture, user programs and textures", 20,
              ink);
    for (std::size_t k = 0; k < pictures.size(); ++k) {
        const int x = margin + int(k % columns) * (tile_w + margin);
        const int y = title_h + int(k / columns) * (tile_h + caption_h + margin);
        paste_fitted(sheet, x, y, tile_w, tile_h, read_image_rgba8(pictures[k].path.string()));
        const std::vector<std::string> lines =
            wrap(pictures[k].example + "  " + pictures[k].caption, tile_w, caption_size);
        for (std::size_t l = 0; l < lines.size() && l < 2; ++l)
            draw_text(sheet, x + tile_w / 2, y + tile_h + 15 + int(l) * 15, lines[l], caption_size, ink, Align::centre);
    }
    write_image(out.string(), sheet);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const fs::path out_dir = argc > 1 ? argv[1] : "out/gallery";
        fs::create_directories(out_dir);
        const std::vector<fs::path> examples = find_examples(own_directory(argv[0]));
        if (examples.empty()) {
            std::fprintf(stderr, "gallery: no examples (NN_name programs) next to %s\n", argv[0]);
            return 1;
        }
        std::vector<Picture> pictures;
        int failed = 0;
        for (const fs::path& e : examples) failed += !run_example(e, out_dir, pictures);
        const fs::path sheet = out_dir / "index.png";
        make_sheet(pictures, sheet);
        std::printf("gallery: %d examples (%d failed), %d pictures; contact sheet %s\n", int(examples.size()), failed,
                    int(pictures.size()), sheet.c_str());
        return failed == 0 ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gallery: %s\n", e.what());
        return 2;
    }
}
