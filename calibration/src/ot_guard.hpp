// Tabor calibration — internal helpers around OpenTURNS' global state (not part of the public API).
#pragma once

#include <openturns/OT.hxx>
#include <openturns/TBB.hxx>

namespace tabor::calibration::detail {

/// Silences OpenTURNS' log for the lifetime of the object and restores the previous flags after;
/// and runs OpenTURNS' parallel loops on one thread: with TBB's threads the reductions in the
/// leave-one-out refits changed the last bits (1e-12 relative) from one run to the next, and a
/// resumed campaign must write the same calibration.json as an uninterrupted one.
/// (OpenTURNS 1.20 emits a LOGWARN on every KrigingAlgorithm construction — "For coherency we set
/// scale upper bounds" — and on every diagonal regularisation; neither is actionable for us.)
/// OpenTURNS' log flags are process-global: do not run OpenTURNS code that wants its warnings
/// concurrently in another thread.
class QuietOpenTurns {
public:
    QuietOpenTurns() : saved_(OT::Log::Flags()) {
        OT::Log::Show(OT::Log::NONE);
        OT::TBB::SetThreadsNumber(1);
    }
    ~QuietOpenTurns() { OT::Log::Show(saved_); }
    QuietOpenTurns(const QuietOpenTurns&) = delete;
    QuietOpenTurns& operator=(const QuietOpenTurns&) = delete;

private:
    OT::Log::Severity saved_;
};

/// Saves OpenTURNS' global random generator state, and restores it on destruction, so that seeding
/// a design does not perturb any other user of OT::RandomGenerator in the process.
class SavedRandomState {
public:
    SavedRandomState() : saved_(OT::RandomGenerator::GetState()) {}
    ~SavedRandomState() { OT::RandomGenerator::SetState(saved_); }
    SavedRandomState(const SavedRandomState&) = delete;
    SavedRandomState& operator=(const SavedRandomState&) = delete;

private:
    OT::RandomGeneratorState saved_;
};

}  // namespace tabor::calibration::detail
