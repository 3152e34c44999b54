// `oredem report`: studies that print a table rather than pass or fail (the test suite holds the
// verified parts to their bands). Today one report: cut-progeny.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "apps/Cli.hpp"
#include "apps/Commands.hpp"
#include "breakage/CutProgenyCheck.hpp"
#include "io/MaterialsFile.hpp"
#include "io/Plot.hpp"

namespace oredem::cli {

namespace {

constexpr const char* kReportUsage =
    "usage: oredem report cut-progeny [--material NAME] [--shape N] [--x-min-ratio R] [--breakages N]\n"
    "                                 [--seed S] [--options RS,GAMMA,VF] [--parent KIND] [--ratios N1,N2,..]\n"
    "                                 [--correction W0,..,W7|none] [--tilt T0,..] [--calibrate ITERATIONS]\n"
    "                                 [--damping X] [--materials FILE]\n"
    "  How the Laguerre cuts of many parents follow the truncated primary progeny they were asked\n"
    "  for (percent passing d/n, requested and measured by volume, with the standard error of the\n"
    "  measured value and its relative error), with cells and wall time per cut. The cut's progeny\n"
    "  correction is calibrated on shape #1 of copper ore and on fragments of it (CutParent.cpp);\n"
    "  this shows how that carries over to the other shapes and ores.\n"
    "  --material NAME     a Tavares material (default: every one of the materials file)\n"
    "  --shape N           spec shape preset 1..4 (default: all four)\n"
    "  --x-min-ratio R     minimum size x_min = d / R (default: 10 and 22, the single-impact and\n"
    "                      drop weight settings)\n"
    "  --breakages N       parents per row (default 100)\n"
    "  --seed S            first parent shape seed (default 20000, apart from the calibration's)\n"
    "  --options RS,GAMMA,VF  the cut's radius_scale, radius_exponent and volume_factor\n"
    "                      (default: the calibrated values of the parent kind, CutParent.cpp)\n"
    "  --parent KIND       original (default): cut the spec shape; fragment: cut the largest cell\n"
    "                      of a first cut of it, scaled to d, as a fragment parent (re-breakage)\n"
    "  --ratios N1,N2,..   compare at d/N1, d/N2, .. (default: the t-series points above r_b d)\n"
    "  --correction W..    the progeny correction (8 segment weights, CutParent.hpp) instead of\n"
    "                      the calibrated one of the parent kind; none: no correction\n"
    "  --tilt T0,..,T7     the within-segment tilt of the drawn sizes (CutParent.hpp) instead of\n"
    "                      the calibrated one; 0: none\n"
    "  --calibrate N       run N iterations of the correction's calibration on each row's sample\n"
    "                      (CutProgenyCheck.hpp), printing each, then the correction found\n"
    "  --damping X         exponent of the calibration's update (default 1)\n"
    "  --materials FILE    your own materials file (default cases/materials.yaml)\n";

std::vector<double> numbers(const std::string& option, const std::string& text, std::size_t count) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    char* end = nullptr;
    const double x = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0' || !(x > 0)) throw CliError("report: option --" + option + ": '" + cell + "' is not a positive number");
    v.push_back(x);
  }
  if (count && v.size() != count)
    throw CliError("report: option --" + option + ": needs " + std::to_string(count) + " numbers separated by commas");
  return v;
}

