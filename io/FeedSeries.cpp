#include "io/FeedSeries.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>

namespace oredem::io {

namespace {

constexpr double kTonnesPerHour = 3.6;  // kg/s -> t/h

}  // namespace

FeedLedger::FeedLedger(const Simulation& sim) {
  const std::size_t nm = sim.materials().materials.size();
  const std::size_t no = sim.outlet_names().size(), ns = sim.sensor_names().size();
  totals_.time = -std::numeric_limits<double>::infinity();
  totals_.outlet.assign(no, std::vector<double>(nm, 0.0));
  totals_.outlet_with_fines = totals_.outlet;
  totals_.sensor.assign(ns, std::vector<double>(nm, 0.0));
  totals_.sensor_with_fines = totals_.sensor;
  pending_sensor_.resize(ns);
}

void FeedLedger::advance(const Simulation& sim, double t) {
  FeedTotals& f = totals_;
  const auto& fines = sim.fines();
  const auto& out = sim.discharges();
  const auto& cross = sim.crossings();
  // Records in time order; at one time, fines first (the breakage stage runs before the sinks).
  for (;;) {
    const double tf = fines_ < fines.size() ? fines[fines_].time : std::numeric_limits<double>::infinity();
    const double td = out_ < out.size() ? out[out_].time : std::numeric_limits<double>::infinity();
    const double tc = crossed_ < cross.size() ? cross[crossed_].time : std::numeric_limits<double>::infinity();
    const double next = std::min({tf, td, tc});
    if (!(next <= t)) break;
    if (tf == next) {
      const FinesRecord& r = fines[fines_];
      pending_outlet_[r.origin].push_back(fines_);
      for (auto& p : pending_sensor_) p[r.origin] += r.mass;
      ++fines_;
    } else if (td == next) {
      const DischargeRecord& r = out[out_++];
      if (r.outlet < 0) continue;
      f.outlet[r.outlet][r.material] += r.mass;
      f.outlet_with_fines[r.outlet][r.material] += r.mass;
      const auto it = pending_outlet_.find(r.origin);
      if (it != pending_outlet_.end()) {
        for (const std::size_t q : it->second) {
          f.outlet_with_fines[r.outlet][r.material] += fines[q].mass;
          discharged_fines_.push_back(q);
        }
        pending_outlet_.erase(it);
      }
    } else {
      const CrossingRecord& c = cross[crossed_++];
      f.sensor[c.sensor][c.material] += c.direction * c.mass;
      f.sensor_with_fines[c.sensor][c.material] += c.direction * c.mass;
      if (c.direction > 0) {
        auto& p = pending_sensor_[c.sensor];
        const auto it = p.find(c.origin);
        if (it != p.end()) {
          f.sensor_with_fines[c.sensor][c.material] += it->second;
          p.erase(it);
        }
      }
    }
  }
  f.time = t;
}

std::vector<int> feed_materials(const CaseDescription& c) {
  std::set<int> m;
  for (const CaseLattice& g : c.particles) m.insert(g.material);
  for (const CaseInlet& in : c.inlets)
    for (const CaseBlendEntry& b : in.blend) m.insert(b.material);
  return {m.begin(), m.end()};
}

std::vector<std::string> feed_series_columns(const Simulation& sim, const std::vector<int>& materials) {
  std::vector<std::string> c;
  const char* parts[] = {"initial", "fed", "in_dem", "fines", "discharged", "lost"};
  for (const char* p : parts) c.push_back(std::string("mass_") + p + "_kg");
  c.push_back("mass_balance_residual");
  c.push_back("lost_particles");
  const auto& names = sim.materials().materials;
  for (int m : materials) {
    for (const char* p : parts) c.push_back(names[m].name + "_mass_" + p + "_kg");
    c.push_back(names[m].name + "_mass_balance_residual");
  }
  for (int k = 0; k < sim.num_inlets(); ++k) {
    const std::string n = "inlet_" + sim.inlet(k).name + "_";
    c.push_back(n + "fed_kg");
    c.push_back(n + "fed_particles");
    c.push_back(n + (sim.inlet(k).schedule.by_count ? "deficit_particles" : "deficit_kg"));
  }
  auto flows = [&](const std::string& n, const char* mass) {
    c.push_back(n + "rate_t_per_h");
    c.push_back(n + "with_fines_rate_t_per_h");
    for (int m : materials) {
      c.push_back(n + names[m].name + "_" + mass);
      c.push_back(n + names[m].name + "_rate_t_per_h");
      c.push_back(n + names[m].name + "_with_fines_rate_t_per_h");
    }
  };
  for (const std::string& o : sim.outlet_names()) flows("outlet_" + o + "_", "kg");
  for (const std::string& s : sim.sensor_names()) flows("sensor_" + s + "_", "net_kg");
  return c;
}

std::vector<double> feed_series_row(const Simulation& sim, const std::vector<int>& materials, const FeedTotals& before,
                                    const FeedTotals& now) {
  const MassBalance b = sim.mass_balance();
  std::vector<double> r;
  const std::vector<double>* parts[] = {&b.initial, &b.fed, &b.in_dem, &b.fines, &b.discharged, &b.lost};
  for (const auto* p : parts) r.push_back(b.total(*p));
  r.push_back(b.residual());
  r.push_back(static_cast<double>(sim.lost_count()));
  for (int m : materials) {
    for (const auto* p : parts) r.push_back((*p)[m]);
    r.push_back(b.residual(m));
  }
  for (int k = 0; k < sim.num_inlets(); ++k) {
    r.push_back(sim.inlet_progress(k).fed_mass);
    r.push_back(static_cast<double>(sim.inlet_progress(k).fed_count));
    r.push_back(std::max(0.0, sim.inlet_deficit(k)));
  }
  const double dt = now.time - before.time;
  auto rate = [dt](double kg) { return dt > 0 ? kTonnesPerHour * kg / dt : std::numeric_limits<double>::quiet_NaN(); };
  auto flows = [&](const std::vector<double>& a0, const std::vector<double>& a1, const std::vector<double>& f0,
                   const std::vector<double>& f1) {
    double sum = 0, sum_f = 0;
    for (int m : materials) {
      sum += a1[m] - a0[m];
      sum_f += f1[m] - f0[m];
    }
    r.push_back(rate(sum));
    r.push_back(rate(sum_f));
    for (int m : materials) {
      r.push_back(a1[m]);
      r.push_back(rate(a1[m] - a0[m]));
      r.push_back(rate(f1[m] - f0[m]));
    }
  };
  for (std::size_t o = 0; o < now.outlet.size(); ++o)
    flows(before.outlet[o], now.outlet[o], before.outlet_with_fines[o], now.outlet_with_fines[o]);
  for (std::size_t s = 0; s < now.sensor.size(); ++s)
    flows(before.sensor[s], now.sensor[s], before.sensor_with_fines[s], now.sensor_with_fines[s]);
  return r;
}

}  // namespace oredem::io
