#pragma once
/// \file
/// \brief Tavares parameters of the four ores of shared/spec/MATERIALS_AND_CASES.md, for the
/// breakage tests (SI: d0 converted from mm to m; no truncation, Emax = 0).

#include "breakage/Parameters.hpp"

namespace oredem::breakage::test {

/// \brief The four ores, in the order of the reference tables: copper, granulite, limestone #1, #2.
inline constexpr int kNumOres = 4;

/// \brief The ore names, for messages.
inline const char* const kOreNames[kNumOres] = {"copper ore", "granulite", "limestone #1", "limestone #2"};

/// \brief The Tavares parameters of ore \p i (0..3).
inline TavaresParameters ore_parameters(int i) {
  struct Row {  // d0 in m: the table's mm times 1e-3, written as literals so they match the reference script's
    double e_inf, d0_m, phi, sigma, gamma, A, b;
    double ab[kNumTn][2];
  };
  static const Row rows[kNumOres] = {
      {213.5, 8.073e-3, 1.219, 0.799, 5.0, 67.7, 0.029,
       {{0.51, 11.95}, {1.07, 13.87}, {1.01, 8.09}, {1.08, 3.03}, {1.01, 0.53}, {1.03, 0.36}, {1.03, 0.30}}},
      {130.7, 1.10e-3, 1.990, 0.903, 5.4, 47.5, 0.027,
       {{0.43, 10.26}, {0.92, 10.74}, {1.31, 9.15}, {1.18, 2.97}, {0.93, 0.49}, {0.92, 0.39}, {0.90, 0.31}}},
      {7.0, 100.0e-3, 0.8, 0.801, 5.4, 53.3, 0.033,
       {{0.19, 7.78}, {0.56, 7.51}, {0.78, 5.55}, {1.12, 3.01}, {1.17, 0.54}, {1.43, 0.40}, {1.92, 0.42}}},
      {150.0, 0.79e-3, 1.3, 0.600, 5.0, 63.4, 0.033,
       {{0.08, 8.76}, {0.56, 7.48}, {1.31, 7.57}, {1.21, 3.03}, {0.98, 0.50}, {0.98, 0.31}, {0.95, 0.22}}},
  };
  const Row& r = rows[i];
  TavaresParameters p;
  p.e_inf = r.e_inf;
  p.d0 = r.d0_m;
  p.phi = r.phi;
  p.sigma = r.sigma;
  p.e_max = 0.0;
  p.gamma = r.gamma;
  p.A = r.A;
  p.b_prime = r.b;
  for (int k = 0; k < kNumTn; ++k) {
    p.alpha[k] = r.ab[k][0];
    p.beta[k] = r.ab[k][1];
  }
  return p;
}

/// \brief Relative difference |a - b| / max(|b|, floor).
inline double rel_diff(double a, double b, double floor = 1e-300) {
  const double s = b < 0 ? -b : b;
  const double d = a - b;
  return (d < 0 ? -d : d) / (s > floor ? s : floor);
}

}  // namespace oredem::breakage::test
