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

#include <string>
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

/// \brief The totals of the records of \p sim with time <= \p t; with \p discharged_fines, also the
/// indices in Simulation::fines() of the fines counted at an outlet.
FeedTotals feed_totals(const Simulation& sim, double t, std::vector<std::size_t>* discharged_fines = nullptr);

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
