#pragma once
/// \file
/// \brief What `oredem run` writes, as a list of outputs. Each output is a RunOutput in its own
/// header of io/outputs/ and one line of make_run_outputs (io/RunOutputs.cpp): the run loop
/// (apps/RunCommand.cpp) opens every listed output, hands it each output frame (frame k at
/// k x output_interval, and the final state) and finishes it at the end; the checkpoint keeps
/// each one's progress under its name, so that a restart resumes it where the checkpoint was.

#include <memory>
#include <string>
#include <vector>

#include "engine/Simulation.hpp"
#include "io/CaseFile.hpp"

namespace oredem::io {

/// \brief What every output of a run is opened with.
struct RunOutputContext {
  const CaseDescription& case_description;
  std::string dir;  ///< the run's output folder (it exists)
  bool quiet = false;
};

/// \brief One output of a run (a file or a set of files in its folder).
class RunOutput {
 public:
  virtual ~RunOutput() = default;
  /// \brief Its name: letters, digits and '_' (the key of its progress in the checkpoint).
  virtual std::string name() const = 0;
  /// \brief Opens the output for the run of \p sim. \p resume is null for a fresh run; on a
  /// restart it is what progress() returned when the checkpoint was written (empty where the
  /// checkpoint has nothing for this output). Throws std::runtime_error when it cannot.
  virtual void open(const Simulation& sim, const RunOutputContext& context, const std::vector<long long>* resume) = 0;
  /// \brief At each output frame.
  virtual void frame(const Simulation&) {}
  /// \brief At the end of the run (finished, or stopped by a signal), after the last frame.
  virtual void finish(const Simulation&) {}
  /// \brief What a restart needs to resume it (frames or rows written so far).
  virtual std::vector<long long> progress() const { return {}; }
};

/// \brief Every output of `oredem run`, in the order they are written.
std::vector<std::unique_ptr<RunOutput>> make_run_outputs();

}  // namespace oredem::io
