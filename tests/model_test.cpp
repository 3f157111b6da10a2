// Model files (scanrast/io/model.hpp) against the files of Debian's
// assimp-testmodels: the counts are derived here from the files themselves
// (a small OBJ reader of `f`/`usemtl` lines, glTF's JSON read with
// nlohmann-json), never taken from the loader. Then a textured box drawn
// from a known camera shows its texels where its face is, and the broken
// files each get their documented result.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <scanrast/io/image.hpp>
#include <scanrast/io/model.hpp>
#include <scanrast/scanrast.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path models = "/usr/share/assimp/models";
const fs::path work_dir = fs::temp_directory_path() / ("scanrast_model_test_" + std::to_string(getpid()));

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// What an OBJ file's lines say: per `usemtl` material, the triangles its
// faces make (n - 2 each) and its distinct corner tokens ("v/vt/vn"), which
// are its vertices when every corner has a normal (each token one vertex).
struct ObjCounts {
    std::map<std::string, std::size_t> triangles;
    std::map<std::string, std::set<std::string>> corners;
    bool every_corner_has_normal = true;
    bool any_relative_index = false;
};
ObjCounts count_obj(const fs::path& p) {
    ObjCounts c;
    std::istringstream in(read_file(p));
    std::string material = "";  // faces before any usemtl: the default
    for (std::string line; std::getline(in, line);) {
        std::istringstream words(line);
        std::string word;
        words >> word;
        if (word == "usemtl") {
            words >> material;
        } else if (word == "f") {
            std::vector<std::string> tokens;
            for (std::string t; words >> t;) tokens.push_back(t);
            if (tokens.size() < 3) continue;
            c.triangles[material] += tokens.size() - 2;
            for (const std::string& t : tokens) {
                c.corners[material].insert(t);
                c.every_corner_has_normal &= std::count(t.begin(), t.end(), '/') == 2 && t.back() != '/';
                c.any_relative_index |= t.find('-') != std::string::npos;
            }
        }
    }
    return c;
}

std::size_t total_vertices(const scanrast::Model& m) {
    std::size_t n = 0;
    for (const scanrast::ModelMesh& mm : m.meshes) n += mm.mesh.vertex_count();
    return n;
}
std::size_t total_triangles(const scanrast::Model& m) {
    std::size_t n = 0;
    for (const scanrast::ModelMesh& mm : m.meshes) n += mm.mesh.triangle_count();
    return n;
}

// The JSON of a .gltf, or of a .glb's first chunk (12-byte header, then
// chunk length and type, then the JSON).
json gltf_json(const fs::path& p) {
    const std::string bytes = read_file(p);
    if (bytes.compare(0, 4, "glTF") != 0) return json::parse(bytes);
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    return json::parse(bytes.substr(20, length));
}

// Every model drawn into a small framebuffer on both paths: it must not throw or crash.
void draw_both_paths(const scanrast::Model& m) {
    for (const scanrast::Path path : {scanrast::Path::reference, scanrast::Path::fast}) {
        scanrast::Framebuffer fb(48, 32);
        fb.clear({0, 0, 0, 1}, 1.0f);
        scanrast::Pipeline p;
        const scanrast::BoundingSphere s = scanrast::bounding_sphere(m);
        const float r = std::max(s.radius, 1e-3f);
        p.view = glm::lookAt(s.centre + glm::vec3(0, 0, 3 * r), s.centre, glm::vec3(0, 1, 0));
        p.projection = glm::perspective(glm::radians(45.0f), 1.5f, 0.5f * r, 5.0f * r);
        p.lights = {scanrast::directional_light({0, 0, 1}, glm::vec3(1))};
        p.options.path = path;
        const scanrast::Stats st = scanrast::draw(fb, m, p);
        CHECK(st.triangles_in == m.triangle_count());
    }
}

}  // namespace

