#include "io/FeedSeries.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>

namespace oredem::io {

namespace {

constexpr double kTonnesPerHour = 3.6;  // kg/s -> t/h

}  // namespace

FeedTotals feed_totals(const Simulation& sim, double t, std::vector<std::size_t>* discharged_fines) {
  const std::size_t nm = sim.materials().materials.size();
  const std::size_t no = sim.outlet_names().size(), ns = sim.sensor_names().size();
  FeedTotals f;
  f.time = t;
  f.outlet.assign(no, std::vector<double>(nm, 0.0));
  f.outlet_with_fines = f.outlet;
  f.sensor.assign(ns, std::vector<double>(nm, 0.0));
  f.sensor_with_fines = f.sensor;
  // Fines waiting for a descendant of their original to leave (outlets) or cross (each sensor).
  std::unordered_map<std::int64_t, std::vector<std::size_t>> pending_outlet;
  std::vector<std::unordered_map<std::int64_t, double>> pending_sensor(ns);
  const auto& fines = sim.fines();
  const auto& out = sim.discharges();
  const auto& cross = sim.crossings();
  std::size_t i = 0, j = 0, k = 0;
  // Records in time order; at one time, fines first (the breakage stage runs before the sinks).
  for (;;) {
    const double tf = i < fines.size() ? fines[i].time : std::numeric_limits<double>::infinity();
    const double td = j < out.size() ? out[j].time : std::numeric_limits<double>::infinity();
    const double tc = k < cross.size() ? cross[k].time : std::numeric_limits<double>::infinity();
    const double next = std::min({tf, td, tc});
    if (!(next <= t)) break;
    if (tf == next) {
      pending_outlet[fines[i].origin].push_back(i);
      for (auto& p : pending_sensor) p[fines[i].origin] += fines[i].mass;
      ++i;
    } else if (td == next) {
      const DischargeRecord& r = out[j++];
      if (r.outlet < 0) continue;
      f.outlet[r.outlet][r.material] += r.mass;
      f.outlet_with_fines[r.outlet][r.material] += r.mass;
      const auto it = pending_outlet.find(r.origin);
      if (it != pending_outlet.end()) {
        for (const std::size_t q : it->second) {
          f.outlet_with_fines[r.outlet][r.material] += fines[q].mass;
          if (discharged_fines) discharged_fines->push_back(q);
        }
        pending_outlet.erase(it);
      }
    } else {
      const CrossingRecord& c = cross[k++];
      f.sensor[c.sensor][c.material] += c.direction * c.mass;
      f.sensor_with_fines[c.sensor][c.material] += c.direction * c.mass;
      if (c.direction > 0) {
        auto& p = pending_sensor[c.sensor];
        const auto it = p.find(c.origin);
        if (it != p.end()) {
          f.sensor_with_fines[c.sensor][c.material] += it->second;
          p.erase(it);
        }
      }
    }
  }
  return f;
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
