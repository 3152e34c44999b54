#pragma once
/// \file
/// \brief Output `discharge`: what left the run. discharge.csv has one row per particle that an
/// outlet removed or that was lost; crossings.csv one row per sensor crossing (both appended at
/// every output frame); at the end, product_size_distribution.csv (+ _mass.csv, .png) is the
/// size distribution of the product: every particle the outlets removed and the tracked fines
/// counted with them (io/FeedSeries.hpp), per material and, per material, unbroken feed against
/// broken (fragments and fines), in the format of size_distribution.csv. Written only for a case
/// with outlets, sensors or inlets, or once something was lost.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "io/FeedSeries.hpp"
#include "io/RunOutput.hpp"
#include "io/SizeDistribution.hpp"

namespace oredem::io {

class DischargeOutput final : public RunOutput {
 public:
  std::string name() const override { return "discharge"; }
  void open(const Simulation& sim, const RunOutputContext& context, const std::vector<long long>*) override {
    context_.emplace(context);
    // The files are written whole from the run's records (a restart has them all): what a run
    // stopped after its checkpoint had appended is written again, once.
    wanted_ = !sim.outlet_names().empty() || !sim.sensor_names().empty() || sim.num_inlets() > 0;
    written_ = crossed_ = 0;
    if (wanted_) start();
  }
  void frame(const Simulation& sim) override {
    if (!wanted_ && sim.discharges().empty()) return;
    if (!wanted_) {
      wanted_ = true;
      start();
    }
    append(sim);
  }
  void finish(const Simulation& sim) override {
    frame(sim);
    if (!wanted_) return;
    FeedLedger ledger(sim);
    ledger.advance(sim, sim.time());
    const std::vector<std::size_t>& fines = ledger.discharged_fines();
    std::vector<SizeRecord> records;
    for (const DischargeRecord& r : sim.discharges())
      if (r.outlet >= 0) records.push_back({r.mass, r.size, r.material, r.generation == 0 ? 0 : 1});
    for (const std::size_t k : fines) {
      const FinesRecord& f = sim.fines()[k];
      records.push_back({f.mass, f.size, f.material, 1});
    }
    if (records.empty()) return;
    std::vector<std::string> materials;
    for (const auto& m : sim.materials().materials) materials.push_back(m.name);
    const SizeDistribution psd = size_distribution(records, materials, {"unbroken", "broken"});
    const std::filesystem::path folder(context_->dir);
    const std::string csv = (folder / "product_size_distribution.csv").string();
    write_size_distribution_csv(csv, psd);
    plot_size_distribution(csv, (folder / "product_size_distribution.png").string(),
                           "- product of " + context_->case_description.name, "", context_->quiet);
  }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  using File = std::unique_ptr<std::FILE, FileCloser>;

  File create(const std::string& file, const char* header) const {
    const std::string path = (std::filesystem::path(context_->dir) / file).string();
    File f(std::fopen(path.c_str(), "w"));
    if (!f) throw std::runtime_error("cannot write " + path);
    std::fputs(header, f.get());
    return f;
  }
  void start() {
    discharge_ = create("discharge.csv",
                        "time_s,exit,material,mass_kg,sieve_size_mm,id,origin,generation,x_m,y_m,z_m,vx_m_per_s,"
                        "vy_m_per_s,vz_m_per_s\n");
    crossings_ = create("crossings.csv", "time_s,sensor,direction,material,mass_kg,sieve_size_mm,id,origin,generation\n");
  }
  void append(const Simulation& sim) {
    const auto& materials = sim.materials().materials;
    const auto& d = sim.discharges();
    for (; written_ < d.size(); ++written_) {
      const DischargeRecord& r = d[written_];
      std::fprintf(discharge_.get(), "%.12g,%s,%s,%.12g,%.12g,%lld,%lld,%d,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", r.time,
                   r.outlet < 0 ? "lost" : sim.outlet_names()[r.outlet].c_str(), materials[r.material].name.c_str(),
                   r.mass, 1e3 * r.size, static_cast<long long>(r.id), static_cast<long long>(r.origin), r.generation,
                   r.position.x, r.position.y, r.position.z, r.velocity.x, r.velocity.y, r.velocity.z);
    }
    const auto& c = sim.crossings();
    for (; crossed_ < c.size(); ++crossed_) {
      const CrossingRecord& r = c[crossed_];
      std::fprintf(crossings_.get(), "%.12g,%s,%d,%s,%.12g,%.12g,%lld,%lld,%d\n", r.time,
                   sim.sensor_names()[r.sensor].c_str(), r.direction, materials[r.material].name.c_str(), r.mass,
                   1e3 * r.size, static_cast<long long>(r.id), static_cast<long long>(r.origin), r.generation);
    }
    std::fflush(discharge_.get());
    std::fflush(crossings_.get());
  }

  std::optional<RunOutputContext> context_;
  bool wanted_ = false;
  File discharge_, crossings_;
  std::size_t written_ = 0, crossed_ = 0;
};

}  // namespace oredem::io
