// steercal fit: steering- and camber-angle functions from a sweep table, to coefficient
// files, with a report of how good each fit is.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "report/fit_report.hpp"
#include "steercal/commands.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/sha256.hpp"
#include "steercal/common/version.hpp"
#include "steercal/fit/coefficient_file.hpp"
#include "steercal/quantity.hpp"

namespace steercal::cli {
namespace {

struct FitArguments {
  std::string sweep, out, report;
  fit::Form form = fit::Form::Eq20;
  fit::Target target = fit::Target::Delta;
  std::string side = "both";
  fit::Frame frame = fit::Frame::Road;
  fit::FormDegrees degrees;
  fit::Loss loss = fit::Loss::None;
  std::string loss_scale = "0.05deg";
  std::string z_range, r_range, phi_range;
  double edge_weight = 1.0;
  bool literal = false;
  std::string r0 = "1mm";
};

std::optional<fit::Range> parseSubRange(const char* option, const std::string& text, Dimension dimension) {
  if (text.empty()) return std::nullopt;
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
    throw QuantityError(std::string(option) + " '" + text + "': expected MIN:MAX");
  const fit::Range range{parseQuantity(option, text.substr(0, colon), dimension),
                         parseQuantity(option, text.substr(colon + 1), dimension)};
  if (!(range.min < range.max)) throw QuantityError(std::string(option) + " '" + text + "': MIN must be less than MAX");
  return range;
}

/// The sweep's sidecar (sweep.csv → sweep.json) gives the vehicle file and its digest; it
/// must belong to this very table (its recorded table digest and grid).
nlohmann::json readSidecar(const std::filesystem::path& csv, const std::string& table_sha256, const SweepGrid& grid) {
  std::filesystem::path sidecar = csv;
  sidecar.replace_extension(".json");
  std::ifstream in(sidecar);
  if (!in)
    throw CommandError("--sweep '" + csv.string() + "': its sidecar " + sidecar.string() +
                       " is missing; the coefficient file must record the vehicle file's SHA-256 (write both with "
                       "steercal sweep)");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
    const std::string recorded = doc.at("table_sha256").get<std::string>();
    if (recorded != table_sha256)
      throw CommandError("sidecar " + sidecar.string() + ": field 'table_sha256': got " + recorded +
                         "; expected " + table_sha256 + ", the digest of " + csv.string() +
                         " (the sidecar belongs to another table)");
    for (const auto& [key, axis] : {std::pair{"r_m", &grid.rack}, {"z_m", &grid.height}, {"phi_rad", &grid.roll}}) {
      const auto& a = doc.at("grid").at(key);
      if (a.at("count").get<int>() != axis->count || a.at("min").get<double>() != axis->min ||
          a.at("max").get<double>() != axis->max)
        throw CommandError("sidecar " + sidecar.string() + ": field 'grid." + key + "' does not match the table's grid");
    }
    doc.at("vehicle").at("file").get<std::string>();
    doc.at("vehicle").at("sha256").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw CommandError("sidecar " + sidecar.string() + ": " + e.what());
  }
  return doc;
}

std::filesystem::path outputFor(const std::filesystem::path& out, Side side, bool both) {
  if (!both) return out;
  std::filesystem::path path = out;
  path.replace_filename(out.stem().string() + "_" + std::string(sideName(side)) + out.extension().string());
  return path;
}

/// DESIGN §6: say whether δ_R(z, r, φ) = −δ_L(z, −r, −φ) (γ: γ_R = γ_L(z, −r, −φ)) holds
/// between the two fits, measured over the right wheel's samples.
void reportMirrorIdentity(const fit::SteeringFunction& left, const fit::SteeringFunction& right, fit::Target target,
                          const std::vector<fit::FitSample>& right_samples) {
  const fit::SteeringFunction mirrored = fit::mirroredAcrossCentreline(left, target);
  // The identity compares like with like only when the two fits cover mirror-image domains.
  auto same = [](const fit::Range& a, const fit::Range& b) {
    return std::abs(a.min - b.min) <= 1e-12 && std::abs(a.max - b.max) <= 1e-12;
  };
  const bool mirrored_domains = same(mirrored.z_range, right.z_range) && same(mirrored.r_range, right.r_range) &&
                                (!right.phi_range || same(*mirrored.phi_range, *right.phi_range));
  double worst = 0.0;
  std::size_t compared = 0;
  for (const fit::FitSample& s : right_samples) {
    if (!mirrored_domains) break;
    ++compared;
    worst = std::max(worst, std::abs(right.value(s.z, s.r, s.phi) - mirrored.value(s.z, s.r, s.phi)));
  }
  const char* identity = target == fit::Target::Delta ? "delta_R(z,r,phi) = -delta_L(z,-r,-phi)"
                                                      : "gamma_R(z,r,phi) = gamma_L(z,-r,-phi)";
  char line[300];
  if (compared == 0)
    std::snprintf(line, sizeof line, "mirror identity %s: cannot be checked, the two fits cover domains that are not "
                  "mirror images (a one-sided r range, or the literal correction's r >= 0)", identity);
  else
    std::snprintf(line, sizeof line, "mirror identity %s: %s (largest difference %.3g deg over %zu samples)", identity,
                  worst < 1e-9 ? "holds" : "does not hold: the geometry is not symmetric", worst * 180.0 / std::numbers::pi,
                  compared);
  std::cout << line << '\n';
}

template <typename Enum>
std::map<std::string, Enum> choices(std::initializer_list<std::pair<const char*, Enum>> list) {
  std::map<std::string, Enum> map;
  for (const auto& [name, value] : list) map[name] = value;
  return map;
}

}  // namespace