int cut_progeny_report(int argc, char** argv) {
  Options opt("report cut-progeny", argc, argv, 3,
              {"material", "shape", "x-min-ratio", "breakages", "seed", "options", "materials", "parent", "ratios",
               "correction", "calibrate", "damping", "tilt"},
              {"help"});
  if (opt.flag("help")) {
    std::fputs(kReportUsage, stdout);
    return 0;
  }
  const std::string materials_path = opt.get("materials", io::data_dir() + "/cases/materials.yaml");
  const MaterialLibrary library = io::load_materials_file(materials_path);
  std::vector<int> materials;
  if (opt.has("material")) {
    const int m = library.find(opt.required("material"));
    if (m < 0) throw CliError("report: no material '" + opt.required("material") + "' in " + materials_path);
    if (library.materials[m].props.model != breakage::BreakageModelKind::tavares)
      throw CliError("report: material '" + opt.required("material") + "' does not follow the Tavares model");
    materials.push_back(m);
  } else {
    for (std::size_t m = 0; m < library.materials.size(); ++m)
      if (library.materials[m].props.model == breakage::BreakageModelKind::tavares) materials.push_back(static_cast<int>(m));
  }
  std::vector<int> shapes = {1, 2, 3, 4};
  if (opt.has("shape")) {
    const int s = opt.positive_integer("shape", 1);
    if (s > 4) throw CliError("report: option --shape: the spec shapes are 1 to 4");
    shapes = {s};
  }
  const std::vector<double> ratios = opt.has("x-min-ratio") ? numbers("x-min-ratio", opt.required("x-min-ratio"), 0)
                                                            : std::vector<double>{10, 22};
  const int breakages = opt.positive_integer("breakages", 100);
  const std::uint64_t seed = static_cast<std::uint64_t>(opt.positive_integer("seed", 20000));
  breakage::CutOptions options;
  if (opt.has("options")) {
    const std::vector<double> v = numbers("options", opt.required("options"), 3);
    options.radius_scale = v[0];
    options.radius_exponent = v[1];
    options.volume_factor = v[2];
  }
  breakage::CutProgenySample sample;
  const std::string parent = opt.get("parent", "original");
  if (parent != "original" && parent != "fragment")
    throw CliError("report: option --parent: '" + parent + "' is neither original nor fragment");
  sample.fragment_parent = parent == "fragment";
  if (opt.has("ratios")) sample.ratios = numbers("ratios", opt.required("ratios"), 0);
  if (opt.has("correction")) {
    breakage::ProgenyCorrection w;
    w.fill(1.0);
    if (opt.required("correction") != "none") {
      const std::vector<double> v = numbers("correction", opt.required("correction"), w.size());
      std::copy(v.begin(), v.end(), w.begin());
    }
    options.correction = w;
  }
  if (opt.has("tilt")) {
    breakage::ProgenyTilt t;
    t.fill(0.0);
    std::stringstream ss(opt.required("tilt"));
    std::string cell;
    std::size_t k = 0;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || k >= t.size()) throw CliError("report: option --tilt: needs up to 8 numbers");
      t[k++] = x;
    }
    options.tilt = t;
  }
  const int calibrate = opt.has("calibrate") ? opt.positive_integer("calibrate", 1) : 0;
  const double damping = opt.has("damping") ? numbers("damping", opt.required("damping"), 1)[0] : 1.0;
  const breakage::CutCalibration& calibration = breakage::calibrated_cut(
      sample.fragment_parent ? breakage::CutParentKind::fragment : breakage::CutParentKind::original);
  const breakage::ProgenyCorrection& shown = options.correction ? *options.correction : calibration.correction;
  constexpr double d = 0.01;  // the cut is scale-free in d / x_min; 10 mm parents
  std::printf("oredem report cut-progeny: %d %s parents per row, d = 10 mm, cut options rs %.3g gamma %.3g vf %.3g, "
              "correction",
              breakages, sample.fragment_parent ? "fragment" : "original", options.radius_scale.value_or(calibration.radius_scale),
              options.radius_exponent.value_or(calibration.radius_exponent),
              options.volume_factor.value_or(calibration.volume_factor));
  for (double x : shown) std::printf(" %.4g", x);
  std::printf(", tilt");
  for (double x : options.tilt ? *options.tilt : calibration.tilt) std::printf(" %.3g", x);
  std::printf("\n");
  auto print = [](const breakage::CutProgenyComparison& c) {
    std::printf("   d/n:");
    for (double n : c.ratio) std::printf(" %7g", n);
    std::printf("\n   req:");
    for (double x : c.requested) std::printf(" %7.2f", x);
    std::printf("\n   got:");
    for (double x : c.measured) std::printf(" %7.2f", x);
    std::printf("\n    se:");
    for (double x : c.standard_error) std::printf(" %7.2f", x);
    std::printf("\n  rel%%:");
    for (std::size_t k = 0; k < c.ratio.size(); ++k)
      std::printf(" %+7.1f", c.requested[k] > 0 ? 100.0 * (c.measured[k] / c.requested[k] - 1) : 0.0);
    std::printf("\n");
    std::fflush(stdout);
  };
  for (const int m : materials)
    for (const int shape : shapes)
      for (const double ratio : ratios) {
        sample.shape_preset = shape;
        const auto& tav = library.materials[m].props.tavares;
        if (calibrate > 0) {
          std::vector<breakage::CutProgenyComparison> log;
          const breakage::ProgenyCorrection w = breakage::calibrate_progeny_correction(
              tav, sample, d, d / ratio, breakages, seed, options, calibrate, damping, &log);
          for (std::size_t i = 0; i < log.size(); ++i) {
            std::printf("%s, shape #%d, x_min = d/%g, calibration iteration %zu: %.2f ms, %.1f seeds per cut; "
                        "segment mass requested / got:",
                        library.materials[m].name.c_str(), shape, ratio, i, log[i].milliseconds, log[i].seeds);
            for (std::size_t k = 0; k < log[i].segment_requested.size(); ++k)
              if (log[i].segment_requested[k] > 0)
                std::printf(" %.3g/%.3g", log[i].segment_requested[k], log[i].segment_measured[k]);
            std::printf("\n");
            print(log[i]);
          }
          std::printf("   correction:");
          for (std::size_t k = 0; k < w.size(); ++k) std::printf("%s%.4g", k ? "," : " ", w[k]);
          std::printf("\n");
          continue;
        }
        const breakage::CutProgenyComparison c =
            breakage::compare_cut_progeny(tav, sample, d, d / ratio, breakages, seed, options);
        std::printf("%s, shape #%d, x_min = d/%g: %d cuts, %.1f seeds, %.1f fragments + %.1f fines per cut, "
                    "%.2f ms per cut, %d convex-hull fallbacks, %d invalid; worst %.1f pp, %.0f %% relative\n",
                    library.materials[m].name.c_str(), shape, ratio, c.cuts, c.seeds, c.fragments, c.fines,
                    c.milliseconds, c.hull_fallbacks, c.invalid, c.worst(), 100.0 * c.worst_relative());
        print(c);
      }
  return 0;
}

}  // namespace

int report_command(int argc, char** argv) {
  const std::string which = argc > 2 ? argv[2] : "";
  if (which == "cut-progeny") return cut_progeny_report(argc, argv);
  if (which == "--help" || which == "-h" || which.empty()) {
    std::fputs(kReportUsage, which.empty() ? stderr : stdout);
    return which.empty() ? 2 : 0;
  }
  throw CliError("report: unknown report '" + which + "' (reports: cut-progeny)");
}

}  // namespace oredem::cli
