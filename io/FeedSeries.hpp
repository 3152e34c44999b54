#pragma once
/// \file
/// \brief What series.csv says of feed and discharge: the mass balance (in all and per particle
/// material), each inlet's feed and deficit, and per outlet and per sensor the mass that passed
/// and its rate over the last output interval, per material, without and with the tracked fines
/// made upstream.
///
/// Tracked fines leave the DEM where they are made, but in the machine they travel with the
/// product. A fines cell made from original particle o is counted at an outlet when the next
/// particle descended from o leaves through it (at that time), and at a sensor when the next
/// such particle crosses it along its normal; fines whose original has no descendant out yet
/// count nowhere. Everything here is a function of the run's records up to a time, so a restart
/// gives the same rows.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/Simulation.hpp"
#include "io/CaseFile.hpp"

namespace oredem::io {

/// \brief Cumulative masses up to a time, kg: [outlet or sensor][material].
struct FeedTotals {
  double time = 0;
  std::vector<std::vector<double>> outlet, outlet_with_fines;  ///< discharged
  std::vector<std::vector<double>> sensor, sensor_with_fines;  ///< net: along the normal minus against it
};

/// \brief The totals of a run's records, kept up to a time: advance() takes the records (fines,
/// discharges, crossings) up to a later time, in time order, so that a series pays for each
/// record once. Advanced over the same records to the same times it gives the same totals, so
/// a restart that advances a new one to the last row's time continues the rows exactly.
class FeedLedger {
 public:
  explicit FeedLedger(const Simulation& sim);
  /// \brief Takes the records of \p sim with time <= \p t (t no earlier than the last call's).
  void advance(const Simulation& sim, double t);
  const FeedTotals& totals() const { return totals_; }
  /// \brief Indices in Simulation::fines() of the fines counted at an outlet so far.
  const std::vector<std::size_t>& discharged_fines() const { return discharged_fines_; }

 private:
  FeedTotals totals_;
  std::size_t fines_ = 0, out_ = 0, crossed_ = 0;  // records taken so far
  // Fines waiting for a descendant of their original to leave (outlets) or cross (each sensor).
  std::unordered_map<std::int64_t, std::vector<std::size_t>> pending_outlet_;
  std::vector<std::unordered_map<std::int64_t, double>> pending_sensor_;
  std::vector<std::size_t> discharged_fines_;
};

/// \brief The particle materials a series reports per material: those of the case's particle
/// generators and inlets' blends, ascending.
std::vector<int> feed_materials(const CaseDescription& c);

/// \brief The columns (after those of the walls).
std::vector<std::string> feed_series_columns(const Simulation& sim, const std::vector<int>& materials);

/// \brief The values of those columns now: rates over (before.time, now.time] (NaN for an empty
/// interval).
std::vector<double> feed_series_row(const Simulation& sim, const std::vector<int>& materials, const FeedTotals& before,
                                    const FeedTotals& now);

}  // namespace oredem::io