void addFitCommand(CLI::App& app) {
  auto* command = app.add_subcommand("fit", "Fit steering or camber functions (eq. 19, eq. 20, polynomial) to a sweep");
  auto args = std::make_shared<FitArguments>();
  command->add_option("--sweep", args->sweep, "Sweep table written by `steercal sweep` (its .json sidecar beside it)")->required();
  command->add_option("--form", args->form, "eq19, eq20 or poly")
      ->required()
      ->transform(CLI::CheckedTransformer(choices<fit::Form>({{"eq19", fit::Form::Eq19}, {"eq20", fit::Form::Eq20}, {"poly", fit::Form::Poly}})));
  command->add_option("--target", args->target, "delta (steer) or gamma (camber)")
      ->transform(CLI::CheckedTransformer(choices<fit::Target>({{"delta", fit::Target::Delta}, {"gamma", fit::Target::Gamma}})));
  command->add_option("--side", args->side, "left, right or both")->check(CLI::IsMember({"left", "right", "both"}));
  command->add_option("--frame", args->frame, "road (default) or chassis")
      ->transform(CLI::CheckedTransformer(choices<fit::Frame>({{"road", fit::Frame::Road}, {"chassis", fit::Frame::Chassis}})));
  command->add_option("--degree-z", args->degrees.z, "poly: degree in z")->check(CLI::Range(0, fit::kMaxDegree));
  command->add_option("--degree-r", args->degrees.r, "eq20 and poly: degree in r (eq20 default 1, the paper's)")
      ->check(CLI::Range(0, fit::kMaxDegree));
  command->add_option("--degree-phi", args->degrees.phi, "poly: degree in phi")->check(CLI::Range(0, fit::kMaxDegree));
  command->add_option("--loss", args->loss, "Robust loss: none, huber, cauchy or soft_l1")
      ->transform(CLI::CheckedTransformer(choices<fit::Loss>({{"none", fit::Loss::None}, {"huber", fit::Loss::Huber},
                                                              {"cauchy", fit::Loss::Cauchy}, {"soft_l1", fit::Loss::SoftL1}})));
  command->add_option("--loss-scale", args->loss_scale, "Residual at which the loss starts to down-weight (rad, or deg)");
  command->add_option("--z-range", args->z_range, "Fit only z in MIN:MAX (m, or mm)");
  command->add_option("--r-range", args->r_range, "Fit only r in MIN:MAX (m, or mm)");
  command->add_option("--phi-range", args->phi_range, "Fit only phi in MIN:MAX (rad, or deg)");
  command->add_option("--edge-weight", args->edge_weight, "Weight of the samples on the edge of the rack or height range")
      ->check(CLI::PositiveNumber);
  command->add_flag("--literal-correction", args->literal, "eq19: the paper's literal correction r(1 - e^(-r/r0)), r >= 0 only");
  command->add_option("--r0", args->r0, "eq19: scale r0 of the correction term (m, or mm)");
  command->add_option("--out", args->out, "Coefficient file FILE.json; with --side both, FILE_left.json and FILE_right.json")->required();
  command->add_option("--report", args->report, "Report directory (default: fit-report beside --out)");
  command->callback([args] {
    fit::FitOptions options;
    options.form = args->form;
    options.degrees = args->degrees;
    if (args->form == fit::Form::Eq19 && args->degrees.r != 1)
      throw CommandError("--degree-r: eq19 is linear in r by definition; use eq20 or poly for other degrees");
    options.loss = args->loss;
    options.loss_scale = parseQuantity("--loss-scale", args->loss_scale, Dimension::Angle);
    options.z_range = parseSubRange("--z-range", args->z_range, Dimension::Length);
    options.r_range = parseSubRange("--r-range", args->r_range, Dimension::Length);
    options.phi_range = parseSubRange("--phi-range", args->phi_range, Dimension::Angle);
    options.literal_correction = args->literal;
    options.r0 = parseQuantity("--r0", args->r0, Dimension::Length);
    options.edge_weight = args->edge_weight;
    if (!(options.r0 > 0.0)) throw CommandError("--r0 '" + args->r0 + "': expected a positive length");

    const std::string table = readFileBytes(args->sweep);
    const SweepResult sweep = parseSweepCsv(table, args->sweep);
    const nlohmann::json sidecar = readSidecar(args->sweep, sha256OfBytes(table), sweep.grid);
    const bool zero_roll_only = args->form == fit::Form::Eq19;
    const std::vector<double> rolls = sweep.grid.roll.values();
    if (zero_roll_only && std::find(rolls.begin(), rolls.end(), 0.0) == rolls.end())
      throw CommandError("eq19 is fitted at phi = 0, but the sweep '" + args->sweep + "' has no phi = 0 rows");

    const bool both = args->side == "both";
    const std::filesystem::path out = args->out;
    const std::filesystem::path report_dir =
        args->report.empty() ? (out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path()) / "fit-report"
                             : std::filesystem::path(args->report);
    if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
    std::optional<fit::SteeringFunction> left_function;
    for (Side side : kBothSides) {
      if (!both && args->side != sideName(side)) continue;
      const auto samples = fit::samplesFromSweep(sweep, side, args->target, args->frame, zero_roll_only);
      const fit::FitResult result = fit::fitSteeringFunction(samples, options);
      fit::CoefficientFile file;
      file.function = result.function;
      file.target = args->target;
      file.side = side;
      file.frame = args->frame;
      file.loss = options.loss;
      file.loss_scale = options.loss_scale;
      file.scaling = result.scaling;
      file.statistics = result.statistics;
      file.solver_iterations = result.solver.iterations;
      file.solver_termination = result.solver.message;
      file.provenance = {args->sweep, sidecar.at("vehicle").at("file").get<std::string>(),
                         sidecar.at("vehicle").at("sha256").get<std::string>(), kToolVersion, sweep.grid};
      const std::filesystem::path path = outputFor(out, side, both);
      fit::writeCoefficientFile(file, path);
      const auto page = report::writeFitReport(file, sweep, path, report_dir);
      const fit::FitStatistics& s = result.statistics;
      const double deg = 180.0 / std::numbers::pi;
      char line[400];
      std::snprintf(line, sizeof line, "%s %s %s %s: %zu coefficients, %zu samples, RMS %.5f deg, max %.5f deg at z = %.1f mm, r = %.1f mm, "
                  "phi = %.2f deg, R^2 = %.8f",
                  fit::formName(options.form), fit::targetName(args->target), std::string(sideName(side)).c_str(),
                  fit::frameName(args->frame), result.function.coefficients().size(), s.samples, s.rms * deg,
                  s.max_abs * deg, s.max_z * 1e3, s.max_r * 1e3, s.max_phi * deg, s.r_squared);
      std::cout << line << " -> " << path.string() << " (report " << page.string() << ")\n";
      if (side == Side::Left) {
        left_function = result.function;
      } else if (left_function) {
        reportMirrorIdentity(*left_function, result.function, args->target, samples);
      }
    }
  });
}

}  // namespace steercal::cli
