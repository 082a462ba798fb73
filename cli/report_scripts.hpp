// tabor — locating and running the Python renderers of reports/ (one place for the interpreter
// and the script search). Only the `tabor` program starts them: `tabor report`, `tabor verify`
// and the scenario figures after `tabor run`; the libraries write data files only.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace tabor::cli {

/// The interpreter for the renderers: $TABOR_PYTHON, else Debian's /usr/bin/python3 (where
/// python3-matplotlib/numpy are installed), else `python3` from PATH.
std::string report_python();

/// The renderers' folder, found at run time: $TABOR_REPORTS_DIR, else share/tabor/reports beside
/// the program's own folder (installed: PREFIX/bin/tabor and PREFIX/share/tabor/reports; the build
/// tree copies reports/ to BUILD/share/tabor/reports beside BUILD/cli/tabor). Empty if unknown.
std::filesystem::path reports_dir();

/// reports_dir()/NAME; empty if it does not exist.
std::filesystem::path find_report_script(const std::string& name);

/// Run reports/NAME with `args` (shell-quoted). With a non-empty `log`, stdout and stderr go
/// there. Returns the script's exit status, 127 if the script cannot be found.
int run_report_script(const std::string& name, const std::vector<std::string>& args, const std::filesystem::path& log = {});

}  // namespace tabor::cli
