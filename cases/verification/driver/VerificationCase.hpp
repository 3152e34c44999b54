#pragma once
/// \file
/// \brief Verification case files (shared/spec/MATERIALS_AND_CASES.md, "Verification cases"):
/// single impacts against a steel plate, drop weight tests (probability and fragmentation) and
/// repeated impacts, each a YAML file with a top-level `verification:` section (the shipped ones
/// are cases/verification/*.yaml), read into a VerificationCase that Verification.hpp runs.
///
/// Case file (every error is `FILE:LINE: key 'a.b': message`; unknown keys are errors):
///
///     materials_file: ../materials.yaml   # or embedded materials: (+ pairs:)
///     verification:
///       type: single_impact       # single_impact | drop_weight | drop_weight_fragmentation | repeated_impacts
///       material: copper_ore      # the ore: a Tavares material, or an Ab-t10 one (below)
///       size_range: [4.75 mm, 6.3 mm]     # or size: 37.5 mm; uniform, binned in <= 64 classes
///       shape: { preset: 1, seed: 7 }     # generated shape #1..#4 of the spec (default preset 1, seed 7)
///       energies: [150, 300, 550, 1000, 2000 J/kg]  # specific impact energies (repeated_impacts: one)
///       particles_per_energy: 96  # originals per energy (repeated_impacts: the population)
///       drops: 20                 # repeated_impacts only: impacts per particle
///       seed: 42                  # sizes, orientations and (as breakage seed) fracture energies
///       min_size: 0.55 mm         # minimum global size x_min
///       plate_material: steel     # plate, anvil and drop weight (must be unbreakable)
///       gamma: 5.0                # optional: overrides the ore's damage constant
///       weight_mass_ratio: 100    # drop weight: mass of the weight / mean particle mass
///       gap: 0.05                 # start gap to the plate (or to the weight) over the particle size
///       orientation: resting      # drop weight: resting (default) | random; impacts: random only
///       weight: guided            # drop weight: guided (drop_weight's default) | free (fragmentation's)
///       replace_broken: false     # cut broken particles into fragments (fragmentation: always true)
///       loading_steps: 15         # N_load of the timestep rule
///       stations_per_run: 96      # fragmentation only: stations of one energy per simulation (default 96)
///       fragment_inheritance: none  # none (default) | damage | stored_energy: what fragments take
///                                 # from their parent (core/FragmentInheritance.hpp; a study switch,
///                                 # cases/verification/studies/BELOW_E50.md); needs replace_broken
///       output: out/verification/single_impact  # optional; default out/<case name>; --out wins
///
/// Ab-t10 ores (model: ab_t10, e.g. cases/materials_ab_t10.yaml) have the single_impact and
/// repeated_impacts types (not gamma; not the drop weight types: a station ends when its weight
/// turns back, before the particle's event ends, which is when Ab-t10 decides): their analytical curves are those of (3.39) through the same
/// breakage/BreakageModels.hpp visit: single impact the mean of 1 - exp(-S (d/d_ref) max(0, s E -
/// E_min(d))) over the particles (s = 1 for `analytical`, s = rigid_share for `analytical_rigid`),
/// repeated impacts (3.39) at E_cum = sum of max(0, s_k E - E_min) (repeated_impact_broken and
/// varying_impacts_broken for AbT10Model). The trigger decides at the end of the event (see
/// breakage/AbT10.hpp), so an Ab-t10 original counts as broken when its first event ends; its
/// `fracture_energy` in particles.csv is its initial state, E_cum = 0.

#include <cstdint>
#include <string>
#include <vector>

#include "core/FragmentInheritance.hpp"
#include "core/Material.hpp"
#include "core/ShapeGenerators.hpp"

namespace oredem::verification {

enum class VerificationType { single_impact, drop_weight, drop_weight_fragmentation, repeated_impacts };

/// \brief "single_impact", "drop_weight", ... as written in case files.
const char* type_name(VerificationType t);

/// \brief A parsed verification case (SI units).
struct VerificationCase {
  std::string file, name;  ///< the case file as given, and its stem
  VerificationType type = VerificationType::single_impact;
  MaterialLibrary materials;  ///< with the gamma override applied
  int material = 0;           ///< the ore
  int plate_material = 0;     ///< plate, anvil, weight
  double size_min = 0, size_max = 0;  ///< sieve sizes, m
  ParticleShapeParams shape;
  std::uint64_t shape_seed = 7;
  std::vector<double> energies;  ///< J/kg
  int particles_per_energy = 0;
  int drops = 1;
  std::uint64_t seed = 1;
  double min_size = 0;  ///< x_min, m
  double weight_mass_ratio = 100;
  double gap = 0.05;  ///< fraction of the particle size
  bool resting = false;  ///< drop weight: the particle lies on a stable face (else as drawn, on its lowest vertex)
  /// Drop weight: the weight does not turn (a tester's guide; `weight: guided`), else it is free
  /// to (`weight: free`). Default: guided for drop_weight, free for drop_weight_fragmentation.
  bool weight_guided = false;
  bool replace_broken = false;
  int loading_steps = 15;
  int stations_per_run = 96;  ///< fragmentation: at most this many stations (of one energy) per simulation
  FragmentInheritance fragment_inheritance = FragmentInheritance::none;  ///< what fragments take from their parent
  std::string output;  ///< output folder from the case ("" : out/<name>)
};

/// \brief Whether the YAML file at \p path has a top-level `verification:` key (syntax errors
/// are CaseErrors).
bool is_verification_case(const std::string& path);

/// \brief Reads and checks a verification case file; throws io::CaseError.
VerificationCase read_verification_case(const std::string& path);
/// \brief The same from text; relative files are looked up in \p base_dir.
VerificationCase read_verification_string(const std::string& text, const std::string& file_name,
                                          const std::string& base_dir = ".");

}  // namespace oredem::verification
