// Tabor calibration — runs on MPI ranks: `mpirun -np N tabor calibrate CAMPAIGN --scheduler mpi`.
// Rank 0 runs the campaign and hands each run to a free rank (1 … N−1); those ranks run it
// through the run API and write its record into the shared run cache. The same cache, keys and
// records as local processes, so a campaign can move between the two.
#pragma once

#include <functional>
#include <vector>

#include "tabor/calibration/runner.hpp"

namespace tabor::calibration {

/// MPI_Init (with MPI_THREAD_FUNNELED: the runs use OpenMP inside a rank). Returns this rank;
/// `size` gets the number of ranks.
int mpi_start(int& argc, char**& argv, int& size);
void mpi_stop();

/// Rank 0's executor: like execute(), with the runs on ranks 1 … N−1 (at least 2 ranks).
std::vector<RunRecord> execute_on_ranks(const std::vector<RunRequest>& requests, const RunCache& cache,
                                        const std::function<void(std::size_t, std::size_t, const RunRecord&)>& progress, ExecutionStats& stats);

/// Ranks ≥ 1: run what rank 0 sends until it says stop (after the campaign, or on an error).
void serve_runs(const RunCache& cache, const RunFunction& run);

/// Rank 0, at the end: tell every other rank to stop.
void release_ranks();

}  // namespace tabor::calibration
