// Tabor scenarios — helpers shared by the scenario drivers (internal to scenarios/src/).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tabor/core/config.hpp"
#include "tabor/dem/scenario.hpp"

namespace tabor::scenarios::detail {

/// Write `j` as indented JSON to `path` (atomically: temporary file, then rename).
void write_json(const std::filesystem::path& path, const nlohmann::json& j);

/// The index of the geometry named by the driver table's `key` (default `fallback`); refused with
/// the table's file, line and key when no geometry has that name.
int geometry_index(const TableReader& t, const dem::Scenario& sc, const std::string& key, const std::string& fallback);

/// The index of the stage named by `key` (default `fallback`); refused as geometry_index.
int stage_index(const TableReader& t, const dem::Scenario& sc, const std::string& key, const std::string& fallback);

}  // namespace tabor::scenarios::detail