TEST_CASE("spider.obj: one mesh per material used, its vertices and triangles as the file's faces say") {
    const fs::path file = models / "OBJ/spider.obj";
    const ObjCounts c = count_obj(file);
    REQUIRE(c.every_corner_has_normal);  // so no normal is generated: a vertex per distinct token
    REQUIRE_FALSE(c.any_relative_index);
    const scanrast::Model m = scanrast::load_model(file.string());
    CHECK(m.warnings.empty());
    REQUIRE(m.meshes.size() == c.triangles.size());
    CHECK(m.draws.size() == m.meshes.size());
    for (const scanrast::ModelMesh& mm : m.meshes) {
        CAPTURE(mm.name);
        REQUIRE(mm.material >= 0);
        const std::string& name = m.materials[std::size_t(mm.material)].name;
        CHECK(mm.mesh.triangle_count() == c.triangles.at(name));
        CHECK(mm.mesh.vertex_count() == c.corners.at(name).size());
        CHECK(mm.mesh.normals.size() == mm.mesh.vertex_count());
        CHECK(mm.mesh.texcoords.size() == mm.mesh.vertex_count());
        CHECK_NOTHROW(scanrast::validate(mm.mesh));
        CHECK(m.materials[std::size_t(mm.material)].texture >= 0);  // `.\NAME.jpg` found
    }
    // The MTL file: its newmtl entries, and the distinct map_Kd files (all five are shipped).
    std::size_t newmtl = 0;
    std::set<std::string> maps;
    std::istringstream mtl(read_file(models / "OBJ/spider.mtl"));
    for (std::string line; std::getline(mtl, line);) {
        if (line.rfind("newmtl", 0) == 0) ++newmtl;
        if (line.rfind("map_Kd ", 0) == 0) {
            std::string name = line.substr(7);
            while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
            std::replace(name.begin(), name.end(), '\\', '/');
            REQUIRE(fs::exists(models / "OBJ" / name));
            maps.insert(name);
        }
    }
    std::size_t corners = 0;
    for (const auto& [name, tokens] : c.corners) corners += tokens.size();
    CHECK(total_vertices(m) == corners);
    CHECK(m.materials.size() == newmtl);
    CHECK(m.textures.size() == maps.size());
    // Skin's colours as its MTL entry writes them.
    const auto skin = std::find_if(m.materials.begin(), m.materials.end(), [](auto& x) { return x.name == "Skin"; });
    REQUIRE(skin != m.materials.end());
    CHECK(skin->material.diffuse.x == doctest::Approx(0.827451));
    CHECK(skin->material.ambient.y == doctest::Approx(0.2));
    CHECK(skin->alpha_mode == scanrast::AlphaMode::opaque);
    draw_both_paths(m);
}

TEST_CASE("WusonOBJ.obj: no MTL, the default material; vertices and triangles as the faces say") {
    const fs::path file = models / "OBJ/WusonOBJ.obj";
    const ObjCounts c = count_obj(file);
    REQUIRE(c.every_corner_has_normal);
    const scanrast::Model m = scanrast::load_model(file.string());
    REQUIRE(m.meshes.size() == 1);
    CHECK(m.meshes[0].material == -1);
    CHECK(m.materials.empty());
    CHECK(m.textures.empty());
    CHECK(m.meshes[0].mesh.triangle_count() == c.triangles.at(""));
    CHECK(m.meshes[0].mesh.vertex_count() == c.corners.at("").size());
    draw_both_paths(m);
}

TEST_CASE("OBJ without normals: flat outside smoothing groups, smooth inside them, hard beyond the crease angle") {
    // A unit cube's top (+y) and front (+z) faces as quads, and a slightly bent roof of two quads.
    const std::string box = "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nv 0 1 0\nv 1 1 0\n";
    const std::string faces = "f 1 2 3 4\nf 4 3 6 5\n";
    {
        const scanrast::Model m = scanrast::load_obj_from_string(box + faces);
        REQUIRE(m.meshes.size() == 1);
        const scanrast::Mesh& mesh = m.meshes[0].mesh;
        CHECK(mesh.vertex_count() == 8);  // 2 faces x 4 corners: nothing shared when flat
        CHECK(mesh.triangle_count() == 4);
        for (const glm::vec3& n : mesh.normals) CHECK((n == glm::vec3(0, 0, 1) || n == glm::vec3(0, 1, 0)));
    }
    {  // s 1 with a 90 degree edge: beyond the 60 degree crease, so still hard
        const scanrast::Model m = scanrast::load_obj_from_string(box + "s 1\n" + faces);
        const scanrast::Mesh& mesh = m.meshes[0].mesh;
        for (const glm::vec3& n : mesh.normals) CHECK((n == glm::vec3(0, 0, 1) || n == glm::vec3(0, 1, 0)));
        // and with a crease of 100 degrees the shared edge's two vertices are averaged (and shared)
        const scanrast::Model soft = scanrast::load_obj_from_string(box + "s 1\n" + faces, {}, "soft",
                                                                    {.crease_angle_degrees = 100.0f});
        const scanrast::Mesh& sm = soft.meshes[0].mesh;
        CHECK(sm.vertex_count() == 6);
        int diagonal = 0;
        for (const glm::vec3& n : sm.normals)
            diagonal += std::abs(n.y - n.z) < 1e-5f && std::abs(n.y - std::sqrt(0.5f)) < 1e-5f;
        CHECK(diagonal == 2);
    }
    {  // a concave L-shaped hexagon: ear clipping keeps every triangle inside (total area 3)
        const scanrast::Model m =
            scanrast::load_obj_from_string("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n");
        const scanrast::Mesh& mesh = m.meshes[0].mesh;
        REQUIRE(mesh.triangle_count() == 4);
        float area = 0.0f;
        for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
            const glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                            c = mesh.positions[mesh.indices[t + 2]];
            const float z = glm::cross(b - a, c - a).z;
            CHECK(z > 0.0f);  // counter-clockwise as the polygon
            area += 0.5f * z;
        }
        CHECK(area == doctest::Approx(3.0f));
    }
}

