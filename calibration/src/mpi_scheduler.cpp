// Runs on MPI ranks (mpi_scheduler.hpp). Messages: rank 0 sends a request as JSON (tag kRun) or
// an empty message (tag kStop); a rank answers with the request's key once its record is in the
// cache (tag kDone).
#include "tabor/calibration/mpi_scheduler.hpp"

#include <mpi.h>

#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace tabor::calibration {

namespace {

constexpr int kRun = 1, kStop = 2, kDone = 3;

void send_text(const std::string& s, int to, int tag) { MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD); }

std::string receive_text(int from, int tag, MPI_Status& st) {
    MPI_Probe(from, tag, MPI_COMM_WORLD, &st);
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    std::string s(static_cast<std::size_t>(n), '\0');
    MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return s;
}

}  // namespace

int mpi_start(int& argc, char**& argv, int& size) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return rank;
}

void mpi_stop() { MPI_Finalize(); }

std::vector<RunRecord> execute_on_ranks(const std::vector<RunRequest>& requests, const RunCache& cache,
                                        const std::function<void(std::size_t, std::size_t, const RunRecord&)>& progress, ExecutionStats& stats) {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (size < 2) throw std::runtime_error("--scheduler mpi needs at least 2 ranks (rank 0 coordinates): mpirun -np N with N >= 2");
    std::vector<std::size_t> todo;
    std::set<std::string> seen;
    for (std::size_t k = 0; k < requests.size(); ++k) {
        if (!seen.insert(requests[k].key).second) continue;
        if (cache.has(requests[k].key)) ++stats.cached;
        else todo.push_back(k);
    }
    std::size_t next = 0, done = 0;
    int busy = 0;
    for (int rank = 1; rank < size && next < todo.size(); ++rank, ++busy) send_text(request_to_json(requests[todo[next++]]).dump(), rank, kRun);
    while (busy > 0) {
        MPI_Status st;
        const std::string key = receive_text(MPI_ANY_SOURCE, kDone, st);
        --busy;
        RunRecord rec;
        if (cache.has(key)) rec = cache.get(key);
        else {
            rec.key = key;
            rec.status = "failed";
            rec.reason = fmt::format("rank {} answered without a record", st.MPI_SOURCE);
        }
        ++stats.ran;
        stats.wall_time_s += rec.wall_time_s;
        stats.cpu_time_s += rec.cpu_time_s;
        ++done;
        if (progress) progress(done, todo.size(), rec);
        if (next < todo.size()) {
            send_text(request_to_json(requests[todo[next++]]).dump(), st.MPI_SOURCE, kRun);
            ++busy;
        }
    }
    return collect_records(requests, cache, "no record");
}

void serve_runs(const RunCache& cache, const RunFunction& run) {
    for (;;) {
        MPI_Status st;
        MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
        if (st.MPI_TAG == kStop) {
            MPI_Recv(nullptr, 0, MPI_CHAR, 0, kStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            return;
        }
        const RunRequest r = request_from_json(nlohmann::json::parse(receive_text(0, kRun, st)));
        const RunRecord rec = run_recorded(r, cache, run);
        if (rec.status != "interrupted") cache.put(r, rec);
        send_text(r.key, 0, kDone);
    }
}

void release_ranks() {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    for (int rank = 1; rank < size; ++rank) MPI_Send(nullptr, 0, MPI_CHAR, rank, kStop, MPI_COMM_WORLD);
}

}  // namespace tabor::calibration
