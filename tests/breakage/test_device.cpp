// Device versions equal host versions: the same breakage functions called in a parallel_for in the
// default execution space and on the host, compared to a relative 1e-13.
#include <catch2/catch.hpp>

#include <Kokkos_Core.hpp>

#include <cmath>

#include "breakage/Population.hpp"
#include "core/Types.hpp"
#include "tests/breakage/OreParameters.hpp"

using namespace oredem::breakage;

namespace {

constexpr int kNumOutputs = 17;

struct DeviceInput {
  int ore;
  double d, e, u, r, gamma, x, s;
};

// Every function of the library evaluated for one input (host or device).
KOKKOS_INLINE_FUNCTION void evaluate_all(const TavaresParameters& p0, const AbT10Parameters& ab, const DeviceInput& in,
                                         double* out) {
  TavaresParameters p = p0;
  out[0] = median_fracture_energy(p, in.d);
  out[1] = fracture_energy_cdf(p, in.e, in.d);
  out[2] = fracture_energy_quantile(p, in.u, in.d);
  out[3] = normal_quantile(in.u);
  out[4] = inverse_erf(2.0 * in.u - 1.0);
  out[5] = solve_damage(in.r, in.gamma).damage;
  const int k = static_cast<int>(in.u * kNumTn) % kNumTn;
  out[6] = incomplete_beta(p.alpha[k], p.beta[k], in.x);
  out[7] = ufrj_t10(p, in.e, in.d);
  const ProgenyDistribution dist = make_progeny_distribution(p, in.d, 100.0 * in.x);
  out[8] = dist.cumulative_passing(in.s);
  out[9] = truncate_progeny(dist, in.d / 20.0).cumulative_passing(in.s);
  const AbT10Model abm{ab};
  out[10] = abm.t10(in.e, in.d, in.e);
  out[11] = abm.breakage_probability(in.e, in.d, in.e);
  double cum[3];
  TavaresModel tm{p};
  tm.params.gamma = in.gamma;
  out[12] = repeated_impact_broken(tm, in.d, in.e, 3, cum) ? cum[2] : -1.0;
  out[13] = counter_uniform(17, static_cast<std::uint64_t>(in.ore * 1000 + in.u * 1e6));
  out[14] = tm.state_after_event(out[2], in.d, 0.5 * out[2]);
  p.e_max = 3.0 * out[0];
  out[15] = fracture_energy_quantile(p, in.u, in.d);
  out[16] = broken_median_fracture_energy(p, in.e, in.d);
}

using InputView = Kokkos::View<DeviceInput*>;
using ParamView = Kokkos::View<TavaresParameters*>;
using OutputView = Kokkos::View<double**>;

// The device kernel as a functor (no lambda in a Catch2 test function, for nvcc).
struct EvaluateKernel {
  InputView inputs;
  ParamView params;
  AbT10Parameters ab;
  OutputView outputs;

  KOKKOS_INLINE_FUNCTION void operator()(int i) const {
    double out[kNumOutputs];
    const DeviceInput in = inputs(i);
    evaluate_all(params(in.ore), ab, in, out);
    for (int j = 0; j < kNumOutputs; ++j) outputs(i, j) = out[j];
  }
};

}  // namespace

TEST_CASE("breakage functions give the same results on the device as on the host", "[breakage][device]") {
  const int n_per_ore = 64;
  const int n = test::kNumOres * n_per_ore;
  InputView inputs("inputs", n);
  ParamView params("params", test::kNumOres);
  OutputView outputs("outputs", n, kNumOutputs);
  auto h_inputs = Kokkos::create_mirror_view(inputs);
  auto h_params = Kokkos::create_mirror_view(params);
  for (int o = 0; o < test::kNumOres; ++o) h_params(o) = test::ore_parameters(o);
  for (int o = 0; o < test::kNumOres; ++o) {
    for (int j = 0; j < n_per_ore; ++j) {
      DeviceInput in;
      in.ore = o;
      in.d = 1e-3 * std::pow(60.0, j / (n_per_ore - 1.0));  // 1 mm to 60 mm
      in.u = (j + 0.5) / n_per_ore;
      in.e = median_fracture_energy(h_params(o), in.d) * std::pow(10.0, -2.0 + 4.0 * in.u);
      in.r = 0.9999 * (j + 1.0) / n_per_ore;
      in.gamma = 2.5 + 7.5 * (j % 7) / 6.0;
      in.x = (j + 0.3) / n_per_ore;
      in.s = in.d * std::pow(1e-3, in.u);
      h_inputs(o * n_per_ore + j) = in;
    }
  }
  Kokkos::deep_copy(inputs, h_inputs);
  Kokkos::deep_copy(params, h_params);
  AbT10Parameters ab;
  ab.M = 50.0;
  ab.S = 0.0125;
  ab.d_ref = 10e-3;
  ab.e_min_ref = 4.0;
  Kokkos::parallel_for("breakage_device_vs_host", Kokkos::RangePolicy<oredem::ExecutionSpace>(0, n),
                       EvaluateKernel{inputs, params, ab, outputs});
  auto h_out = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), outputs);
  int compared = 0;
  for (int i = 0; i < n; ++i) {
    double host[kNumOutputs];
    evaluate_all(h_params(h_inputs(i).ore), ab, h_inputs(i), host);
    for (int j = 0; j < kNumOutputs; ++j) {
      INFO("input " << i << " output " << j << " host " << host[j] << " device " << h_out(i, j));
      CHECK(std::isfinite(host[j]));
      CHECK(test::rel_diff(h_out(i, j), host[j], 1e-300) <= 1e-13);
      ++compared;
    }
  }
  CHECK(compared == n * kNumOutputs);
}
