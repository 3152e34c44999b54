#pragma once
/// \file
/// \brief Output `frames`: the particles and walls of each output frame for ParaView,
/// particles_NNNNNN.h5 + particles.xmf (+ particle_centres.xmf) and walls_NNNNNN.h5 + walls.xmf
/// (io/ParticleOutput.hpp). Progress: particle frames, wall frames.

#include <optional>

#include "io/ParticleOutput.hpp"
#include "io/RunOutput.hpp"

namespace oredem::io {

class FramesOutput final : public RunOutput {
 public:
  std::string name() const override { return "frames"; }
  void open(const Simulation& sim, const RunOutputContext& context, const std::vector<long long>* resume) override {
    out_.emplace(context.dir);
    wall_ids_.clear();
    const WallStore& walls = sim.walls();
    for (int w = 0; w < walls.num_walls(); ++w)
      for (int t = walls.triangle_begin(w); t < walls.triangle_begin(w + 1); ++t) wall_ids_.push_back(w);
    if (resume) {
      if (resume->size() != 2) throw std::runtime_error("the checkpoint holds no frame counts for the particle frames");
      out_->resume(static_cast<int>((*resume)[0]), static_cast<int>((*resume)[1]));
    }
  }
  void frame(const Simulation& sim) override {
    out_->write_particles(sim.time(), sim.particles(), sim.shapes());
    if (sim.walls().num_walls() > 0) out_->write_walls(sim.time(), sim.walls().triangles_to_host(), wall_ids_);
  }
  std::vector<long long> progress() const override { return {out_->num_particle_frames(), out_->num_wall_frames()}; }

 private:
  std::optional<ParticleOutput> out_;
  std::vector<int> wall_ids_;  ///< the wall of each triangle
};

}  // namespace oredem::io