TEST_CASE("BoxTextured: .gltf, embedded and .glb give the same mesh and texels, as the JSON and the PNG say") {
    const fs::path png = models / "glTF2/BoxTextured-glTF/CesiumLogoFlat.png";
    const scanrast::Texture expected = scanrast::read_texture(png.string());
    std::vector<scanrast::Model> loaded;
    for (const char* f : {"glTF2/BoxTextured-glTF/BoxTextured.gltf", "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf",
                          "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"}) {
        CAPTURE(f);
        const json j = gltf_json(models / f);
        const json& prim = j["meshes"][0]["primitives"][0];
        const std::size_t positions = j["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"];
        const std::size_t indices = j["accessors"][prim["indices"].get<int>()]["count"];
        REQUIRE(prim["attributes"].contains("NORMAL"));  // so the file's vertices are the mesh's
        const scanrast::Model m = scanrast::load_model((models / f).string());
        CHECK(m.warnings.empty());
        REQUIRE(m.meshes.size() == 1);
        CHECK(m.meshes[0].mesh.vertex_count() == positions);
        CHECK(m.meshes[0].mesh.triangle_count() == indices / 3);
        CHECK(m.meshes[0].mesh.texcoords.size() == positions);
        CHECK(m.materials.size() == j["materials"].size());
        REQUIRE(m.textures.size() == j["images"].size());
        const scanrast::Texture& t = m.textures[0].texture;
        REQUIRE(t.width() == expected.width());
        REQUIRE(t.height() == expected.height());
        CHECK(std::equal(t.texels_rgba8().begin(), t.texels_rgba8().end(), expected.texels_rgba8().begin(),
                         [](scanrast::Rgba8 a, scanrast::Rgba8 b) { return a == b; }));
        // The sampler, GL's enum values as the file writes them.
        const json& sampler = j["samplers"][0];
        REQUIRE(sampler["minFilter"] == 9986);  // NEAREST_MIPMAP_LINEAR
        CHECK(m.materials[0].sampler.min_filter == scanrast::Filter::nearest_mipmap_linear);
        const auto wrap = [](int gl) {
            return gl == 33071 ? scanrast::Wrap::clamp_to_edge
                   : gl == 33648 ? scanrast::Wrap::mirrored_repeat
                                 : scanrast::Wrap::repeat;  // 10497
        };
        CHECK(m.materials[0].sampler.wrap_s == wrap(sampler["wrapS"]));
        CHECK(m.materials[0].sampler.wrap_t == wrap(sampler["wrapT"]));
        loaded.push_back(m);
    }
    for (std::size_t k = 1; k < loaded.size(); ++k) {
        CHECK(loaded[k].meshes[0].mesh.positions == loaded[0].meshes[0].mesh.positions);
        CHECK(loaded[k].meshes[0].mesh.texcoords == loaded[0].meshes[0].mesh.texcoords);
        CHECK(loaded[k].meshes[0].mesh.indices == loaded[0].meshes[0].mesh.indices);
        CHECK(loaded[k].draws[0].model == loaded[0].draws[0].model);
    }
    draw_both_paths(loaded[2]);
}

namespace {
// A glTF node's local matrix as the spec defines it, in double, row r column c at [c][r] (column-major).
using Mat = std::array<std::array<double, 4>, 4>;
Mat mul(const Mat& a, const Mat& b) {
    Mat r{};
    for (int c = 0; c < 4; ++c)
        for (int i = 0; i < 4; ++i)
            for (int k = 0; k < 4; ++k) r[c][i] += a[k][i] * b[c][k];
    return r;
}
Mat local_matrix(const json& node) {
    Mat m{};
    for (int i = 0; i < 4; ++i) m[i][i] = 1.0;
    if (node.contains("matrix")) {
        for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = node["matrix"][i].get<double>();
        return m;
    }
    Mat t = m, r = m, s = m;
    if (node.contains("translation"))
        for (int i = 0; i < 3; ++i) t[3][i] = node["translation"][i].get<double>();
    if (node.contains("rotation")) {
        const double x = node["rotation"][0], y = node["rotation"][1], z = node["rotation"][2], w = node["rotation"][3];
        r[0] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w), 0};
        r[1] = {2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w), 0};
        r[2] = {2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y), 0};
    }
    if (node.contains("scale"))
        for (int i = 0; i < 3; ++i) s[i][i] = node["scale"][i].get<double>();
    return mul(mul(t, r), s);
}
struct ExpectedDraw {
    int mesh;
    std::size_t triangles;
    Mat world;
};
void walk(const json& j, int node, const Mat& parent, std::vector<ExpectedDraw>& out) {
    const json& n = j["nodes"][node];
    const Mat world = mul(parent, local_matrix(n));
    if (n.contains("mesh"))
        for (const json& p : j["meshes"][n["mesh"].get<int>()]["primitives"])
            out.push_back({n["mesh"].get<int>(), j["accessors"][p["indices"].get<int>()]["count"].get<std::size_t>() / 3,
                           world});
    if (n.contains("children"))
        for (const json& c : n["children"]) walk(j, c.get<int>(), world, out);
}
}  // namespace

