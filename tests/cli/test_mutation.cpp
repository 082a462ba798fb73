// Deterministic mutation test of the `tabor` program: a few hundred mutants of shipped inputs
// (numbers replaced by edge values, lines deleted, duplicated or swapped, files cut short, stray
// bytes, names swapped, `--set` overrides of every key) run through tabor::cli::tabor_main in a
// forked child each (no new executable per mutant, so the whole test takes well under 2 min),
// and each must end by the README's contract:
//   - an exit code in {0, 1, 2, 3}, never a signal (abort, SIGSEGV, sanitizer report), never a
//     hang (killed after kMutantSeconds) or an allocation beyond run_tabor's memory limit;
//   - exit code 2: nothing written (the output folder absent or empty);
//   - exit code 0: a summary.json that parses and holds no NaN (null) in its final state.
// The mutants are the same on every run (a fixed seed); a failure names the mutant so that it can
// be reproduced with `tabor run` by hand.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "support/cli_run.hpp"
#include "support/fixtures.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kMutantSeconds = 30;

/// Values that probe each kind of check: signs, zero, the ends of double precision, non-finite
/// numbers, integers beyond 2^53 and 2^64, wrong types.
const std::vector<std::string> kEdgeValues = {"0", "-0.0", "-1", "1", "2.5", "1e308", "-1e308", "1e-320", "nan", "inf", "-inf",
                                              "9007199254740993", "18446744073709551616", "-9223372036854775808", "\"x\"", "\"\"",
                                              "true", "[]", "[1, 2]", "[nan, 0, 0]", "{}", "1e-300", "3e9", "0.74", "1000000000"};
const std::vector<std::string> kNames = {"\"powder\"", "\"plate\"", "\"*\"", "\"pa6\"", "\"tabulated\"", "\"mesh\"", "\"dynamic\"",
                                         "\"clump\"", "\"pair\"", "\"box\"", "\"cylinder\"", "\"history\""};

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream is(text);
    std::string l;
    while (std::getline(is, l)) out.push_back(l);
    return out;
}

std::string join(const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
}

/// Every leaf key path of a TOML table, in `--set` syntax (array elements by index).
void leaf_paths(const toml::node& n, const std::string& prefix, std::vector<std::string>& out) {
    if (const auto* t = n.as_table()) {
        for (const auto& [k, v] : *t) leaf_paths(v, prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str()), out);
    } else if (const auto* a = n.as_array(); a && !a->empty() && a->front().is_table()) {
        for (std::size_t i = 0; i < a->size(); ++i) leaf_paths(*a->get(i), prefix + "." + std::to_string(i), out);
    } else {
        out.push_back(prefix);
    }
}

struct Mutant {
    std::string description;
    std::string text;               ///< the mutated input file
    std::vector<std::string> sets;  ///< extra --set overrides
};

/// The k-th mutant of `base` (deterministic in rng).
Mutant mutate(const std::string& base, const std::vector<std::string>& keys, std::mt19937_64& rng) {
    auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
    std::vector<std::string> lines = lines_of(base);
    Mutant m;
    const std::size_t kind = pick(8);
    const std::size_t li = pick(lines.size());
    switch (kind) {
        case 0: {  // a number on a line replaced by an edge value
            std::string& l = lines[li];
            const auto eq = l.find('=');
            const std::string v = kEdgeValues[pick(kEdgeValues.size())];
            if (eq != std::string::npos) l = l.substr(0, eq + 1) + " " + v;
            m.description = "line " + std::to_string(li + 1) + " := " + v;
            break;
        }
        case 1:
            m.description = "line " + std::to_string(li + 1) + " deleted";
            lines.erase(lines.begin() + static_cast<long>(li));
            break;
        case 2:
            m.description = "line " + std::to_string(li + 1) + " duplicated";
            lines.insert(lines.begin() + static_cast<long>(li), lines[li]);
            break;
        case 3: {
            const std::size_t lj = pick(lines.size());
            m.description = "lines " + std::to_string(li + 1) + " and " + std::to_string(lj + 1) + " swapped";
            std::swap(lines[li], lines[lj]);
            break;
        }
        case 4: {
            const std::string t = join(lines);
            const std::size_t cut = pick(t.size());
            m.description = "cut at byte " + std::to_string(cut);
            m.text = t.substr(0, cut);
            return m;
        }
        case 5: {
            std::string t = join(lines);
            const char bytes[] = {'\xff', '\0', '"', '[', ']', '=', '{', '\n', '\xc3', '#', ',', '.'};
            const std::size_t at = pick(t.size());
            const char b = bytes[pick(sizeof bytes)];
            m.description = "byte " + std::to_string(static_cast<unsigned char>(b)) + " inserted at " + std::to_string(at);
            t.insert(t.begin() + static_cast<long>(at), b);
            m.text = t;
            return m;
        }
        case 6: {  // a quoted name replaced by another name
            std::string& l = lines[li];
            const auto q = l.find('"');
            const auto q2 = q == std::string::npos ? q : l.find('"', q + 1);
            const std::string v = kNames[pick(kNames.size())];
            if (q2 != std::string::npos) l = l.substr(0, q) + v + l.substr(q2 + 1);
            m.description = "line " + std::to_string(li + 1) + " name := " + v;
            break;
        }
        default: {  // an override of any key
            const std::string key = keys[pick(keys.size())];
            const std::string v = kEdgeValues[pick(kEdgeValues.size())];
            m.sets.push_back(key + "=" + v);
            m.description = "--set " + key + "=" + v;
            break;
        }
    }
    m.text = join(lines);
    return m;
}

