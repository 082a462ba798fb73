#include "driver_util.hpp"

#include <cstdlib>

#include "tabor/dem/vtk_output.hpp"

#ifndef TABOR_SOURCE_DIR
#define TABOR_SOURCE_DIR "."
#endif

namespace tabor::dem::scenarios::detail {

void write_json(const std::filesystem::path& path, const nlohmann::json& j) { write_text_file_atomic(path, j.dump(1) + "\n"); }

namespace {
std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'') q += "'\\''";
        else q.push_back(c);
    }
    return q + "'";
}
}  // namespace

nlohmann::json render_figure(const std::string& kind, const std::filesystem::path& out_dir, const std::string& png_name) {
    namespace fs = std::filesystem;
    fs::path script;
    for (const fs::path& p : {fs::path(TABOR_SOURCE_DIR) / "reports" / "scenario_figures.py",
                              fs::path("/usr/local/share/tabor/reports/scenario_figures.py")})
        if (fs::exists(p)) { script = p; break; }
    if (script.empty()) return {{"error", "reports/scenario_figures.py not found"}};
    if (!fs::exists("/usr/bin/python3")) return {{"error", "/usr/bin/python3 not found"}};
    std::error_code ec;
    fs::remove(out_dir / png_name, ec);
    const std::string cmd = "/usr/bin/python3 " + quoted(script.string()) + " " + kind + " " + quoted(out_dir.string()) + " > " +
                            quoted((out_dir / "figures.log").string()) + " 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0 || !fs::exists(out_dir / png_name))
        return {{"error", "scenario_figures.py failed (exit " + std::to_string(rc) + "), see figures.log"}};
    return {{"file", png_name}};
}

}  // namespace tabor::dem::scenarios::detail