TEST_CASE("2CylinderEngine.glb: the node hierarchy flattened, each primitive drawn with its node's world matrix") {
    const fs::path file = models / "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    const json j = gltf_json(file);
    std::vector<ExpectedDraw> expected;
    Mat identity{};
    for (int i = 0; i < 4; ++i) identity[i][i] = 1.0;
    for (const json& root : j["scenes"][j.value("scene", 0)]["nodes"]) walk(j, root.get<int>(), identity, expected);
    std::set<int> meshes_used;
    std::size_t primitives = 0;
    for (const ExpectedDraw& d : expected)
        if (meshes_used.insert(d.mesh).second) primitives += j["meshes"][d.mesh]["primitives"].size();
    REQUIRE(expected.size() > 10);  // a real hierarchy, nodes sharing meshes
    REQUIRE(expected.size() > primitives);

    const scanrast::Model m = scanrast::load_model(file.string());
    REQUIRE(m.draws.size() == expected.size());
    CHECK(m.meshes.size() == primitives);  // a mesh used by several nodes is loaded once
    CHECK(m.materials.size() == j["materials"].size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
        CAPTURE(k);
        CHECK(m.meshes[m.draws[k].mesh].mesh.triangle_count() == expected[k].triangles);
        double worst = 0.0, scale = 1.0;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) {
                worst = std::max(worst, std::abs(double(m.draws[k].model[c][r]) - expected[k].world[c][r]));
                scale = std::max(scale, std::abs(expected[k].world[c][r]));
            }
        CHECK(worst <= 1e-5 * scale);
    }
    draw_both_paths(m);
}

TEST_CASE("BoxTextured drawn from a known camera: the texture's texels where its face is") {
    scanrast::Model m = scanrast::load_model((models / "glTF2/BoxTextured-glTF/BoxTextured.gltf").string());
    REQUIRE(m.textures.size() == 1);
    m.materials[0].sampler = scanrast::Sampler{.min_filter = scanrast::Filter::nearest,
                                               .mag_filter = scanrast::Filter::nearest};
    const scanrast::Texture& tex = m.textures[0].texture;
    const scanrast::Mesh& mesh = m.meshes[0].mesh;
    const glm::mat4 world = m.draws[0].model;
    // The face whose world normal is +z, seen head on from +z: its four corners' window positions and texcoords.
    std::vector<std::uint32_t> face;
    for (std::uint32_t i = 0; i < mesh.vertex_count(); ++i) {
        const glm::vec3 n = glm::normalize(glm::vec3(world * glm::vec4(mesh.normals[i], 0.0f)));
        if (n.z > 0.999f) face.push_back(i);
    }
    REQUIRE(face.size() == 4);
    const int W = 160, H = 160;
    scanrast::Framebuffer fb(W, H);
    fb.clear({0, 0, 0, 1}, 1.0f);
    scanrast::Pipeline p;
    p.view = glm::lookAt(glm::vec3(0, 0, 3), glm::vec3(0), glm::vec3(0, 1, 0));
    p.projection = glm::perspective(glm::radians(40.0f), 1.0f, 0.5f, 10.0f);
    p.lighting = false;  // the material's diffuse colour (1 - 0.75 metallic = 1: the base colour) times the texel
    p.options.path = scanrast::Path::reference;
    const json j = gltf_json(models / "glTF2/BoxTextured-glTF/BoxTextured.gltf");
    const double metallic = j["materials"][0]["pbrMetallicRoughness"].value("metallicFactor", 1.0);
    REQUIRE(metallic == 0.0);
    scanrast::draw(fb, m, p);
    std::vector<glm::vec2> win(4), uv(4);
    for (int k = 0; k < 4; ++k) {
        const glm::vec4 clip = p.projection * p.view * world * glm::vec4(mesh.positions[face[std::size_t(k)]], 1.0f);
        win[std::size_t(k)] = {(clip.x / clip.w + 1.0f) * 0.5f * W, (clip.y / clip.w + 1.0f) * 0.5f * H};
        uv[std::size_t(k)] = mesh.texcoords[face[std::size_t(k)]];
    }
    // The face is parallel to the image plane: window position and texcoord are both affine in the face, so
    // a point at barycentric weights of three corners has the same weights in uv.
    const std::size_t a = 0, b = 1, c = 2;  // any three corners of a square span it
    int checked = 0, matched = 0;
    for (int sy = 1; sy < 8; ++sy)
        for (int sx = 1; sx < 8; ++sx) {
            // A point inside the quad: the bounding box of the four corners, sampled on a grid.
            const glm::vec2 lo = glm::min(glm::min(win[0], win[1]), glm::min(win[2], win[3]));
            const glm::vec2 hi = glm::max(glm::max(win[0], win[1]), glm::max(win[2], win[3]));
            const int x = int(lo.x + (hi.x - lo.x) * float(sx) / 8.0f), y = int(lo.y + (hi.y - lo.y) * float(sy) / 8.0f);
            const glm::vec2 q(float(x) + 0.5f, float(y) + 0.5f);
            // Barycentric weights of q in triangle (a, b, c), extended to the plane.
            const glm::vec2 e1 = win[b] - win[a], e2 = win[c] - win[a], d = q - win[a];
            const float det = e1.x * e2.y - e1.y * e2.x;
            const float wb = (d.x * e2.y - d.y * e2.x) / det, wc = (e1.x * d.y - e1.y * d.x) / det;
            const glm::vec2 t = uv[a] + wb * (uv[b] - uv[a]) + wc * (uv[c] - uv[a]);
            const int ti = int(std::floor(t.x * float(tex.width()))), tj = int(std::floor(t.y * float(tex.height())));
            const glm::vec4 got = fb.read(x, y);
            // Nearest texel, or a neighbour (the point may sit on a texel edge).
            bool ok = false;
            for (int dj = -1; dj <= 1 && !ok; ++dj)
                for (int di = -1; di <= 1 && !ok; ++di) {
                    const auto repeat = [](int i, int n) { return ((i % n) + n) % n; };  // the sampler's wrap
                    const glm::vec4 want =
                        tex.texel(0, repeat(ti + di, tex.width()), repeat(tj + dj, tex.height()));
                    ok = glm::all(glm::lessThanEqual(glm::abs(glm::vec3(got) - glm::vec3(want)), glm::vec3(2.5f / 255)));
                }
            ++checked;
            matched += ok;
        }
    CHECK(checked == 49);
    CHECK(matched == checked);
    // The logo has several colours: the face is not one flat colour (a texture that was not applied would be).
    std::set<std::uint32_t> colours;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const scanrast::Rgba8 px = fb.colour(x, y);
            colours.insert(std::uint32_t(px.r) << 16 | std::uint32_t(px.g) << 8 | px.b);
        }
    CHECK(colours.size() > 3);
}

