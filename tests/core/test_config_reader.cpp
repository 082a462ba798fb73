// TableReader and the --set overrides on the edges of their input: integers a double cannot hold
// exactly, array indices longer than any size_t, and text that is not UTF-8.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tabor/core/config.hpp"

using namespace tabor;
namespace fs = std::filesystem;

namespace {

toml::table parse(const std::string& text) { return toml::parse(text); }

fs::path write_temp(const std::string& name, const std::string& text) {
    const fs::path p = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".toml");
    std::ofstream(p) << text;
    return p;
}

}  // namespace

// 2^53 + 1 = 9007199254740993 has no double; toml++'s value<double>() is then empty and
// number() aborted with std::bad_optional_access. It is read as the nearest double, 2^53.
TEST(ConfigReader, IntegerAbove2To53IsANumber) {
    const toml::table t = parse("a = 9007199254740993\nv = [1, 9007199254740993, 3]\nl = [9007199254740993]\nm = -9223372036854775808\n");
    TableReader r(t, "in.toml");
    EXPECT_EQ(r.number("a"), 9007199254740992.0);
    EXPECT_EQ(r.vec3("v").y, 9007199254740992.0);
    EXPECT_EQ(r.numbers("l").at(0), 9007199254740992.0);
    EXPECT_EQ(r.number("m"), -9223372036854775808.0);
    EXPECT_THROW(r.in_range("a", 0.0, true, 1.0, false), ConfigError);
}

// A 20-digit path index overflowed std::stoul (std::out_of_range, uncaught).
TEST(ConfigReader, OverrideIndexLongerThanSizeT) {
    const fs::path p = write_temp("cfg_index", "[[stages]]\nmax_duration_s = 1.0\n");
    try {
        parse_config_file(p.string(), {"stages.99999999999999999999.max_duration_s=1"});
        FAIL() << "accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("an index from 0 to 0"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parse_config_file(p.string(), {"stages.18446744073709551616=1"}), ConfigError);
    EXPECT_NO_THROW(parse_config_file(p.string(), {"stages.0.max_duration_s=2"}));
}

// TOML text is UTF-8; an override that is not (a bare word from a shell) is bad input.
TEST(ConfigReader, OverrideNotUtf8) {
    const fs::path p = write_temp("cfg_utf8", "[run]\nname = \"x\"\n");
    EXPECT_THROW(parse_config_file(p.string(), {"run.name=\xff"}), ConfigError);
    EXPECT_THROW(parse_config_file(p.string(), {"run.\xc3=1"}), ConfigError);
    EXPECT_NO_THROW(parse_config_file(p.string(), {"run.name=\xc3\xa9t\xc3\xa9"}));  // "été"
}

TEST(ConfigReader, Utf8Validator) {
    EXPECT_TRUE(is_valid_utf8("plain"));
    EXPECT_TRUE(is_valid_utf8("\xe2\x82\xac"));            // €
    EXPECT_TRUE(is_valid_utf8("\xf0\x9f\x98\x80"));        // U+1F600
    EXPECT_FALSE(is_valid_utf8("\xff"));
    EXPECT_FALSE(is_valid_utf8("\xc0\xaf"));               // overlong '/'
    EXPECT_FALSE(is_valid_utf8("\xed\xa0\x80"));           // surrogate U+D800
    EXPECT_FALSE(is_valid_utf8("\xf4\x90\x80\x80"));       // above U+10FFFF
    EXPECT_FALSE(is_valid_utf8("\xe2\x82"));               // cut
}

// An input file is a regular file of a human's size: /dev/zero was read without end.
TEST(ConfigReader, DeviceIsNoInputFile) {
    EXPECT_THROW(parse_config_file("/dev/zero"), ConfigError);
    EXPECT_THROW(parse_config_file(fs::temp_directory_path().string()), ConfigError);
}
