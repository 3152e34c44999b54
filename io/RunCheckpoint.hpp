#pragma once
/// \file
/// \brief The checkpoint schema of `oredem run`: what checkpoint.h5 carries besides the particles
/// and shapes (io/Checkpoint.hpp), so that a restart continues bit-identically: the simulation's
/// snapshot (clock, counters, contact histories keyed by identity, wall spins and reports, the
/// breakage log, tracked fines, fresh fragments) and how far the run's output has got.

#include <map>
#include <string>
#include <vector>

#include "io/Checkpoint.hpp"
#include "engine/Simulation.hpp"

namespace oredem {

/// \brief What the run loop needs to continue besides the simulation: the output frames written
/// (frame k is at k x output_interval) and each output's own progress, by its name
/// (io/RunOutput.hpp).
struct RunProgress {
  long long frames = 0;
  std::map<std::string, std::vector<long long>> outputs;
};

/// \brief The arrays of a checkpoint of \p s, \p run and \p case_name.
CheckpointExtras run_checkpoint_extras(const SimulationSnapshot& s, const RunProgress& run, const std::string& case_name);

/// \brief The snapshot and progress (into \p run) back from the arrays of the checkpoint at
/// \p path. Arrays that older checkpoints lack (the breakage counter and log, tracked fines, fresh
/// fragments) read as empty; their frame and row counts read as the progress of the outputs
/// `frames` and `series`. Throws std::runtime_error naming \p path when an array is missing or
/// malformed.
SimulationSnapshot run_snapshot_from(const CheckpointExtras& x, RunProgress& run, const std::string& path);

}  // namespace oredem