TEST_CASE("broken files: a clear error naming the file and the problem, or the documented partial load") {
    const auto fails = [](const fs::path& f, const std::string& problem) {
        CAPTURE(f);
        try {
            (void)scanrast::load_model(f.string());
            FAIL("no error");
        } catch (const scanrast::error& e) {
            const std::string what = e.what();
            CAPTURE(what);
            CHECK(what.find(f.string()) != std::string::npos);
            CHECK(what.find(problem) != std::string::npos);
        }
    };
    fails(models / "invalid/empty.obj", "is empty");
    fails(models / "invalid/malformed.obj", "zero value for face index");  // `f 0 7 8 5`
    fails(models / "glTF2/IndexOutOfRange/IndexOutOfRange.gltf", "index 255 at position 0 is out of range (24 vertices)");
    fails(models / "glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", "is out of range (24 vertices)");
    fails(models / "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "is not finite");
    fails(models / "glTF2/MissingBin/BoxTextured.gltf", "BoxTextured0.bin");
    fails(models / "glTF2/RecursiveNodes/RecursiveNodes.gltf", "node 0 is its own ancestor");
    fails(models / "glTF2/wrongTypes/badArray.gltf", "nothing to draw");  // "primitives" is not an array
    fails(models / "invalid/empty.off", "unknown model format '.off'");
    fails(models / "glTF/BoxTextured-glTF/BoxTextured.gltf", "is glTF 1.0; only glTF 2.0 is read");
    fails(models / "no/such/file.obj", "no such file");

    // malformed2.obj: an empty `f` and an unknown material: the other faces, in the default material, warned.
    const scanrast::Model m2 = scanrast::load_model((models / "invalid/malformed2.obj").string());
    const ObjCounts c2 = count_obj(models / "invalid/malformed2.obj");
    CHECK(total_triangles(m2) == c2.triangles.at("DefaultDoesNotExist"));
    REQUIRE(m2.meshes.size() == 1);
    CHECK(m2.meshes[0].material == -1);
    CHECK(std::any_of(m2.warnings.begin(), m2.warnings.end(),
                      [](const std::string& w) { return w.find("DefaultDoesNotExist") != std::string::npos; }));
    draw_both_paths(m2);

    // wrongTypes: tinygltf skips a value of the wrong type (the default stands): the box loads.
    for (const char* f : {"badExtension.gltf", "badNumber.gltf", "badObject.gltf", "badString.gltf", "badUint.gltf"}) {
        CAPTURE(f);
        const scanrast::Model m = scanrast::load_model((models / "glTF2/wrongTypes" / f).string());
        CHECK(total_triangles(m) == 12);  // the box's 36 indices
        draw_both_paths(m);
    }

    // IncorrectVertexArrays: triangle lists of 36 and 35 vertices (with and without indices) and lines. The
    // triangles are drawn, a trailing vertex dropped with a warning; lines are not drawn, with a warning.
    const fs::path iva = models / "glTF2/IncorrectVertexArrays/Cube.gltf";
    const json j = gltf_json(iva);
    std::size_t triangles = 0, line_meshes = 0, truncated = 0;
    for (const json& mesh : j["meshes"]) {
        const json& p = mesh["primitives"][0];
        const std::size_t n = j["accessors"][p.contains("indices") ? p["indices"].get<int>()
                                                                   : p["attributes"]["POSITION"].get<int>()]["count"];
        if (p.value("mode", 4) == 4) {
            triangles += n / 3;
            truncated += n % 3 != 0;
        } else {
            ++line_meshes;
        }
    }
    const scanrast::Model mv = scanrast::load_model(iva.string());
    CHECK(total_triangles(mv) == triangles);
    const auto warned = [&](const std::string& s) {
        return std::size_t(std::count_if(mv.warnings.begin(), mv.warnings.end(),
                                         [&](const std::string& w) { return w.find(s) != std::string::npos; }));
    };
    CHECK(warned("not a multiple of 3") == truncated);
    CHECK(warned("points or lines") == line_meshes);
    draw_both_paths(mv);
}

TEST_CASE("OBJ from memory: indices out of range are errors naming the face, before anything is read by them") {
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    CHECK_THROWS_WITH_AS(scanrast::load_obj_from_string(tri + "f 1 2 4\n", {}, "t.obj"),
                         doctest::Contains("t.obj: face 1 refers to vertex 4, out of range (the file has 3 vertices)"),
                         scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::load_obj_from_string(tri + "f 1 2 3 7\n", {}, "q.obj"),
                         doctest::Contains("vertex 7, out of range"), scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::load_obj_from_string(tri + "vn 0 0 1\nf 1//1 2//2 3//1\n", {}, "n.obj"),
                         doctest::Contains("refers to normal 2, out of range"), scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::load_obj_from_string("v 0 0 0\n", {}, "nofaces.obj"),
                         doctest::Contains("nofaces.obj: has no faces"), scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::load_obj_from_string("   \n"), doctest::Contains("is empty"), scanrast::error);
    // A position beyond float is not finite: an error; a normal that is not finite is taken as (0, 0, 1).
    CHECK_THROWS_WITH_AS(scanrast::load_obj_from_string("v 1e39 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", {}, "big.obj"),
                         doctest::Contains("big.obj: face 1 has a vertex that is not finite"), scanrast::error);
    const scanrast::Model nn = scanrast::load_obj_from_string(tri + "vn 0 1e39 0\nf 1//1 2//1 3//1\n");
    for (const glm::vec3& n : nn.meshes[0].mesh.normals) CHECK(n == glm::vec3(0, 0, 1));
    // Relative (negative) indices are the file's own: -1 is the last vertex so far.
    const scanrast::Model m = scanrast::load_obj_from_string(tri + "f -3 -2 -1\n");
    CHECK(m.meshes[0].mesh.positions[2] == glm::vec3(0, 1, 0));
}

TEST_CASE("texture paths: relative to the model, \\ as /, spaces, another letter case; a missing one warns") {
    const fs::path dir = work_dir / "paths";
    fs::create_directories(dir / "sub dir");
    scanrast::Framebuffer red(2, 2);
    red.clear({1, 0, 0, 1}, 1.0f);
    scanrast::write_image((dir / "sub dir" / "Red Tex.PNG").string(), red);
    std::ofstream(dir / "m.mtl") << "newmtl a\nKd 1 1 1\nmap_Kd .\\sub dir\\red tex.png\n"
                                 << "newmtl b\nKd 0 1 0\nd 0.5\nmap_Kd missing.png\n";
    std::ofstream(dir / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                 << "usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 3/3 2/2\n";
    const scanrast::Model m = scanrast::load_model((dir / "m.obj").string());
    REQUIRE(m.materials.size() == 2);
    CHECK(m.materials[0].texture == 0);
    REQUIRE(m.textures.size() == 1);
    CHECK(m.textures[0].texture.texel(0, 0, 0) == glm::vec4(1, 0, 0, 1));
    CHECK(m.materials[1].texture == -1);
    CHECK(m.materials[1].alpha_mode == scanrast::AlphaMode::blend);  // d 0.5
    CHECK(m.materials[1].material.alpha == doctest::Approx(0.5));
    REQUIRE(m.warnings.size() == 1);
    CHECK(m.warnings[0].find("missing.png") != std::string::npos);
    draw_both_paths(m);
    fs::remove_all(work_dir);
}

TEST_CASE("GLB from memory: the same model as from the file; external URIs are not read") {
    const fs::path file = models / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
    const std::string bytes = read_file(file);
    const std::span<const unsigned char> span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
    const scanrast::Model a = scanrast::load_glb_from_memory(span, "box.glb");
    const scanrast::Model b = scanrast::load_model(file.string());
    CHECK(a.meshes[0].mesh.positions == b.meshes[0].mesh.positions);
    CHECK(a.textures.size() == 1);
    CHECK_THROWS_WITH_AS(scanrast::load_glb_from_memory(span.first(40), "cut.glb"), doctest::Contains("cut.glb"),
                         scanrast::error);
    CHECK_THROWS_WITH_AS(scanrast::load_glb_from_memory({}, "none.glb"), doctest::Contains("none.glb: is empty"),
                         scanrast::error);
}

namespace {
// A GLB of `json_text` and the binary chunk `bin` (glTF 2.0, 4.4: each chunk padded to 4 bytes).
std::vector<unsigned char> make_glb(std::string json_text, std::string bin) {
    while (json_text.size() % 4) json_text += ' ';
    while (bin.size() % 4) bin += '\0';
    std::string out = "glTF";
    const auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    u32(2);
    u32(std::uint32_t(12 + 8 + json_text.size() + 8 + bin.size()));
    u32(std::uint32_t(json_text.size()));
    u32(0x4E4F534A);  // JSON
    out += json_text;
    u32(std::uint32_t(bin.size()));
    u32(0x004E4942);  // BIN
    out += bin;
    return {out.begin(), out.end()};
}
template <class T> std::string bytes_of(std::initializer_list<T> values) {
    std::string s;
    for (const T v : values) s.append(reinterpret_cast<const char*>(&v), sizeof v);
    return s;
}
}  // namespace

TEST_CASE("glTF by hand: T R S nodes, strips, colours, texcoords, generated normals, the material mapping") {
    // Buffer: 3 positions (36 bytes), 3 texcoords (24), 3 ushort indices (6 + 2 padding), 3 RGBA8 colours (12).
    const std::string bin = bytes_of<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}) + bytes_of<float>({0, 0, 1, 0, 0, 1}) +
                            bytes_of<std::uint16_t>({0, 1, 2, 0}) +
                            bytes_of<std::uint8_t>({255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255});
    const json j = json::parse(R"({
      "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"translation": [1, 0, 0], "rotation": [0, 0, 0.7071068, 0.7071068], "scale": [2, 2, 2],
                 "children": [1], "mesh": 0},
                {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 1], "mesh": 1}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "COLOR_0": 3}, "indices": 2,
                                  "material": 0}]},
                 {"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 4}, "mode": 5, "material": 1},
                                 {"attributes": {"POSITION": 0}, "mode": 1}]}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.2, 0.6], "metallicFactor": 0.5,
                                              "roughnessFactor": 0.3},
                     "alphaMode": "MASK", "alphaCutoff": 0.4, "doubleSided": true},
                    {"alphaMode": "BLEND", "emissiveFactor": [0.1, 0, 0]}],
      "buffers": [{"byteLength": 80}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24},
                      {"buffer": 0, "byteOffset": 60, "byteLength": 6}, {"buffer": 0, "byteOffset": 68, "byteLength": 12}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
                    {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"},
                    {"bufferView": 3, "componentType": 5121, "normalized": true, "count": 3, "type": "VEC4"},
                    {"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC3"}]
    })");
    REQUIRE(bin.size() == 80);
    const std::vector<unsigned char> glb = make_glb(j.dump(), bin);
    const scanrast::Model m = scanrast::load_glb_from_memory(glb, "hand.glb");

    // Draws: node 0's triangle, node 1's strip (3 vertices: 1 triangle); its lines are skipped.
    REQUIRE(m.draws.size() == 2);
    Mat identity{};
    for (int i = 0; i < 4; ++i) identity[i][i] = 1.0;
    const Mat w0 = mul(identity, local_matrix(j["nodes"][0])), w1 = mul(w0, local_matrix(j["nodes"][1]));
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            CHECK(m.draws[0].model[c][r] == doctest::Approx(w0[c][r]).epsilon(1e-6));
            CHECK(m.draws[1].model[c][r] == doctest::Approx(w1[c][r]).epsilon(1e-6));
        }
    const scanrast::Mesh& tri = m.meshes[m.draws[0].mesh].mesh;
    const scanrast::Mesh& strip = m.meshes[m.draws[1].mesh].mesh;
    CHECK(tri.triangle_count() == 1);
    CHECK(strip.triangle_count() == 1);
    // Flat normals (none in the file; NORMAL of 2 elements for 3 positions is left out, warned).
    for (const glm::vec3& n : tri.normals) CHECK(n == glm::vec3(0, 0, 1));
    for (const glm::vec3& n : strip.normals) CHECK(n == glm::vec3(0, 0, 1));
    const auto warned = [&](const std::string& s) {
        return std::any_of(m.warnings.begin(), m.warnings.end(), [&](auto& w) { return w.find(s) != std::string::npos; });
    };
    CHECK(warned("NORMAL has 2 elements for 3 positions"));
    CHECK(warned("points or lines"));
    // Colours (normalized bytes) and texcoords (v stored as 1 - v), per corner of the triangle.
    REQUIRE(tri.colours.size() == 3);
    REQUIRE(tri.texcoords.size() == 3);
    const glm::vec3 colours[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const glm::vec2 uv[3] = {{0, 1}, {1, 1}, {0, 0}};  // the file's (0, 0), (1, 0), (0, 1)
    for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t v = tri.indices[k];
        CHECK(tri.colours[v] == colours[k]);
        CHECK(tri.texcoords[v] == uv[k]);
    }
    // Material 0 by the README's formulas: base (1, 0.5, 0.2), m 0.5, r 0.3.
    REQUIRE(m.materials.size() == 2);
    const scanrast::ModelMaterial& m0 = m.materials[0];
    const glm::vec3 base(1, 0.5f, 0.2f);
    for (int c = 0; c < 3; ++c) {
        CHECK(m0.material.diffuse[c] == doctest::Approx(base[c] * (1 - 0.75 * 0.5)));
        CHECK(m0.material.ambient[c] == doctest::Approx(base[c] * (1 - 0.75 * 0.5)));
        CHECK(m0.material.specular[c] == doctest::Approx((0.04 + (base[c] - 0.04) * 0.5) * (1 - 0.3)));
    }
    CHECK(m0.material.shininess == doctest::Approx(128.0));  // 2 / 0.3^4 - 2 = 244.9, clamped
    CHECK(m0.material.alpha == doctest::Approx(0.6));
    CHECK(m0.alpha_mode == scanrast::AlphaMode::mask);
    CHECK(m0.alpha_cutoff == doctest::Approx(0.4));
    const scanrast::Pipeline p0 = scanrast::model_pipeline(m, m.draws[0], {});
    CHECK(p0.alpha_cutoff == doctest::Approx(0.4));
    CHECK(p0.options.cull == scanrast::CullMode::none);  // doubleSided
    CHECK(p0.options.blend == scanrast::BlendMode::none);
    // Material 1: the defaults (base 1, metallic 1, roughness 1), BLEND.
    const scanrast::ModelMaterial& m1 = m.materials[1];
    CHECK(m1.material.diffuse == glm::vec3(0.25f));
    CHECK(m1.material.specular == glm::vec3(0.0f));
    CHECK(m1.material.shininess == 1.0f);  // 2 / 1 - 2 = 0, clamped to 1
    CHECK(m1.material.emission == glm::vec3(0.1f, 0, 0));
    const scanrast::Pipeline p1 = scanrast::model_pipeline(m, m.draws[1], {});
    CHECK(p1.options.blend == scanrast::BlendMode::alpha);
    CHECK(p1.options.cull == scanrast::CullMode::back);
    CHECK(p1.alpha_cutoff == 0.0f);
    draw_both_paths(m);

    // The same GLB with an index accessor running past its buffer view, and with a sparse accessor.
    json past = j;
    past["accessors"][2]["count"] = 4;
    CHECK_THROWS_WITH_AS(scanrast::load_glb_from_memory(make_glb(past.dump(), bin), "past.glb"),
                         doctest::Contains("past.glb: mesh 0 primitive 0 indices (accessor 2): 4 elements do not fit"),
                         scanrast::error);
    json offset = j;
    offset["bufferViews"][0]["byteLength"] = 1000;
    CHECK_THROWS_WITH_AS(scanrast::load_glb_from_memory(make_glb(offset.dump(), bin), "view.glb"),
                         doctest::Contains("lies outside buffer 0"), scanrast::error);
    json cycle = j;
    cycle["nodes"][1]["children"] = json::array({0});
    CHECK_THROWS_WITH_AS(scanrast::load_glb_from_memory(make_glb(cycle.dump(), bin), "cycle.glb"),
                         doctest::Contains("node 0 is its own ancestor"), scanrast::error);
    json uint_indices = j;  // 32-bit indices, read exactly
    uint_indices["accessors"][2]["componentType"] = 5125;
    uint_indices["accessors"][2]["count"] = 2;  // 8 bytes: two uint32 (0 | 1 << 16, 2): index 65536 is out of range
    uint_indices["bufferViews"][2]["byteLength"] = 8;
    CHECK_THROWS_WITH_AS(scanrast::load_glb_from_memory(make_glb(uint_indices.dump(), bin), "u32.glb"),
                         doctest::Contains("index 65536 at position 0 is out of range (3 vertices)"), scanrast::error);
}

