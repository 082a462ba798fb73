#include "report_scripts.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <system_error>

namespace tabor::cli {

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

std::filesystem::path reports_dir() {
    namespace fs = std::filesystem;
    if (const char* d = std::getenv("TABOR_REPORTS_DIR")) return d;
    // <prefix>/bin/tabor next to <prefix>/share/tabor/reports; the build tree has the same shape
    // (build/cli/tabor and build/share/tabor/reports, copied there by the build)
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    return exe.parent_path().parent_path() / "share" / "tabor" / "reports";
}

std::filesystem::path find_report_script(const std::string& name) {
    const std::filesystem::path dir = reports_dir();
    if (dir.empty() || !std::filesystem::exists(dir / name)) return {};
    return dir / name;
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

}  // namespace tabor::cli
