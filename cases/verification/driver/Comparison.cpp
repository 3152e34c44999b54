// The analytical comparison of the verification cases (Comparison.hpp).
#include "cases/verification/driver/Comparison.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "breakage/BreakageModels.hpp"
#include "breakage/Population.hpp"

namespace oredem::verification {

std::pair<int, int> binomial_band(int n, double p, double alpha) {
  if (n <= 0) return {0, 0};
  if (!(p > 0)) return {0, 0};
  if (!(p < 1)) return {n, n};
  // pmf by logs, CDF by summation (n is at most a few thousand here).
  std::vector<double> cdf(n + 1);
  const double lp = std::log(p), lq = std::log1p(-p);
  double acc = 0;
  for (int x = 0; x <= n; ++x) {
    const double lpmf = std::lgamma(n + 1.0) - std::lgamma(x + 1.0) - std::lgamma(n - x + 1.0) + x * lp + (n - x) * lq;
    acc += std::exp(lpmf);
    cdf[x] = acc;
  }
  auto quantile = [&](double q) {
    for (int x = 0; x <= n; ++x)
      if (cdf[x] >= q * (1 - 1e-12)) return x;
    return n;
  };
  return {quantile(0.5 * alpha), quantile(1 - 0.5 * alpha)};
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::pass: return "pass";
    case Verdict::fail: return "fail";
    case Verdict::reported: return "reported";
  }
  return "?";
}

Verdict row_verdict(VerificationType t, const VerificationRow& row) {
  switch (t) {
    case VerificationType::single_impact:
    case VerificationType::repeated_impacts: return row.in_rigid_band() ? Verdict::pass : Verdict::fail;
    case VerificationType::drop_weight: return row.in_band() ? Verdict::pass : Verdict::fail;
    case VerificationType::drop_weight_fragmentation: {
      // Below E50 few particles break, each about once, so their progeny stays near the primary
      // breakage function, coarser than (3.23) says: those rows are reported, not barred.
      if (!(row.analytical >= 0.5) || !(row.t2_model > 5)) return Verdict::reported;
      const bool t4 = std::fabs(row.t4 - row.t4_model) <= 0.25 * row.t4_model;
      const bool t2 = std::fabs(row.t2 - row.t2_model) <= 0.25 * row.t2_model;
      return t4 && t2 ? Verdict::pass : Verdict::fail;
    }
  }
  return Verdict::fail;
}

void set_banded(double p, int n, int rows, double& value, double& low, double& high) {
  value = p;
  const auto band = binomial_band(n, p, 0.01 / rows);
  low = double(band.first) / n;
  high = double(band.second) / n;
}

bool has_rigid_reference(VerificationType t) {
  return t == VerificationType::single_impact || t == VerificationType::repeated_impacts;
}

double fresh_broken(const MaterialProperties& ore, double d, double e) {
  double p = 0;
  breakage::visit_breakage_model(ore, [&](const auto& model) { p = model.fresh_breakage_probability(d, e); });
  return p;
}

bool repeated_broken(const MaterialProperties& ore, double d, double ek, int n, double* cumulative) {
  bool ok = false;
  breakage::visit_breakage_model(ore, [&](const auto& model) {
    ok = breakage::repeated_impact_broken(model, d, ek, n, cumulative);
  });
  return ok;
}

bool varying_broken(const MaterialProperties& ore, double d, const double* ek, int n, double* cumulative) {
  bool ok = false;
  breakage::visit_breakage_model(ore, [&](const auto& model) {
    ok = breakage::varying_impacts_broken(model, d, ek, n, cumulative);
  });
  return ok;
}

double rigid_impact_share(const ConvexPolyhedron& body, const Quat& q, double mass, const Vec3& inertia,
                          double young_particle, double young_plate) {
  Vec3 r = rotate(q, body.vertices.front());
  for (const Vec3& v : body.vertices) {
    const Vec3 w = rotate(q, v);
    if (w.z < r.z) r = w;
  }
  const Vec3 b = rotate_inverse(q, cross(r, Vec3{0, 0, 1}));  // r x z in the body frame
  const double inv_m_eff = 1 / mass + b.x * b.x / inertia.x + b.y * b.y / inertia.y + b.z * b.z / inertia.z;
  return (1 / inv_m_eff) / mass * (young_plate / (young_particle + young_plate));
}

}  // namespace oredem::verification
