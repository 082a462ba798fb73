#include "tabor/dem/scenarios/driver.hpp"

#include <stdexcept>

#include "tabor/dem/config.hpp"
#include "tabor/dem/scenario.hpp"

namespace tabor::dem {

std::size_t RunData::column(const std::string& name) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
        if (columns[k] == name) return k;
    throw std::out_of_range("timeseries has no column '" + name + "'");
}

// registered drivers (dem/scenarios/*_driver.cpp); each reads and finishes its own table
std::unique_ptr<ScenarioDriver> make_heap_driver(const TableReader& t, const Scenario& sc);
std::unique_ptr<ScenarioDriver> make_uniaxial_driver(const TableReader& t, const Scenario& sc);
std::unique_ptr<ScenarioDriver> make_spreading_driver(const TableReader& t, const Scenario& sc);

namespace {
class GenericDriver final : public ScenarioDriver {
public:
    std::string kind() const override { return "generic"; }
    nlohmann::json readout(const RunData&) const override { return nlohmann::json::object(); }
};
}  // namespace

std::unique_ptr<ScenarioDriver> make_scenario_driver(const TableReader& t, const Scenario& sc) {
    const std::string kind = t.choice("kind", {"generic", "heap", "uniaxial", "spreading"}, std::string("generic"));
    if (kind == "heap") return make_heap_driver(t, sc);
    if (kind == "uniaxial") return make_uniaxial_driver(t, sc);
    if (kind == "spreading") return make_spreading_driver(t, sc);
    t.finish();
    return std::make_unique<GenericDriver>();
}

}  // namespace tabor::dem
