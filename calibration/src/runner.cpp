// Campaign runs: cache, keys, local parallel processes (runner.hpp).
#include "tabor/calibration/runner.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>

#include "tabor/core/binary_io.hpp"
#include "tabor/core/files.hpp"
#include "tabor/scenarios/drivers.hpp"
#include "tabor/scenarios/run.hpp"

namespace tabor::calibration {

nlohmann::json RunRecord::to_json(const RunRequest& r) const {
    return {{"key", key},
            {"status", status},
            {"reason", reason},
            {"readout", readout},
            {"wall_time_s", wall_time_s},
            {"cpu_time_s", cpu_time_s},
            {"preset", r.preset},
            {"file", r.file.string()},
            {"overrides", r.overrides},
            {"parameters", r.parameters},
            {"seed", r.seed},
            {"tabor_version", TABOR_VERSION}};
}

RunRecord RunRecord::from_json(const nlohmann::json& j) {
    RunRecord r;
    r.key = j.at("key").get<std::string>();
    r.status = j.at("status").get<std::string>();
    r.reason = j.value("reason", "");
    r.readout = j.value("readout", nlohmann::json::object());
    r.wall_time_s = j.value("wall_time_s", 0.0);
    r.cpu_time_s = j.value("cpu_time_s", 0.0);
    return r;
}

nlohmann::json request_to_json(const RunRequest& r) {
    return {{"preset", r.preset}, {"file", r.file.string()}, {"overrides", r.overrides}, {"parameters", r.parameters},
            {"seed", r.seed},     {"threads", r.threads},    {"key", r.key}};
}

RunRequest request_from_json(const nlohmann::json& j) {
    RunRequest r;
    r.preset = j.at("preset").get<std::string>();
    r.file = j.at("file").get<std::string>();
    r.overrides = j.at("overrides").get<std::vector<std::string>>();
    r.parameters = j.at("parameters").get<std::map<std::string, double>>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.threads = j.at("threads").get<int>();
    r.key = j.at("key").get<std::string>();
    return r;
}

std::string resolve_key(const RunRequest& r) {
    const std::unique_ptr<dem::Scenario> sc = scenarios::load(r.file.string(), r.overrides);
    const std::string text = sc->effective_config + "\ntabor " + TABOR_VERSION + "\n";
    return fmt::format("{:016x}", fnv1a64(std::as_bytes(std::span(text.data(), text.size()))));
}

RunRecord run_scenario_request(const RunRequest& r, const std::filesystem::path& work_dir) {
    RunRecord rec;
    rec.key = r.key;
    dem::RunOptions opt;
    opt.out_dir = work_dir;
    opt.threads = r.threads;
    opt.quiet = true;
    opt.progress = false;
    const scenarios::RunOutcome o = scenarios::run(r.file.string(), r.overrides, opt);
    if (o.result.status == dem::RunStatus::interrupted || o.result.status == dem::RunStatus::step_limit) {
        rec.status = "interrupted";  // stopped from outside: not a property of the input, never cached
        rec.reason = o.result.message;
    } else if (o.finished()) {
        rec.status = "finished";
        rec.readout = o.result.readout;
        const nlohmann::json& s = o.result.summary;
        for (const char* k : {"time_step_fraction_of_rayleigh", "steps", "simulated_time_s", "readout_error"})
            if (s.contains(k)) rec.readout["run_" + std::string(k)] = s[k];
    } else {
        rec.status = "failed";
        rec.reason = o.result.message;
    }
    std::error_code ec;
    std::filesystem::remove_all(work_dir, ec);
    return rec;
}

RunCache::RunCache(std::filesystem::path dir) : dir_(std::move(dir)) { std::filesystem::create_directories(dir_); }

bool RunCache::has(const std::string& key) const { return std::filesystem::exists(dir_ / (key + ".json")); }

RunRecord RunCache::get(const std::string& key) const {
    std::ifstream in(dir_ / (key + ".json"));
    return RunRecord::from_json(nlohmann::json::parse(in));
}

void RunCache::put(const RunRequest& r, const RunRecord& rec) const {
    write_text_file_atomic(dir_ / (rec.key + ".json"), rec.to_json(r).dump(1) + "\n");
}

std::filesystem::path RunCache::work_dir(const std::string& key) const { return dir_ / "work" / key; }

void RunCache::clean_work() const {
    std::error_code ec;
    std::filesystem::remove_all(dir_ / "work", ec);
}

RunRecord run_recorded(const RunRequest& r, const RunCache& cache, const RunFunction& run) {
    const auto cpu = [] {
        rusage u{};
        getrusage(RUSAGE_SELF, &u);
        return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
    };
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu();
    RunRecord rec;
    try {
        rec = run(r, cache.work_dir(r.key));
    } catch (const std::exception& e) {
        rec.status = "failed";
        rec.reason = e.what();
    }
    rec.key = r.key;
    rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rec.cpu_time_s = cpu() - c0;
    return rec;
}

std::vector<RunRecord> collect_records(const std::vector<RunRequest>& requests, const RunCache& cache, const std::string& missing_reason) {
    std::vector<RunRecord> out;
    out.reserve(requests.size());
    for (const RunRequest& r : requests) {
        if (cache.has(r.key)) {
            out.push_back(cache.get(r.key));
            continue;
        }
        RunRecord rec;
        rec.key = r.key;
        rec.status = "failed";
        rec.reason = missing_reason;
        out.push_back(rec);
    }
    return out;
}

namespace {

constexpr int kInterruptedExit = 4;  ///< a child's exit status: its run was stopped from outside

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

/// The child: run one request, write its record into the cache, exit. Its output goes to
/// CACHE/work/<key>.log (removed with the work folder).
[[noreturn]] void child_run(const RunRequest& r, const RunCache& cache, const RunFunction& run) {
    const std::filesystem::path work = cache.work_dir(r.key);
    std::error_code ec;
    std::filesystem::create_directories(work.parent_path(), ec);
    const std::string log = work.string() + ".log";
    if (std::FILE* f = std::freopen(log.c_str(), "w", stderr)) (void)f;
    if (std::FILE* f = std::freopen(log.c_str(), "a", stdout)) (void)f;
    const RunRecord rec = run_recorded(r, cache, run);
    int rc = 0;
    if (rec.status == "interrupted") {
        rc = kInterruptedExit;
    } else {
        try {
            cache.put(r, rec);
        } catch (const std::exception&) {
            rc = 3;
        }
    }
    std::filesystem::remove(log, ec);
    std::fflush(nullptr);
    _exit(rc);
}

}  // namespace

std::vector<RunRecord> execute(const std::vector<RunRequest>& requests, const RunCache& cache, int jobs, const RunFunction& run,
                               const std::function<void(std::size_t, std::size_t, const RunRecord&)>& progress, ExecutionStats& stats) {
    std::vector<std::size_t> todo;  // first request of each key not cached
    std::set<std::string> seen;
    for (std::size_t k = 0; k < requests.size(); ++k) {
        const std::string& key = requests[k].key;
        if (!seen.insert(key).second) continue;
        if (cache.has(key)) ++stats.cached;
        else todo.push_back(k);
    }
    const std::size_t total = todo.size();
    // SIGINT/SIGTERM: no new runs; the running ones (which get the signal too and stop with a
    // checkpoint) are waited for, then InterruptedError says how to resume
    g_stop.store(false);
    auto old_int = std::signal(SIGINT, on_stop_signal);
    auto old_term = std::signal(SIGTERM, on_stop_signal);
    struct Restore {
        decltype(old_int) a, b;
        ~Restore() { std::signal(SIGINT, a); std::signal(SIGTERM, b); }
    } restore{old_int, old_term};
    std::map<pid_t, std::size_t> running;
    std::size_t next = 0, done = 0;
    std::fflush(nullptr);  // a child must not flush the parent's buffered output again
    while (next < todo.size() || !running.empty()) {
        if (g_stop.load()) next = todo.size();
        while (next < todo.size() && static_cast<int>(running.size()) < std::max(1, jobs)) {
            const RunRequest& r = requests[todo[next]];
            if (g_stop.load()) break;
            const pid_t pid = fork();
            if (pid < 0) throw std::runtime_error(fmt::format("calibration: cannot start a run process: {}", std::strerror(errno)));
            if (pid == 0) {
                std::signal(SIGINT, old_int);
                std::signal(SIGTERM, old_term);
                child_run(r, cache, run);
            }
            running[pid] = todo[next++];
        }
        if (running.empty()) break;
        int status = 0;
        const pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            throw std::runtime_error(fmt::format("calibration: waiting for a run: {}", std::strerror(errno)));
        }
        auto it = running.find(pid);
        if (it == running.end()) continue;
        const RunRequest& r = requests[it->second];
        running.erase(it);
        RunRecord rec;
        if (cache.has(r.key)) {
            rec = cache.get(r.key);
        } else {
            // the process died without a record (a crash: the same input crashes again, so it is
            // recorded as what it is)
            rec.key = r.key;
            rec.status = "failed";
            rec.reason = WIFSIGNALED(status) ? fmt::format("the run process was killed by signal {}", WTERMSIG(status))
                                             : fmt::format("the run process exited with status {} without a record", WEXITSTATUS(status));
            const bool stopped = (WIFSIGNALED(status) && (WTERMSIG(status) == SIGKILL || WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGINT)) ||
                                 (WIFEXITED(status) && WEXITSTATUS(status) == kInterruptedExit);
            if (stopped) rec.status = "interrupted";
            else cache.put(r, rec);  // a run stopped from outside is not a property of its input: not cached
        }
        ++stats.ran;
        stats.wall_time_s += rec.wall_time_s;
        stats.cpu_time_s += rec.cpu_time_s;
        ++done;
        if (progress) progress(done, total, rec);
    }
    if (g_stop.load())
        throw InterruptedError(fmt::format("interrupted: {} runs of this wave are recorded in {}; run the same command again to resume",
                                           done, cache.dir().string()));
    return collect_records(requests, cache, "stopped from outside before it finished");
}

}  // namespace tabor::calibration
