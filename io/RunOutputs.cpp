// The list of `oredem run`'s outputs (io/RunOutput.hpp): a new output is its header in
// io/outputs/ and its line here.
#include "io/RunOutput.hpp"
#include "io/outputs/DischargeOutput.hpp"
#include "io/outputs/FramesOutput.hpp"
#include "io/outputs/SeriesOutput.hpp"
#include "io/outputs/SizeDistributionOutput.hpp"

namespace oredem::io {

std::vector<std::unique_ptr<RunOutput>> make_run_outputs() {
  std::vector<std::unique_ptr<RunOutput>> outputs;
  outputs.push_back(std::make_unique<FramesOutput>());
  outputs.push_back(std::make_unique<SeriesOutput>());
  outputs.push_back(std::make_unique<SizeDistributionOutput>());
  outputs.push_back(std::make_unique<DischargeOutput>());
  return outputs;
}

}  // namespace oredem::io
