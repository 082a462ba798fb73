#include "driver_util.hpp"

#include "tabor/core/files.hpp"

namespace tabor::scenarios::detail {

void write_json(const std::filesystem::path& path, const nlohmann::json& j) { write_text_file_atomic(path, j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n"); }

int geometry_index(const TableReader& t, const dem::Scenario& sc, const std::string& key, const std::string& fallback) {
    const std::string name = t.string(key, fallback);
    for (std::size_t g = 0; g < sc.sim.geometries.size(); ++g)
        if (sc.sim.geometries[g]->name() == name) return static_cast<int>(g);
    t.fail(key, "the name of a geometry", "\"" + name + "\"");
}

int stage_index(const TableReader& t, const dem::Scenario& sc, const std::string& key, const std::string& fallback) {
    const std::string name = t.string(key, fallback);
    for (std::size_t s = 0; s < sc.stages.size(); ++s)
        if (sc.stages[s].name == name) return static_cast<int>(s);
    t.fail(key, "the name of a stage", "\"" + name + "\"");
}

}  // namespace tabor::scenarios::detail
