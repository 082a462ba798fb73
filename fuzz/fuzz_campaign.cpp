// libFuzzer target: the campaign file reader of `tabor calibrate` with `--set` overrides. Bad
// input is a ConfigError (exit code 2); anything else escaping is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "tabor/calibration/campaign.hpp"
#include "tabor/core/config.hpp"

namespace fs = std::filesystem;

/// The campaign is written to SCRATCH/calibration/ beside links to the example folders, so that
/// the preset paths of the seeds (examples/calibration/*.toml: "../uniaxial/quick.toml") resolve
/// and the fuzzer reaches the checks of the presets' key paths.
const fs::path& campaign_path() {
    static const fs::path p = [] {
        const fs::path root = tabor::fuzz::scratch_dir();
        fs::create_directories(root / "calibration");
        for (const char* d : {"heap", "uniaxial", "spreading", "demo", "fem"}) {
            std::error_code ec;
            fs::create_directory_symlink(fs::path(TABOR_SOURCE_DIR) / "examples" / d, root / d, ec);
        }
        return root / "calibration" / "campaign.toml";
    }();
    return p;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const tabor::fuzz::FileInput in = tabor::fuzz::split_input(data, size);
    const fs::path& path = campaign_path();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << in.text;
    try {
        const tabor::calibration::Campaign c = tabor::calibration::load_campaign(path.string(), in.overrides);
    } catch (const tabor::ConfigError&) {
    }
    return 0;
}
