// libFuzzer target: the scenario loader of `tabor run` with `--set` overrides. The contract (README,
// exit code 2): bad input is refused with a ConfigError; anything else escaping (another
// exception, a crash, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "tabor/core/config.hpp"
#include "tabor/scenarios/drivers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const tabor::fuzz::FileInput in = tabor::fuzz::split_input(data, size);
    const auto path = tabor::fuzz::write_scratch("scenario.toml", in.text);
    try {
        auto sc = tabor::scenarios::load(path.string(), in.overrides);
    } catch (const tabor::ConfigError&) {
    }
    return 0;
}
