#include "io/RunSizeDistribution.hpp"

#include <filesystem>
#include <utility>
#include <vector>

#include <Kokkos_Core.hpp>

#include "io/SizeDistribution.hpp"

namespace oredem::io {

void write_run_size_distribution(const Simulation& sim, const CaseDescription& c, const std::string& dir, bool quiet) {
  const ParticleStore& p = sim.particles();
  const int n = p.num_slots();
  const auto host = [n](const auto& v) {
    return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(v, std::make_pair(0, n)));
  };
  std::vector<SizeRecord> records;
  if (n > 0) {
    const auto alive = host(p.alive), material = host(p.material), group = host(p.group);
    const auto mass = host(p.mass), size = host(p.size);
    for (int s = 0; s < n; ++s)
      if (alive(s)) records.push_back({mass(s), size(s), material(s), group(s)});
  }
  for (const FinesRecord& f : sim.fines()) records.push_back({f.mass, f.size, f.material, f.group});
  std::vector<std::string> material_names, group_names;
  for (const auto& m : c.materials.materials) material_names.push_back(m.name);
  for (std::size_t g = 0; g < c.particles.size(); ++g) group_names.push_back("particles" + std::to_string(g));
  for (const CaseInlet& in : c.inlets) group_names.push_back("inlet_" + in.name);
  const SizeDistribution psd = size_distribution(records, material_names, group_names);
  const std::filesystem::path folder(dir);
  const std::string csv = (folder / "size_distribution.csv").string();
  write_size_distribution_csv(csv, psd);
  plot_size_distribution(csv, (folder / "size_distribution.png").string(), "- " + c.name, "", quiet);
}

}  // namespace oredem::io
