// Runs as a SLURM job array (slurm_scheduler.hpp).
#include "tabor/calibration/slurm_scheduler.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "tabor/core/binary_io.hpp"
#include "tabor/core/files.hpp"

namespace tabor::calibration {

namespace {

std::string quoted(const std::string& s) {
    std::string q(1, '\'');
    for (char c : s) {
        if (c == '\'') q.append("'\\''");
        else q.push_back(c);
    }
    q.push_back('\'');
    return q;
}

/// Run a command, return its standard output; throws with the output when it fails.
std::string capture(const std::string& cmd) {
    std::string out;
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    if (!p) throw std::runtime_error("cannot run: " + cmd);
    char buf[4096];
    while (fgets(buf, sizeof buf, p)) out += buf;
    const int status = pclose(p);
    if (status != 0) throw std::runtime_error(fmt::format("'{}' failed (status {}): {}", cmd, status, out));
    return out;
}

}  // namespace

std::vector<RunRecord> execute_on_slurm(const std::vector<RunRequest>& requests, const RunCache& cache, const std::filesystem::path& program,
                                        const std::function<void(std::size_t, std::size_t, const RunRecord&)>& progress, ExecutionStats& stats) {
    std::vector<const RunRequest*> todo;
    std::set<std::string> seen;
    for (const RunRequest& r : requests) {
        if (!seen.insert(r.key).second) continue;
        if (cache.has(r.key)) ++stats.cached;
        else todo.push_back(&r);
    }
    if (!todo.empty()) {
        // the array's requests, in a file named by their keys (a resubmitted wave reuses it)
        nlohmann::json list = nlohmann::json::array();
        std::string keys;
        int threads = 1;
        for (const RunRequest* r : todo) {
            list.push_back(request_to_json(*r));
            keys += r->key;
            threads = std::max(threads, r->threads);
        }
        const std::filesystem::path dir = cache.dir() / "slurm";
        std::filesystem::create_directories(dir);
        const std::filesystem::path file = dir / fmt::format("requests_{:016x}.json", fnv1a64(std::as_bytes(std::span(keys.data(), keys.size()))));
        write_text_file_atomic(file, list.dump(1) + "\n");
        const char* extra = std::getenv("TABOR_SBATCH_OPTIONS");
        const std::string cmd = fmt::format(
            "sbatch --parsable --job-name=tabor-calibrate --array=0-{} --cpus-per-task={} --output={} {} --wrap={}", todo.size() - 1, threads,
            quoted((dir / "%A_%a.log").string()), extra ? extra : "",
            quoted(fmt::format("{} calibrate-run {} \"$SLURM_ARRAY_TASK_ID\" --cache {}", quoted(program.string()), quoted(file.string()),
                               quoted(cache.dir().string()))));
        std::string job = capture(cmd);
        job = job.substr(0, job.find_first_of(";\n"));
        // wait: the array has left the queue; report runs as their records appear
        std::set<std::string> reported;
        for (;;) {
            for (const RunRequest* r : todo)
                if (!reported.count(r->key) && cache.has(r->key)) {
                    reported.insert(r->key);
                    if (progress) progress(reported.size(), todo.size(), cache.get(r->key));
                }
            // (a job purged from the controller is "Invalid job id": gone as well)
            std::string queued;
            try {
                queued = capture("squeue -h -j " + job + " -o %i");
            } catch (const std::runtime_error& e) {
                if (std::string(e.what()).find("Invalid job id") == std::string::npos) throw;
            }
            if (queued.find_first_not_of(" \n") == std::string::npos) break;
            std::this_thread::sleep_for(std::chrono::seconds(2));
        }
    }
    // a task that left no record (its node failed, or it was cancelled): not cached
    std::vector<RunRecord> out =
        collect_records(requests, cache, fmt::format("its SLURM array task left no record (logs in {})", (cache.dir() / "slurm").string()));
    for (const RunRequest* r : todo) {
        ++stats.ran;
        if (cache.has(r->key)) {
            const RunRecord rec = cache.get(r->key);
            stats.wall_time_s += rec.wall_time_s;
            stats.cpu_time_s += rec.cpu_time_s;
        }
    }
    return out;
}

int run_slurm_task(const std::filesystem::path& requests_file, std::size_t index, const std::filesystem::path& cache_dir, const RunFunction& run) {
    std::ifstream in(requests_file);
    const nlohmann::json list = nlohmann::json::parse(in);
    if (!list.is_array() || index >= list.size())
        throw std::invalid_argument(fmt::format("{}: no request {} (the file holds {})", requests_file.string(), index, list.size()));
    const RunRequest r = request_from_json(list[index]);
    const RunCache cache(cache_dir);
    const RunRecord rec = run_recorded(r, cache, run);
    if (rec.status == "interrupted") return 3;
    cache.put(r, rec);
    return 0;
}

}  // namespace tabor::calibration
