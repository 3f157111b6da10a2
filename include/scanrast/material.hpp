#pragma once
// Surface reflection coefficients (separate RGB for every term) and the
// classic material table of McReynolds and Blythe ("Advanced Graphics
// Programming Techniques Using OpenGL", SIGGRAPH course notes), whose
// shininess is the specular exponent (the table's fraction x 128).

#include "detail/config.hpp"
#if SCANRAST_CXX20

#include <array>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "detail/numeric.hpp"

namespace scanrast {

struct Material {
    glm::vec3 ambient{0.2f, 0.2f, 0.2f};   // ka
    glm::vec3 diffuse{0.8f, 0.8f, 0.8f};   // kd
    glm::vec3 specular{0.0f, 0.0f, 0.0f};  // ks
    glm::vec3 emission{0.0f, 0.0f, 0.0f};  // ke: light the surface gives off itself
    float shininess = 0.0f;                // the exponent of the specular term
    float alpha = 1.0f;                    // the diffuse alpha: a lit colour's alpha (OpenGL 2.1, 2.14.1)
};

// Throws scanrast::error naming the first bad field (NaN, infinity,
// negative shininess).
inline void validate(const Material& m, std::string_view where = "material") {
    const auto fail = [&](const char* field) { throw error(std::string(where) + "." + field + " is not finite"); };
    if (!detail::all_finite(m.ambient)) fail("ambient");
    if (!detail::all_finite(m.diffuse)) fail("diffuse");
    if (!detail::all_finite(m.specular)) fail("specular");
    if (!detail::all_finite(m.emission)) fail("emission");
    if (!std::isfinite(m.shininess)) fail("shininess");
    if (!std::isfinite(m.alpha)) fail("alpha");
    if (m.shininess < 0.0f)
        throw error(std::string(where) + ".shininess is negative (" + std::to_string(m.shininess) + ")");
}

namespace materials {
// The seed's three rows, exactly.
inline constexpr Material brass{{0.329412f, 0.223529f, 0.027451f},
                                {0.780392f, 0.568627f, 0.113725f},
                                {0.992157f, 0.941176f, 0.807843f},
                                {0.0f, 0.0f, 0.0f},
                                27.8974f};
inline constexpr Material polished_silver{{0.23125f, 0.23125f, 0.23125f},
                                          {0.2775f, 0.2775f, 0.2775f},
                                          {0.773911f, 0.773911f, 0.773911f},
                                          {0.0f, 0.0f, 0.0f},
                                          89.6f};
inline constexpr Material black_plastic{
    {0.0f, 0.0f, 0.0f}, {0.01f, 0.01f, 0.01f}, {0.5f, 0.5f, 0.5f}, {0.0f, 0.0f, 0.0f}, 32.0f};
// The rest of the table.
inline constexpr Material bronze{{0.2125f, 0.1275f, 0.054f},
                                 {0.714f, 0.4284f, 0.18144f},
                                 {0.393548f, 0.271906f, 0.166721f},
                                 {0.0f, 0.0f, 0.0f},
                                 25.6f};
inline constexpr Material polished_bronze{
    {0.25f, 0.148f, 0.06475f}, {0.4f, 0.2368f, 0.1036f}, {0.774597f, 0.458561f, 0.200621f}, {0.0f, 0.0f, 0.0f}, 76.8f};
inline constexpr Material chrome{
    {0.25f, 0.25f, 0.25f}, {0.4f, 0.4f, 0.4f}, {0.774597f, 0.774597f, 0.774597f}, {0.0f, 0.0f, 0.0f}, 76.8f};
inline constexpr Material copper{{0.19125f, 0.0735f, 0.0225f},
                                 {0.7038f, 0.27048f, 0.0828f},
                                 {0.256777f, 0.137622f, 0.086014f},
                                 {0.0f, 0.0f, 0.0f},
                                 12.8f};
inline constexpr Material polished_copper{{0.2295f, 0.08825f, 0.0275f},
                                          {0.5508f, 0.2118f, 0.066f},
                                          {0.580594f, 0.223257f, 0.0695701f},
                                          {0.0f, 0.0f, 0.0f},
                                          51.2f};
inline constexpr Material gold{{0.24725f, 0.1995f, 0.0745f},
                               {0.75164f, 0.60648f, 0.22648f},
                               {0.628281f, 0.555802f, 0.366065f},
                               {0.0f, 0.0f, 0.0f},
                               51.2f};
inline constexpr Material polished_gold{{0.24725f, 0.2245f, 0.0645f},
                                        {0.34615f, 0.3143f, 0.0903f},
                                        {0.797357f, 0.723991f, 0.208006f},
                                        {0.0f, 0.0f, 0.0f},
                                        83.2f};
inline constexpr Material pewter{{0.105882f, 0.058824f, 0.113725f},
                                 {0.427451f, 0.470588f, 0.541176f},
                                 {0.333333f, 0.333333f, 0.521569f},
                                 {0.0f, 0.0f, 0.0f},
                                 9.84615f};
inline constexpr Material silver{{0.19225f, 0.19225f, 0.19225f},
                                 {0.50754f, 0.50754f, 0.50754f},
                                 {0.508273f, 0.508273f, 0.508273f},
                                 {0.0f, 0.0f, 0.0f},
                                 51.2f};
inline constexpr Material emerald{{0.0215f, 0.1745f, 0.0215f},
                                  {0.07568f, 0.61424f, 0.07568f},
                                  {0.633f, 0.727811f, 0.633f},
                                  {0.0f, 0.0f, 0.0f},
                                  76.8f};
inline constexpr Material jade{
    {0.135f, 0.2225f, 0.1575f}, {0.54f, 0.89f, 0.63f}, {0.316228f, 0.316228f, 0.316228f}, {0.0f, 0.0f, 0.0f}, 12.8f};
inline constexpr Material obsidian{{0.05375f, 0.05f, 0.06625f},
                                   {0.18275f, 0.17f, 0.22525f},
                                   {0.332741f, 0.328634f, 0.346435f},
                                   {0.0f, 0.0f, 0.0f},
                                   38.4f};
inline constexpr Material pearl{{0.25f, 0.20725f, 0.20725f},
                                {1.0f, 0.829f, 0.829f},
                                {0.296648f, 0.296648f, 0.296648f},
                                {0.0f, 0.0f, 0.0f},
                                11.264f};
inline constexpr Material ruby{{0.1745f, 0.01175f, 0.01175f},
                               {0.61424f, 0.04136f, 0.04136f},
                               {0.727811f, 0.626959f, 0.626959f},
                               {0.0f, 0.0f, 0.0f},
                               76.8f};
inline constexpr Material turquoise{{0.1f, 0.18725f, 0.1745f},
                                    {0.396f, 0.74151f, 0.69102f},
                                    {0.297254f, 0.30829f, 0.306678f},
                                    {0.0f, 0.0f, 0.0f},
                                    12.8f};
inline constexpr Material black_rubber{
    {0.02f, 0.02f, 0.02f}, {0.01f, 0.01f, 0.01f}, {0.4f, 0.4f, 0.4f}, {0.0f, 0.0f, 0.0f}, 10.0f};

struct Named {
    std::string_view name;
    Material material;
};

// The whole table in the order of the course notes.
inline constexpr std::array<Named, 19> table{{
    {"brass", brass},
    {"bronze", bronze},
    {"polished bronze", polished_bronze},
    {"chrome", chrome},
    {"copper", copper},
    {"polished copper", polished_copper},
    {"gold", gold},
    {"polished gold", polished_gold},
    {"pewter", pewter},
    {"silver", silver},
    {"polished silver", polished_silver},
    {"emerald", emerald},
    {"jade", jade},
    {"obsidian", obsidian},
    {"pearl", pearl},
    {"ruby", ruby},
    {"turquoise", turquoise},
    {"black plastic", black_plastic},
    {"black rubber", black_rubber},
}};

// Looks a material up by its table name ("polished gold") or the spelling of
// its constant ("polished_gold"); throws scanrast::error if unknown.
inline Material by_name(std::string_view name) {
    const auto same = [](std::string_view table_name, std::string_view given) {
        if (table_name.size() != given.size()) return false;
        for (std::size_t i = 0; i < given.size(); ++i)
            if (table_name[i] != (given[i] == '_' ? ' ' : given[i])) return false;
        return true;
    };
    for (const Named& n : table)
        if (same(n.name, name)) return n.material;
    std::string known;
    for (const Named& n : table) known += (known.empty() ? "" : ", ") + std::string(n.name);
    throw error("unknown material '" + std::string(name) + "' (known: " + known + ")");
}
}  // namespace materials

}  // namespace scanrast
#endif  // SCANRAST_CXX20
