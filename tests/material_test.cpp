// material.hpp: looking materials up by name.
#include <doctest/doctest.h>

#include <stdexcept>
#include <string>

#include <scanrast/material.hpp>

namespace {

bool same(const scanrast::Material& a, const scanrast::Material& b) {
    return a.ambient == b.ambient && a.diffuse == b.diffuse && a.specular == b.specular && a.emission == b.emission &&
           a.shininess == b.shininess;
}

}  // namespace

TEST_CASE("by_name accepts the table's names and the constants' spellings") {
    using namespace scanrast::materials;
    CHECK(same(by_name("polished gold"), polished_gold));
    CHECK(same(by_name("polished_gold"), polished_gold));
    CHECK(same(by_name("black_rubber"), black_rubber));
    CHECK(same(by_name("brass"), brass));
    for (const Named& row : table) {
        std::string constant(row.name);
        for (char& c : constant)
            if (c == ' ') c = '_';
        INFO(constant);
        CHECK(same(by_name(constant), row.material));
    }
}

TEST_CASE("by_name: an unknown name throws, naming it and the known ones") {
    using scanrast::materials::by_name;
    for (const char* bad : {"polished  gold", "polished-gold", "Polished gold", "polished_gold_", "", "_"}) {
        INFO(bad);
        std::string message;
        try {
            (void)by_name(bad);
        } catch (const scanrast::error& e) {
            message = e.what();
        }
        CHECK(message.find("unknown material '" + std::string(bad) + "'") != std::string::npos);
        CHECK(message.find("polished gold") != std::string::npos);
    }
}
