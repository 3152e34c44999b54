// `oredem model`: the analytical Tavares model of one material and size, as CSV files and plots.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apps/Cli.hpp"
#include "io/Plot.hpp"
#include "apps/Commands.hpp"
#include "breakage/FractureEnergy.hpp"
#include "breakage/Population.hpp"
#include "breakage/Progeny.hpp"
#include "breakage/TavaresModel.hpp"
#include "core/Units.hpp"
#include "io/MaterialsFile.hpp"

namespace oredem::cli {

namespace {

constexpr const char* kModelUsage =
    "usage: oredem model --material NAME --size SIZE --out DIR [--impact-energy E] [--impacts N]\n"
    "                    [--materials FILE] [--min-size X] [--no-plot]\n"
    "  --material NAME      a material of the materials file (shipped: cases/materials.yaml)\n"
    "  --size SIZE          particle (sieve) size with its unit, e.g. 5.5mm\n"
    "  --out DIR            folder for the CSV and PNG files (created)\n"
    "  --impact-energy E    specific energy of each repeated impact, e.g. 85.6J/kg\n"
    "                       (default: the energy that breaks 10% of fresh particles)\n"
    "  --impacts N          number of repeated impacts (default 20)\n"
    "  --materials FILE     your own materials file\n"
    "  --min-size X         minimum global size x_min: prints the share of the primary progeny below it\n"
    "  --no-plot            write the CSV files only\n";

void write_rows(const std::filesystem::path& path, const std::string& header, const std::vector<std::vector<double>>& rows) {
  std::ofstream out(path);
  if (!out) throw CliError("model: cannot write " + path.string());
  out << header << '\n';
  char buf[64];
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      std::snprintf(buf, sizeof buf, "%.10g", row[c]);
      out << (c ? "," : "") << buf;
    }
    out << '\n';
  }
  if (!out) throw CliError("model: error writing " + path.string());
}

}  // namespace

