// `oredem report`: studies that print a table rather than pass or fail (the test suite holds the
// verified parts to their bands). Today one report: cut-progeny.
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
    "                                 [--seed S] [--options RS,GAMMA,VF] [--materials FILE]\n"
    "  How the Laguerre cuts of many parents follow the truncated primary progeny they were asked\n"
    "  for (percent passing d/n, requested and measured, by volume), with cells and wall time per\n"
    "  cut. The cut's seed radii are calibrated on shape #1 of copper ore; this shows how that\n"
    "  carries over to the other shapes and ores.\n"
    "  --material NAME     a Tavares material (default: every one of the materials file)\n"
    "  --shape N           spec shape preset 1..4 (default: all four)\n"
    "  --x-min-ratio R     minimum size x_min = d / R (default: 10 and 22, the single-impact and\n"
    "                      drop weight settings)\n"
    "  --breakages N       parents per row (default 100)\n"
    "  --seed S            first parent shape seed (default 20000, apart from the calibration's)\n"
    "  --options RS,GAMMA,VF  the cut's radius_scale, radius_exponent and volume_factor\n"
    "                      (default: the calibrated values of breakage/CutParent.cpp)\n"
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
              {"material", "shape", "x-min-ratio", "breakages", "seed", "options", "materials"}, {"help"});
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
  constexpr double d = 0.01;  // the cut is scale-free in d / x_min; 10 mm parents
  std::printf("oredem report cut-progeny: %d parents per row, d = 10 mm, cut options rs %.3g gamma %.3g vf %.3g\n",
              breakages, options.radius_scale, options.radius_exponent, options.volume_factor);
  for (const int m : materials)
    for (const int shape : shapes)
      for (const double ratio : ratios) {
        const breakage::CutProgenyComparison c =
            breakage::compare_cut_progeny(library.materials[m].props.tavares, shape, d, d / ratio, breakages, seed, options);
        std::printf("%s, shape #%d, x_min = d/%g: %d cuts, %.1f fragments + %.1f fines per cut, %.2f ms per cut, "
                    "%d convex-hull fallbacks, %d invalid; worst %.1f pp\n   d/n:",
                    library.materials[m].name.c_str(), shape, ratio, c.cuts, c.fragments, c.fines, c.milliseconds,
                    c.hull_fallbacks, c.invalid, c.worst());
        for (double n : c.ratio) std::printf(" %7g", n);
        std::printf("\n   req:");
        for (double x : c.requested) std::printf(" %7.2f", x);
        std::printf("\n   got:");
        for (double x : c.measured) std::printf(" %7.2f", x);
        std::printf("\n");
        std::fflush(stdout);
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
