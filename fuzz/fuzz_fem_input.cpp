// libFuzzer target: the FEM input reader of `tabor fem` with `--set` overrides. Bad input is a
// ConfigError (exit code 2); anything else escaping is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "tabor/core/config.hpp"
#include "tabor/fem/input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const tabor::fuzz::FileInput in = tabor::fuzz::split_input(data, size);
    const auto path = tabor::fuzz::write_scratch("fem.toml", in.text);
    try {
        const tabor::fem::FemRun run = tabor::fem::load_fem_input(path.string(), in.overrides);
    } catch (const tabor::ConfigError&) {
    }
    return 0;
}
