#pragma once
/// \file
/// \brief Parameters of the breakage models (spec: shared/spec/BREAKAGE_MODEL.md). Plain,
/// trivially copyable structs so they can be captured by device kernels. SI units: sizes in
/// metres, specific energies in J/kg, percentages in percent (0-100).

#include <cstdint>

#include <Kokkos_Core.hpp>

namespace oredem::breakage {

/// \brief Number of t_n values besides t10 in the progeny description (n = 1.2 ... 75).
inline constexpr int kNumTn = 7;

/// \brief The size ratio n of the k-th t_n (k = 0..6 gives 1.2, 1.5, 2, 4, 25, 50, 75).
KOKKOS_INLINE_FUNCTION constexpr double tn_ratio(int k) {
  return k == 0 ? 1.2 : k == 1 ? 1.5 : k == 2 ? 2.0 : k == 3 ? 4.0 : k == 4 ? 25.0 : k == 5 ? 50.0 : 75.0;
}

/// \brief Parameters of the Tavares (UFRJ) breakage model of one material.
struct TavaresParameters {
  // Fracture-energy distribution, eqs. (3.7)-(3.9).
  double e_inf = 0;    ///< Einf, J/kg
  double d0 = 0;       ///< d0, m
  double phi = 0;      ///< size-effect exponent
  double sigma = 0;    ///< log-normal standard deviation
  double e_max = 0;    ///< upper truncation Emax, J/kg; 0 means no truncation (E* = E)
  // Damage, eqs. (3.19)-(3.20).
  double gamma = 0;    ///< damage constant
  // Progeny, eqs. (3.23)-(3.26), (3.43)-(3.44).
  double A = 0;        ///< maximum t10, percent
  double b_prime = 0;  ///< b'
  double alpha[kNumTn] = {};  ///< incomplete-beta alpha_n for n = tn_ratio(k)
  double beta[kNumTn] = {};   ///< incomplete-beta beta_n for n = tn_ratio(k)
  // Practical parameters (spec sections 3 and 9).
  double min_specific_energy = 0.1;  ///< J/kg: a stressing event starts above it and ends below it
  double min_breakage_ratio = 0.05;  ///< r_b: smallest primary fragment as a fraction of the parent size
};

/// \brief Parameters of the Ab-t10 model, eqs. (3.39)-(3.42), with its own progeny description
/// (tn of (3.26) from its t10 of (3.40)) and its own practical parameters: a material of this
/// model reads and writes only these, never its TavaresParameters.
struct AbT10Parameters {
  double M = 0;          ///< maximum t10, percent
  double S = 0;          ///< kg/J: breakage rate per cumulative specific energy at d = d_ref
  double d_ref = 0;      ///< reference size, m
  double e_min_ref = 0;  ///< threshold specific energy at d_ref, J/kg
  double alpha[kNumTn] = {};  ///< incomplete-beta alpha_n for n = tn_ratio(k), (3.26)
  double beta[kNumTn] = {};   ///< incomplete-beta beta_n for n = tn_ratio(k), (3.26)
  double min_specific_energy = 0.1;  ///< J/kg: a stressing event starts above it and ends below it
  double min_breakage_ratio = 0.05;  ///< r_b: smallest primary fragment as a fraction of the parent size
};

/// \brief What a model's device trigger may draw its random numbers from (counter-based, so the
/// draws do not depend on threads or order): the run's breakage seed and the particle's id.
struct ParticleDrawKey {
  std::uint64_t seed = 0;  ///< SimulationSettings::breakage_seed
  std::uint64_t id = 0;    ///< the particle's id (ParticleStore::id)
};

/// \brief Which breakage model a material follows. The models themselves (their trigger, damage
/// rule and progeny) and the one switch that maps a kind to its model are in
/// breakage/BreakageModels.hpp: a new model starts there.
enum class BreakageModelKind : int {
  unbreakable = 0,  ///< steel, media, drop weights
  tavares = 1,
  ab_t10 = 2,
};

}  // namespace oredem::breakage
