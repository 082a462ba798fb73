// Tabor DEM — helpers shared by the scenario drivers (internal to dem/scenarios/).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace tabor::dem::scenarios::detail {

/// Write `j` as indented JSON to `path` (atomically: temporary file, then rename).
void write_json(const std::filesystem::path& path, const nlohmann::json& j);

/// Render the figure of a scenario with reports/scenario_figures.py (`/usr/bin/python3 SCRIPT
/// KIND OUT_DIR`, output in OUT_DIR/figures.log). The script reads only files in OUT_DIR.
/// Returns {"file": PNG name} on success or {"error": why} (a missing python, matplotlib or
/// script never fails the run).
nlohmann::json render_figure(const std::string& kind, const std::filesystem::path& out_dir, const std::string& png_name);

}  // namespace tabor::dem::scenarios::detail
