#include "tabor/verification/harness.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "tabor/core/files.hpp"
#ifdef TABOR_HAVE_FEM
#include "tabor/fem/patch3d.hpp"
#endif

namespace tabor::verification {

Check make_check(const std::string& case_name, const std::string& quantity, double value, double reference, double tolerance,
                 const std::string& source, double timestep_fraction, const std::string& note) {
    Check c;
    c.case_name = case_name;
    c.quantity = quantity;
    c.value = value;
    c.reference = reference;
    c.reference_source = source;
    c.rel_error = reference != 0.0 ? std::abs(value - reference) / std::abs(reference) : std::abs(value);
    c.tolerance = tolerance;
    c.passed = std::isfinite(c.rel_error) && c.rel_error <= tolerance;
    c.timestep_fraction = timestep_fraction;
    c.note = note;
    return c;
}

Check make_check_on_scale(const std::string& case_name, const std::string& quantity, double value, double reference, double scale,
                          double tolerance, const std::string& source, double timestep_fraction, const std::string& note) {
    Check c = make_check(case_name, quantity, value, reference, tolerance, source, timestep_fraction, note);
    c.rel_error = std::abs(value - reference) / scale;
    c.passed = std::isfinite(c.rel_error) && c.rel_error <= tolerance;
    return c;
}

namespace {

nlohmann::json to_json(const Check& c) {
    return {{"case", c.case_name},          {"quantity", c.quantity}, {"value", c.value},         {"reference", c.reference},
            {"reference_source", c.reference_source}, {"rel_error", c.rel_error}, {"tolerance", c.tolerance}, {"passed", c.passed},
            {"timestep_fraction", c.timestep_fraction}, {"note", c.note}};
}

std::string curve_file(const Curve& c) { return fmt::format("curves/{}__{}.csv", c.case_name, c.name); }

void write_curve(const std::filesystem::path& out, const Curve& c) {
    std::string text = c.x_label;
    for (const auto& s : c.series) text += "," + s;
    text += "\n";
    for (std::size_t i = 0; i < c.x.size(); ++i) {
        text += fmt::format("{:.17g}", c.x[i]);
        for (const auto& col : c.y) text += fmt::format(",{:.17g}", i < col.size() ? col[i] : NAN);
        text += "\n";
    }
    std::filesystem::create_directories(out / "curves");
    tabor::write_text_file_atomic(out / curve_file(c), text);
}

}  // namespace

int run_verification(const VerifyOptions& opt) {
    const auto& cases = all_cases();
    std::vector<const Case*> selected;
    if (opt.cases.empty()) {
        for (const Case& c : cases)
            if (!opt.quick || c.in_quick) selected.push_back(&c);
    } else {
        for (const std::string& name : opt.cases) {
            const Case* found = nullptr;
            for (const Case& c : cases)
                if (c.name == name) found = &c;
            if (!found) {
                std::string known;
                for (const Case& c : cases) known += (known.empty() ? "" : ", ") + c.name;
                throw std::invalid_argument("unknown verification case '" + name + "' (known: " + known + ")");
            }
            selected.push_back(found);
        }
    }
#ifdef TABOR_HAVE_FEM
    // MPI initialised once for the cases that need it, finalised when this function returns: before the
    // caller starts the report renderer (no fork inside MPI) and before static destruction (deal.II's
    // vector pools must still exist when MPI_InitFinalize releases them).
    std::optional<tabor::fem::MpiSession> mpi;
    if (std::any_of(selected.begin(), selected.end(), [](const Case* c) { return c->needs_mpi; })) mpi.emplace();
#endif
    nlohmann::json checks = nlohmann::json::array(), curves = nlohmann::json::array(), cases_json = nlohmann::json::array();
    int failed = 0, total = 0;
    std::filesystem::create_directories(opt.out_dir);
    for (const Case* c : selected) {
        const auto t0 = std::chrono::steady_clock::now();
        fmt::print(stderr, "tabor verify: {} ...\n", c->name);
        const CaseResult r = c->run_in_dir ? c->run_in_dir(opt.quick, opt.out_dir) : c->run(opt.quick);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        int case_failed = 0;
        for (const Check& k : r.checks) {
            checks.push_back(to_json(k));
            ++total;
            if (!k.passed) {
                ++failed;
                ++case_failed;
                fmt::print(stderr, "  FAILED {} {}: {:.6g} vs {:.6g} ({}), rel. error {:.3g} > {:.3g}\n", k.case_name, k.quantity, k.value,
                           k.reference, k.reference_source, k.rel_error, k.tolerance);
            }
        }
        for (const Curve& cv : r.curves) {
            write_curve(opt.out_dir, cv);
            curves.push_back({{"case", cv.case_name}, {"name", cv.name}, {"file", curve_file(cv)}, {"x_label", cv.x_label},
                              {"y_label", cv.y_label}, {"series", cv.series}, {"log_x", cv.log_x}, {"log_y", cv.log_y}});
        }
        cases_json.push_back({{"name", c->name}, {"description", c->description}, {"checks", r.checks.size()}, {"failed", case_failed},
                              {"wall_time_s", wall}, {"findings", r.extra}});
        fmt::print(stderr, "tabor verify: {}: {} checks, {} failed, {:.1f} s\n", c->name, r.checks.size(), case_failed, wall);
    }
    nlohmann::json j;
    j["tabor_version"] = TABOR_VERSION;
    j["quick"] = opt.quick;
    j["checks"] = checks;
    j["curves"] = curves;
    j["cases"] = cases_json;
    j["summary"] = {{"checks", total}, {"failed", failed}, {"passed", total - failed}};
    tabor::write_text_file_atomic(opt.out_dir / "verification.json", j.dump(2) + "\n");
    fmt::print(stderr, "tabor verify: {} checks, {} passed, {} failed; {}\n", total, total - failed, failed,
               (opt.out_dir / "verification.json").string());
    return failed;
}

}  // namespace tabor::verification
