// `tabor verify --quick` as ctest runs it: every check of the quick set passes, and every record
// carries the fields a report needs (case, quantity, value, reference, reference_source,
// rel_error, tolerance, passed). The tolerances themselves are stated once, in verification/src/cases.cpp.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace {
int run(const std::string& cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(TaborVerify, QuickSetPasses) {
    const auto out = std::filesystem::temp_directory_path() / ("tabor_verify_quick_" + std::to_string(::getpid()));
    std::filesystem::remove_all(out);
    const int rc = run(std::string(TABOR_CLI) + " verify --quick --out " + out.string() + " 2> " + (out.string() + ".log"));
    std::ifstream log(out.string() + ".log");
    std::string line, text;
    while (std::getline(log, line)) text += line + "\n";
    EXPECT_EQ(rc, 0) << text;
    std::ifstream f(out / "verification.json");
    ASSERT_TRUE(f.good());
    const auto j = nlohmann::json::parse(f);
    ASSERT_GT(j["checks"].size(), 30u);
    for (const auto& c : j["checks"]) {
        for (const char* key : {"case", "quantity", "value", "reference", "reference_source", "rel_error", "tolerance", "passed"})
            EXPECT_TRUE(c.contains(key)) << key << " missing in " << c.dump();
        EXPECT_FALSE(c["reference_source"].get<std::string>().empty());
        EXPECT_TRUE(c["passed"].get<bool>()) << c.dump();
    }
    EXPECT_EQ(j["summary"]["failed"].get<int>(), 0);
    if (std::filesystem::exists("/usr/bin/python3")) {
        EXPECT_TRUE(std::filesystem::exists(out / "verification.html"));
    }
    std::filesystem::remove_all(out);
    std::filesystem::remove(out.string() + ".log");
}

TEST(TaborVerify, UnknownCaseIsBadInput) {
    EXPECT_EQ(run(std::string(TABOR_CLI) + " verify --case no_such_case --out /tmp/tabor_verify_none 2>/dev/null"), 2);
    EXPECT_FALSE(std::filesystem::exists("/tmp/tabor_verify_none/verification.json"));
}
