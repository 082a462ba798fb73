// Test support: run the `tabor` program (in a forked child, or any shell command) as a user would,
// with a time and a memory limit, and see how it ended: its exit code, or the signal that ended it.
// Tests that include this header link tabor_cli (tests/CMakeLists.txt: the cli folder).
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "program.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define TABOR_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TABOR_TEST_ASAN 1
#endif
#endif

namespace tabor::test {

struct CommandResult {
    int exit_code = -1;   ///< the exit status, or -1 when a signal ended the command
    int signal = 0;       ///< the signal that ended the shell's command (128 + n convention of sh)
    bool timed_out = false;
    std::string output;   ///< stdout and stderr together
};

/// A shell word for `s`: single-quoted, with embedded quotes escaped.
inline std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

/// Runs `command` through /bin/sh with stdout and stderr captured, under `timeout -s KILL` and
/// a virtual-memory limit (`ulimit -v`, KiB; not under AddressSanitizer), so that a hang or runaway allocation ends as a
/// failure of the test instead of taking the machine.
inline CommandResult run_command(const std::string& command, int timeout_s = 120, long memory_kib = 4L << 20) {
#ifdef TABOR_TEST_ASAN
    memory_kib = 0;  // AddressSanitizer reserves terabytes of address space for its shadow memory
#endif
    const std::string limit = memory_kib > 0 ? "ulimit -v " + std::to_string(memory_kib) + "; " : std::string();
    const std::string wrapped = limit + "timeout -s KILL " + std::to_string(timeout_s) +
                                " sh -c " + shell_quote(command) + " 2>&1";
    CommandResult r;
    FILE* p = popen(wrapped.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    const int status = pclose(p);
    if (WIFEXITED(status)) {
        const int code = WEXITSTATUS(status);
        // timeout exits 137 (128 + SIGKILL) when it killed the command; sh reports 128 + n for a
        // command ended by signal n
        if (code == 137) r.timed_out = true;
        if (code > 128) r.signal = code - 128;
        else r.exit_code = code;
    } else if (WIFSIGNALED(status)) {
        r.signal = WTERMSIG(status);
    }
    return r;
}

struct TaborLimits {
    int seconds = 120;                    ///< killed (SIGKILL) after this long: a hang
    rlim_t memory_bytes = rlim_t{4} << 30; ///< address-space limit (not under AddressSanitizer)
    rlim_t file_bytes = RLIM_INFINITY;    ///< largest file it may write (RLIMIT_FSIZE: a full disk, EFBIG)
};

/// `tabor ARGS...` run as tabor::cli::tabor_main in a forked child (no new executable, so no
/// second start-up of every shared library), stdout and stderr captured, under `limits`.
inline CommandResult run_tabor(const std::vector<std::string>& args, const TaborLimits& limits = {}) {
    char log_name[] = "/tmp/tabor_test_log_XXXXXX";
    const int log_fd = ::mkstemp(log_name);
    std::vector<std::string> argv_s = {"tabor"};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        if (log_fd >= 0) {
            ::dup2(log_fd, 1);
            ::dup2(log_fd, 2);
        }
#ifndef TABOR_TEST_ASAN
        const rlimit as{limits.memory_bytes, limits.memory_bytes};
        ::setrlimit(RLIMIT_AS, &as);
#endif
        const rlimit fs{limits.file_bytes, limits.file_bytes};
        ::setrlimit(RLIMIT_FSIZE, &fs);
        std::vector<char*> argv;
        for (auto& a : argv_s) argv.push_back(a.data());
        argv.push_back(nullptr);
        const int rc = tabor::cli::tabor_main(static_cast<int>(argv_s.size()), argv.data());
        std::fflush(nullptr);
        ::_exit(rc);
    }
    CommandResult r;
    const auto t0 = std::chrono::steady_clock::now();
    int status = 0;
    while (::waitpid(pid, &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(limits.seconds)) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            r.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (!r.timed_out) {
        if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
        else if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    } else {
        r.signal = SIGKILL;
    }
    if (log_fd >= 0) ::close(log_fd);
    std::ifstream f(log_name, std::ios::binary);
    r.output.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    ::unlink(log_name);
    return r;
}

/// A fresh empty folder under the system's temporary directory.
inline std::filesystem::path fresh_dir(const std::string& name) {
    auto p = std::filesystem::temp_directory_path() / ("tabor_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

/// The `tabor` program under test.
inline std::string tabor_cli() { return shell_quote(TABOR_CLI); }

}  // namespace tabor::test
