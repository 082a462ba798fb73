#include "tabor/dem/report_scripts.hpp"

#include <sys/wait.h>

#include <cstdlib>

#ifndef TABOR_SOURCE_DIR
#define TABOR_SOURCE_DIR "."
#endif

namespace tabor::dem {

namespace {
/// Single-quoted for the shell (built with append: `+` on literals trips a GCC 12 -Wrestrict false positive).
std::string quoted(const std::string& s) {
    std::string q(1, '\'');
    for (char c : s) {
        if (c == '\'') q.append("'\\''");
        else q.push_back(c);
    }
    q.push_back('\'');
    return q;
}
}  // namespace

std::string report_python() {
    if (const char* py = std::getenv("TABOR_PYTHON")) return py;
    return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

std::filesystem::path find_report_script(const std::string& name) {
    namespace fs = std::filesystem;
    for (const fs::path& p : {fs::path(TABOR_SOURCE_DIR) / "reports" / name, fs::path("/usr/local/share/tabor/reports") / name})
        if (fs::exists(p)) return p;
    return {};
}

int run_report_script(const std::string& name, const std::vector<std::string>& args, const std::filesystem::path& log) {
    const std::filesystem::path script = find_report_script(name);
    if (script.empty()) return 127;
    std::string cmd = quoted(report_python());
    cmd.push_back(' ');
    cmd.append(quoted(script.string()));
    for (const std::string& a : args) {
        cmd.push_back(' ');
        cmd.append(quoted(a));
    }
    if (!log.empty()) {
        cmd.append(" > ");
        cmd.append(quoted(log.string()));
        cmd.append(" 2>&1");
    }
    const int rc = std::system(cmd.c_str());
    return rc == 0 ? 0 : (WIFEXITED(rc) ? WEXITSTATUS(rc) : 1);
}

}  // namespace tabor::dem
