// Tabor — locating and running the Python renderers in reports/ (one place for the interpreter
// and the script search, used by `tabor report`, `tabor verify` and the scenario drivers).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace tabor::dem {

/// The interpreter for the renderers: $TABOR_PYTHON, else Debian's /usr/bin/python3 (where
/// python3-matplotlib/numpy are installed), else `python3` from PATH.
std::string report_python();

/// reports/NAME in the source tree, or in the installed share directory; empty if neither exists.
std::filesystem::path find_report_script(const std::string& name);

/// Run reports/NAME with `args` (shell-quoted). With a non-empty `log`, stdout and stderr go
/// there. Returns the script's exit status, 127 if the script cannot be found.
int run_report_script(const std::string& name, const std::vector<std::string>& args, const std::filesystem::path& log = {});

}  // namespace tabor::dem