/// A NaN written by nlohmann::json is a null: none may appear among the final state's numbers.
bool has_null(const nlohmann::json& j) {
    if (j.is_null()) return true;
    if (j.is_object() || j.is_array())
        for (const auto& v : j) if (has_null(v)) return true;
    return false;
}

struct Base {
    std::string file;                 ///< relative to the source tree
    int mutants;
    std::vector<std::string> extra;   ///< arguments that keep each mutant cheap
};

void run_mutants(const Base& b, std::uint64_t seed) {
    const fs::path src = fs::path(TABOR_SOURCE_DIR) / b.file;
    const std::string base = tabor::test::read_text(src);
    ASSERT_FALSE(base.empty()) << src;
    std::vector<std::string> keys;
    leaf_paths(toml::parse(base), "", keys);
    ASSERT_FALSE(keys.empty());
    const fs::path dir = tabor::test::fresh_dir("mutation_" + src.stem().string());
    std::mt19937_64 rng(seed);
    int counts[4] = {0, 0, 0, 0};
    for (int k = 0; k < b.mutants; ++k) {
        const Mutant m = mutate(base, keys, rng);
        const fs::path in = dir / ("mutant_" + src.filename().string());
        std::ofstream(in, std::ios::binary) << m.text;
        const fs::path out = dir / ("m" + std::to_string(k));
        std::vector<std::string> args = {src.string().find("/fem/") != std::string::npos ? "fem" : "run", in.string(), "--quiet", "--out",
                                         out.string()};
        args.insert(args.end(), b.extra.begin(), b.extra.end());
        for (const auto& s : m.sets) { args.push_back("--set"); args.push_back(s); }
        tabor::test::TaborLimits limits;
        limits.seconds = kMutantSeconds;
        const tabor::test::CommandResult o = tabor::test::run_tabor(args, limits);
        const std::string what = b.file + " mutant " + std::to_string(k) + " (" + m.description + "): " + o.output;
        ASSERT_FALSE(o.timed_out) << "hang: " << what;
        ASSERT_EQ(o.signal, 0) << "signal " << o.signal << ": " << what;
        ASSERT_TRUE(o.exit_code >= 0 && o.exit_code <= 3) << "exit " << o.exit_code << ": " << what;
        ++counts[o.exit_code];
        if (o.exit_code == 2) {
            EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << "exit 2 but files written: " << what;
        }
        if (o.exit_code == 0 && fs::exists(out / "summary.json")) {
            std::ifstream f(out / "summary.json");
            const auto j = nlohmann::json::parse(f, nullptr, false);
            ASSERT_FALSE(j.is_discarded()) << "summary.json does not parse: " << what;
            EXPECT_FALSE(has_null(j.value("final", nlohmann::json::object()))) << "NaN in the final state: " << what;
        }
        fs::remove_all(out);
    }
    // the mutants must reach the runs, not only the parser (else the test checks little)
    std::printf("%s: %d mutants: exit 0: %d, 1: %d, 2: %d, 3: %d\n", b.file.c_str(), b.mutants, counts[0], counts[1], counts[2], counts[3]);
    EXPECT_GT(counts[0] + counts[3], b.mutants / 10) << "too few mutants ran";
    EXPECT_GT(counts[2], b.mutants / 10) << "too few mutants were refused";
}

}  // namespace

// The small scenario of the input tests (20 particles): every table of the scenario format.
TEST(Mutation, ScenarioBase) { run_mutants({"tests/fixtures/config_base.toml", 160, {"--threads", "1", "--max-steps", "30"}}, 1); }

// The demo's input, with its fill cut to 40 particles to keep each mutant cheap.
TEST(Mutation, DemoScenario) {
    run_mutants({"examples/demo/settle_pa6.toml", 100, {"--threads", "1", "--max-steps", "30", "--set", "factories.0.count=40"}}, 2);
}

// Stages with a moving lid and a scenario readout (the uniaxial quick preset), its fill cut to
// about 30 particles.
TEST(Mutation, UniaxialQuick) {
    run_mutants({"examples/uniaxial/quick.toml", 60,
                 {"--threads", "1", "--max-steps", "20", "--set", "factories.0.mass_kg=3e-9", "--set", "output.vtk=false", "--set",
                  "scenario.figures=false"}},
                3);
}
