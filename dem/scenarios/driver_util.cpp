#include "driver_util.hpp"

#include "tabor/dem/report_scripts.hpp"
#include "tabor/dem/vtk_output.hpp"

namespace tabor::dem::scenarios::detail {

void write_json(const std::filesystem::path& path, const nlohmann::json& j) { write_text_file_atomic(path, j.dump(1) + "\n"); }

nlohmann::json render_figure(const std::string& kind, const std::filesystem::path& out_dir, const std::string& png_name) {
    namespace fs = std::filesystem;
    if (find_report_script("scenario_figures.py").empty()) return {{"error", "reports/scenario_figures.py not found"}};
    std::error_code ec;
    fs::remove(out_dir / png_name, ec);
    const int rc = run_report_script("scenario_figures.py", {kind, out_dir.string()}, out_dir / "figures.log");
    if (rc != 0 || !fs::exists(out_dir / png_name))
        return {{"error", "scenario_figures.py failed (exit " + std::to_string(rc) + "), see figures.log"}};
    return {{"file", png_name}};
}

}  // namespace tabor::dem::scenarios::detail
