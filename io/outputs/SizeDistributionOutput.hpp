#pragma once
/// \file
/// \brief Output `size_distribution`: the product size distribution at the end of the run,
/// size_distribution.csv (+ _mass.csv) and its plot (io/RunSizeDistribution.hpp).

#include <optional>

#include "io/RunOutput.hpp"
#include "io/RunSizeDistribution.hpp"

namespace oredem::io {

class SizeDistributionOutput final : public RunOutput {
 public:
  std::string name() const override { return "size_distribution"; }
  void open(const Simulation&, const RunOutputContext& context, const std::vector<long long>*) override {
    context_.emplace(context);
  }
  void finish(const Simulation& sim) override {
    write_run_size_distribution(sim, context_->case_description, context_->dir, context_->quiet);
  }

 private:
  std::optional<RunOutputContext> context_;
};

}  // namespace oredem::io
