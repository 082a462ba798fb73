// Tabor calibration — runs as a SLURM job array: `tabor calibrate CAMPAIGN --scheduler slurm`
// submits each wave's runs with `sbatch --array`, each array task runs one of them
// (`tabor calibrate-run REQUESTS INDEX --cache DIR`) and writes its record into the shared run
// cache; the campaign waits for the array and collects. The same cache, keys and records as local
// processes and MPI ranks. The cluster is whatever sbatch reaches (SLURM_CONF, the default
// partition); extra sbatch options come from $TABOR_SBATCH_OPTIONS.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tabor/calibration/runner.hpp"

namespace tabor::calibration {

/// The executor: submit the runs not in the cache as one job array of `program` (the tabor
/// executable), wait for it, return every request's record.
std::vector<RunRecord> execute_on_slurm(const std::vector<RunRequest>& requests, const RunCache& cache, const std::filesystem::path& program,
                                        const std::function<void(std::size_t, std::size_t, const RunRecord&)>& progress, ExecutionStats& stats);

/// An array task: run request `index` of the requests file written by execute_on_slurm and put its
/// record into the cache (an interrupted run is not recorded). Returns the process's exit status.
int run_slurm_task(const std::filesystem::path& requests_file, std::size_t index, const std::filesystem::path& cache_dir,
                   const RunFunction& run);

}  // namespace tabor::calibration
