// Tabor scenarios — helpers shared by the scenario drivers (internal to scenarios/src/).
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace tabor::scenarios::detail {

/// Write `j` as indented JSON to `path` (atomically: temporary file, then rename).
void write_json(const std::filesystem::path& path, const nlohmann::json& j);

}  // namespace tabor::scenarios::detail