int model_command(int argc, char** argv) {
  Options opt("model", argc, argv, 2,
              {"material", "size", "out", "impact-energy", "impacts", "materials", "min-size"}, {"no-plot", "help"});
  if (opt.flag("help")) {
    std::fputs(kModelUsage, stdout);
    return 0;
  }
  const std::string name = opt.required("material");
  const double d = opt.quantity("size", static_cast<int>(Quantity::length));
  if (!(d > 0)) throw CliError("model: option --size: must be positive");
  const std::filesystem::path out_dir = opt.required("out");
  const int impacts = opt.positive_integer("impacts", 20);
  const std::string materials_path = opt.get("materials", io::data_dir() + "/cases/materials.yaml");

  const MaterialLibrary library = io::load_materials_file(materials_path);
  const int index = library.find(name);
  if (index < 0) {
    std::string names;
    for (const auto& m : library.materials) names += " " + m.name;
    throw CliError("model: no material '" + name + "' in " + materials_path + " (it has:" + names + ")");
  }
  const MaterialProperties& props = library.materials[index].props;
  if (props.model != breakage::BreakageModelKind::tavares)
    throw CliError("model: material '" + name + "' does not follow the Tavares model (oredem model covers the Tavares model)");
  const breakage::TavaresParameters& p = props.tavares;

  const double e_lo = breakage::fracture_energy_quantile(p, 0.001, d);
  const double e_hi = breakage::fracture_energy_quantile(p, 0.999, d);
  const double ek = opt.has("impact-energy") ? opt.quantity("impact-energy", static_cast<int>(Quantity::specific_energy))
                                             : breakage::fracture_energy_quantile(p, 0.10, d);
  if (!(ek > 0)) throw CliError("model: option --impact-energy: must be positive");
  const double x_min = opt.has("min-size") ? opt.quantity("min-size", static_cast<int>(Quantity::length)) : 0.0;
  if (x_min < 0) throw CliError("model: option --min-size: must not be negative");

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw CliError("model: cannot create " + out_dir.string() + ": " + ec.message());

  // Breakage probability and UFRJ t-values over the range where P0 goes from 0.1% to 99.9%.
  const int n_points = 101;
  std::vector<std::vector<double>> prob_rows, t_rows;
  for (int i = 0; i < n_points; ++i) {
    const double e = e_lo * std::pow(e_hi / e_lo, static_cast<double>(i) / (n_points - 1));
    prob_rows.push_back({e, breakage::fracture_energy_cdf(p, e, d)});
    const double t10 = breakage::ufrj_t10(p, e, d);
    std::vector<double> row{e};
    for (int k = 0; k < 4; ++k) row.push_back(breakage::tn_from_t10(p, k, t10));  // t1.2 .. t4
    row.push_back(t10);
    for (int k = 4; k < breakage::kNumTn; ++k) row.push_back(breakage::tn_from_t10(p, k, t10));  // t25 .. t75
    t_rows.push_back(row);
  }
  write_rows(out_dir / "breakage_probability.csv", "energy_J_per_kg,probability", prob_rows);
  write_rows(out_dir / "t_values.csv", "energy_J_per_kg,t1.2,t1.5,t2,t4,t10,t25,t50,t75", t_rows);

  // Repeated impacts at ek with damage between them.
  std::vector<double> broken(impacts);
  if (!breakage::repeated_impact_broken(breakage::TavaresModel{p}, d, ek, impacts, broken.data()))
    std::fprintf(stderr, "oredem: model: warning: the damage recursion did not converge for every impact\n");
  std::vector<std::vector<double>> rep_rows;
  for (int i = 0; i < impacts; ++i) rep_rows.push_back({static_cast<double>(i + 1), broken[i]});
  write_rows(out_dir / "repeated_impacts.csv", "impact,cumulative_broken", rep_rows);

  // Primary progeny (3.44 + 3.26), truncated at r_b d and renormalised, as breakage/CutParent
  // asks of a cut; x_min only says which part of it the DEM keeps as tracked fines.
  const double t10_primary = breakage::primary_t10(p);
  const breakage::ProgenyDistribution full = breakage::make_progeny_distribution(p, d, t10_primary);
  const double trunc = p.min_breakage_ratio * d;
  const breakage::TruncatedProgenyDistribution primary = breakage::truncate_progeny(full, trunc);
  std::vector<std::vector<double>> prog_rows;
  for (int k = 0; k < breakage::ProgenyDistribution::kNumPoints; ++k) {
    const double s = full.size[k];
    prog_rows.push_back({s * 1e3, primary.cumulative_passing(s), full.passing[k]});
  }
  write_rows(out_dir / "primary_progeny.csv", "size_mm,cumulative_passing_percent,t_series_percent", prog_rows);

  // What a user reads on the terminal: lengths in the unit of --size (x_min in that of --min-size),
  // the impact energy in that of --impact-energy when it is given.
  const int length = static_cast<int>(Quantity::length);
  const std::string size_text = opt.in_given_unit("size", d, length);
  std::printf("oredem model: %s at %s (materials: %s)\n", name.c_str(), size_text.c_str(), materials_path.c_str());
  std::printf("  median fracture energy Em50(d)   %10.4g J/kg   (3.9)\n", breakage::median_fracture_energy(p, d));
  std::printf("  P0 = 0.1%% / 50%% / 99.9%% at       %10.4g / %.4g / %.4g J/kg   (3.7)\n", e_lo,
              breakage::fracture_energy_quantile(p, 0.5, d), e_hi);
  std::printf("  primary t10 = A(1 - exp(-b'))    %10.4g %%   (3.44)\n", t10_primary);
  std::printf("  primary progeny truncated at     %13s  (r_b d, r_b = %g)\n",
              opt.in_given_unit("size", trunc, length, 4).c_str(), p.min_breakage_ratio);
  if (x_min > 0)
    std::printf("  of it below x_min = %s      %10.4g %%   (tracked fines in a DEM run)\n",
                opt.in_given_unit("min-size", x_min, length).c_str(), primary.cumulative_passing(x_min));
  const std::string ek_text = opt.has("impact-energy")
                                  ? opt.in_given_unit("impact-energy", ek, static_cast<int>(Quantity::specific_energy))
                                  : format_quantity(ek, Quantity::specific_energy, 4);
  std::printf("  repeated impacts at %s (P0 = %.4f):\n   ", ek_text.c_str(), breakage::fracture_energy_cdf(p, ek, d));
  for (int i = 0; i < impacts; ++i) std::printf(" %d:%.3f", i + 1, broken[i]);
  std::printf("\n  wrote %s/{breakage_probability,t_values,repeated_impacts,primary_progeny}.csv\n", out_dir.c_str());

  if (opt.flag("no-plot")) return 0;
  char title[160];
  std::snprintf(title, sizeof title, "- %s %s", name.c_str(), size_text.c_str());
  std::string cmd;
  if (!io::run_python_script(io::plot_script("plot_model.py"), {out_dir.string(), title}, false, &cmd)) {
    std::fprintf(stderr, "oredem: model: the CSV files are written, but plotting failed (%s); install python3-matplotlib "
                         "or pass --no-plot\n", cmd.c_str());
    return 3;
  }
  return 0;
}

}  // namespace oredem::cli