TEST_CASE("glTF image URIs: relative to the file, %20 for a space; a missing image warns and draws the colour") {
    const fs::path src = models / "glTF2/BoxTextured-glTF";
    const fs::path dir = work_dir / "gltf uris";
    fs::create_directories(dir / "tex dir");
    fs::copy_file(src / "BoxTextured0.bin", dir / "BoxTextured0.bin");
    fs::copy_file(src / "CesiumLogoFlat.png", dir / "tex dir" / "my logo.png");
    json j = gltf_json(src / "BoxTextured.gltf");
    j["images"][0]["uri"] = "tex%20dir/my%20logo.png";
    std::ofstream(dir / "spaces.gltf") << j.dump();
    j["images"][0]["uri"] = "no such.png";
    std::ofstream(dir / "missing.gltf") << j.dump();

    const scanrast::Model found = scanrast::load_model((dir / "spaces.gltf").string());
    CHECK(found.warnings.empty());
    REQUIRE(found.textures.size() == 1);
    CHECK(found.materials[0].texture == 0);
    const scanrast::Model missing = scanrast::load_model((dir / "missing.gltf").string());
    CHECK(missing.textures.empty());
    CHECK(missing.materials[0].texture == -1);
    CHECK_FALSE(missing.warnings.empty());
    CHECK(std::any_of(missing.warnings.begin(), missing.warnings.end(),
                      [](const std::string& w) { return w.find("no such.png") != std::string::npos; }));
    draw_both_paths(missing);
    fs::remove_all(work_dir);
}
