// steercal fit: steering- and camber-angle functions from a sweep table, to coefficient
// files, with a report of how good each fit is.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <tuple>

#include "report/fit_report.hpp"
#include "steercal/commands.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/sha256.hpp"
#include "steercal/common/version.hpp"
#include "steercal/fit/coefficient_file.hpp"
#include "steercal/kinematics/sweep_sidecar.hpp"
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
  int intervals_z = fit::FitOptions{}.spline_intervals.z;
  int intervals_r = fit::FitOptions{}.spline_intervals.r;
  double smoothing = fit::FitOptions{}.smoothing;
  bool literal = false;
  std::string r0 = "1mm";
};

std::optional<fit::Range> parseSubRange(const char* option, const std::string& text,
                                        Dimension dimension) {
  if (text.empty()) return std::nullopt;
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
    throw QuantityError(std::string(option) + " '" + text + "': expected MIN:MAX");
  const fit::Range range{parseQuantity(option, text.substr(0, colon), dimension),
                         parseQuantity(option, text.substr(colon + 1), dimension)};
  if (!(range.min < range.max))
    throw QuantityError(std::string(option) + " '" + text + "': MIN must be less than MAX");
  return range;
}

std::string axisText(const SweepAxis& axis) {
  return fmt::format("{} values from {} to {}", axis.count, axis.min, axis.max);
}

std::string statusCountsText(const std::map<std::string, std::size_t>& counts) {
  std::string text;
  for (const auto& [status, count] : counts)
    text += fmt::format("{}{}: {}", text.empty() ? "" : ", ", status, count);
  return "{" + text + "}";
}

/// The sidecar must describe this very table: its digest, its grid and its rows.
void checkSidecarDescribes(const SweepSidecar& sidecar, const std::filesystem::path& path,
                           const std::filesystem::path& csv, const std::string& table_sha256,
                           const SweepResult& table) {
  const auto mismatch = [&](const std::string& field, const std::string& got,
                            const std::string& expected) {
    throw CommandError("sidecar " + path.string() + ": field '" + field + "': got " + got +
                       "; expected " + expected);
  };
  if (sidecar.table_sha256 != table_sha256)
    mismatch("table_sha256", sidecar.table_sha256,
             table_sha256 + ", the digest of " + csv.string() +
                 " (the sidecar belongs to another table)");
  for (const auto& [key, recorded, axis] : {std::tuple{"r_m", &sidecar.grid.rack, &table.grid.rack},
                                            {"z_m", &sidecar.grid.height, &table.grid.height},
                                            {"phi_rad", &sidecar.grid.roll, &table.grid.roll}}) {
    if (recorded->count != axis->count || recorded->min != axis->min || recorded->max != axis->max)
      mismatch(std::string("grid.") + key, axisText(*recorded), "the table's " + axisText(*axis));
  }
  if (sidecar.rows_total != table.points.size())
    mismatch("rows.total", std::to_string(sidecar.rows_total),
             fmt::format("{}, the table's rows", table.points.size()));
  std::map<std::string, std::size_t> by_status;
  for (const SweepPoint& p : table.points) ++by_status[std::string(statusWord(p.status))];
  if (sidecar.rows_by_status != by_status)
    mismatch("rows.by_status", statusCountsText(sidecar.rows_by_status),
             "the table's " + statusCountsText(by_status));
}

/// The sweep's sidecar (sweep.csv → sweep.json) gives the vehicle file and its digest; it
/// must belong to this very table.
SweepSidecar readSidecar(const std::filesystem::path& csv, const std::string& table_sha256,
                         const SweepResult& table) {
  std::filesystem::path path = csv;
  path.replace_extension(".json");
  if (!std::filesystem::exists(path))
    throw CommandError(
        "--sweep '" + csv.string() + "': its sidecar " + path.string() +
        " is missing; the coefficient file must record the vehicle file's SHA-256 (write both with "
        "steercal sweep)");
  const SweepSidecar sidecar =
      parseSweepSidecar(readFileBytes(path, kMaxTextInputBytes), path.string());
  checkSidecarDescribes(sidecar, path, csv, table_sha256, table);
  return sidecar;
}

std::filesystem::path outputFor(const std::filesystem::path& out, Side side, bool both) {
  if (!both) return out;
  std::filesystem::path path = out;
  path.replace_filename(out.stem().string() + "_" + std::string(sideName(side)) +
                        out.extension().string());
  return path;
}

/// docs/fit.md: say whether δ_R(z, r, φ) = −δ_L(z, −r, −φ) (γ: γ_R = γ_L(z, −r, −φ); the wheel
/// centre's y as δ, its x and z as γ) holds between the two fits, measured over the right
/// wheel's samples.
void reportMirrorIdentity(const fit::SteeringFunction& left, const fit::SteeringFunction& right,
                          fit::Target target, const std::vector<fit::FitSample>& right_samples) {
  const fit::SteeringFunction mirrored = fit::mirroredAcrossCentreline(left, target);
  // The identity compares like with like only when the two fits cover mirror-image domains.
  auto same = [](const fit::Range& a, const fit::Range& b) {
    return std::abs(a.min - b.min) <= 1e-12 && std::abs(a.max - b.max) <= 1e-12;
  };
  const bool mirrored_domains = same(mirrored.z_range, right.z_range) &&
                                same(mirrored.r_range, right.r_range) &&
                                (!right.phi_range || same(*mirrored.phi_range, *right.phi_range));
  double worst = 0.0;
  std::size_t compared = 0;
  for (const fit::FitSample& s : right_samples) {
    if (!mirrored_domains) break;
    ++compared;
    worst =
        std::max(worst, std::abs(right.value(s.z, s.r, s.phi) - mirrored.value(s.z, s.r, s.phi)));
  }
  const std::string name = fit::targetName(target);
  const bool odd = target == fit::Target::Delta || target == fit::Target::WheelCentreY;
  const std::string identity = name + "_R(z,r,phi) = " + (odd ? "-" : "") + name + "_L(z,-r,-phi)";
  const report::DisplayUnit unit = report::displayUnit(target);
  std::string line;
  if (compared == 0)
    line = fmt::format(
        "mirror identity {}: cannot be checked, the two fits cover domains that are not "
        "mirror images (a one-sided r range, or the literal correction's r >= 0)",
        identity);
  else
    line = fmt::format("mirror identity {}: {} (largest difference {:.3g} {} over {} samples)",
                       identity,
                       worst < 1e-9 ? "holds" : "does not hold: the geometry is not symmetric",
                       worst * unit.per_si, unit.unit, compared);
  std::cout << line << '\n';
}

}  // namespace

void addFitCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "fit", "Fit steering or camber functions (eq. 19, eq. 20, polynomial) to a sweep");
  auto args = std::make_shared<FitArguments>();
  command
      ->add_option("--sweep", args->sweep,
                   "Sweep table written by `steercal sweep` (its .json sidecar beside it)")
      ->required();
  command
      ->add_option("--form", args->form,
                   "eq19, eq20, poly, or bspline: cubic B-splines in (z, r), chassis frame")
      ->required()
      ->transform(CLI::CheckedTransformer(enumNameMap(fit::kFormNames)));
  command
      ->add_option("--target", args->target,
                   "delta (steer), gamma (camber), or wc_x, wc_y, wc_z: the wheel centre's "
                   "coordinates, chassis frame (Model 4k's path)")
      ->transform(CLI::CheckedTransformer(enumNameMap(fit::kTargetNames)));
  std::vector<std::string> sides = enumNameList(kSideNames);
  sides.emplace_back("both");
  command->add_option("--side", args->side, "left, right or both")->check(CLI::IsMember(sides));
  command->add_option("--frame", args->frame, "road (default) or chassis")
      ->transform(CLI::CheckedTransformer(enumNameMap(fit::kFrameNames)));
  command->add_option("--degree-z", args->degrees.z, "poly: degree in z")
      ->check(CLI::Range(0, fit::kMaxDegree));
  command
      ->add_option("--degree-r", args->degrees.r,
                   "eq20 and poly: degree in r (eq20 default 1, the paper's)")
      ->check(CLI::Range(0, fit::kMaxDegree));
  command->add_option("--degree-phi", args->degrees.phi, "poly: degree in phi")
      ->check(CLI::Range(0, fit::kMaxDegree));
  command
      ->add_option("--intervals-z", args->intervals_z,
                   "bspline: knot intervals over the fitted z span (default: one per two "
                   "of the sweep's height spacings)")
      ->check(CLI::Range(1, fit::kMaxSplineIntervals));
  command
      ->add_option("--intervals-r", args->intervals_r,
                   "bspline: knot intervals over the fitted r span (default: one per two "
                   "of the sweep's rack spacings)")
      ->check(CLI::Range(1, fit::kMaxSplineIntervals));
  command
      ->add_option("--smoothing", args->smoothing,
                   "bspline: weight of the curvature penalty, a share of the samples' weight "
                   "(default 1e-8)")
      ->check(kNonNegativeNumber);
  command->add_option("--loss", args->loss, "Robust loss: none, huber, cauchy or soft_l1")
      ->transform(CLI::CheckedTransformer(enumNameMap(fit::kLossNames)));
  command->add_option("--loss-scale", args->loss_scale,
                      "Residual at which the loss starts to down-weight (rad, or deg; for the "
                      "wheel centre m, or mm)");
  command->add_option("--z-range", args->z_range, "Fit only z in MIN:MAX (m, or mm)");
  command->add_option("--r-range", args->r_range, "Fit only r in MIN:MAX (m, or mm)");
  command->add_option("--phi-range", args->phi_range, "Fit only phi in MIN:MAX (rad, or deg)");
  command
      ->add_option("--edge-weight", args->edge_weight,
                   "Weight of the samples on the edge of the rack or height range")
      ->check(kPositiveNumber);
  command->add_flag("--literal-correction", args->literal,
                    "eq19: the paper's literal correction r(1 - e^(-r/r0)), r >= 0 only");
  command->add_option("--r0", args->r0, "eq19: scale r0 of the correction term (m, or mm)");
  command
      ->add_option(
          "--out", args->out,
          "Coefficient file FILE.json; with --side both, FILE_left.json and FILE_right.json")
      ->required();
  command->add_option("--report", args->report,
                      "Report directory (default: fit-report beside --out)");
  const CLI::Option* frame_option = command->get_option("--frame");
  const CLI::Option* loss_scale_option = command->get_option("--loss-scale");
  command->callback([args, frame_option, loss_scale_option] {
    // The wheel centre is a chassis-frame path (docs/vehicle-models.md, Model 4k); a bspline
    // is a function of (z, r), which the road frame's angles are not.
    const bool angle = fit::isAngle(args->target);
    const bool spline = args->form == fit::Form::Spline;
    if (frame_option->count() > 0 && args->frame != fit::Frame::Chassis && (!angle || spline))
      throw CommandError(
          std::string("--frame road: ") +
          (spline ? "the bspline form is a function of (z, r) only, and the road-frame angles "
                    "change with roll; fit it in the chassis frame"
                  : std::string(fit::targetName(args->target)) +
                        " is the wheel centre's coordinate, fitted in the chassis frame only"));
    const fit::Frame frame = angle && !spline ? args->frame : fit::Frame::Chassis;
    fit::FitOptions options;
    options.form = args->form;
    options.degrees = args->degrees;
    if (args->form == fit::Form::Eq19 && args->degrees.r != 1)
      throw CommandError(
          "--degree-r: eq19 is linear in r by definition; use eq20 or poly for other degrees");
    options.loss = args->loss;
    // The default scale, 0.05 deg, is an angle's; the wheel centre's is 0.05 mm.
    const std::string loss_scale =
        angle || loss_scale_option->count() > 0 ? args->loss_scale : "0.05mm";
    options.loss_scale =
        parseQuantity("--loss-scale", loss_scale, angle ? Dimension::Angle : Dimension::Length);
    options.z_range = parseSubRange("--z-range", args->z_range, Dimension::Length);
    options.r_range = parseSubRange("--r-range", args->r_range, Dimension::Length);
    options.phi_range = parseSubRange("--phi-range", args->phi_range, Dimension::Angle);
    options.literal_correction = args->literal;
    options.r0 = parseQuantity("--r0", args->r0, Dimension::Length);
    options.edge_weight = args->edge_weight;
    options.spline_intervals = {args->intervals_z, args->intervals_r};
    options.smoothing = args->smoothing;
    if (!(options.r0 > 0.0))
      throw CommandError("--r0 '" + args->r0 + "': expected a positive length");

    std::string table;
    try {
      table = readFileBytes(args->sweep);
    } catch (const FileReadError& e) {
      throw CommandError(std::string("sweep table ") + e.what());
    }
    const SweepResult sweep = parseSweepCsv(table, args->sweep);
    const SweepSidecar sidecar = readSidecar(args->sweep, sha256OfBytes(table), sweep);
    // Eq. 19 ignores roll; the chassis-frame pose a bspline follows does not change with it.
    const bool zero_roll_only = args->form == fit::Form::Eq19 || spline;
    const std::vector<double> rolls = sweep.grid.roll.values();
    if (zero_roll_only && std::find(rolls.begin(), rolls.end(), 0.0) == rolls.end())
      throw CommandError(std::string(fit::formName(args->form)) +
                         " is fitted at phi = 0, but the sweep '" + args->sweep +
                         "' has no phi = 0 rows");

    const bool both = args->side == "both";
    const std::filesystem::path out = args->out;
    const std::filesystem::path report_dir =
        args->report.empty()
            ? (out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path()) /
                  "fit-report"
            : std::filesystem::path(args->report);
    // Both sides' files and reports are one set: all are made in memory first, and written
    // together, or none of them.
    std::vector<std::pair<std::filesystem::path, std::string>> coefficient_texts;
    std::vector<report::ReportFiles> reports;
    std::vector<std::string> lines;
    std::optional<fit::SteeringFunction> left_function;
    for (Side side : kBothSides) {
      if (!both && args->side != sideName(side)) continue;
      const auto samples = fit::samplesFromSweep(sweep, side, args->target, frame, zero_roll_only);
      const fit::FitResult result = fit::fitSteeringFunction(samples, options);
      fit::CoefficientFile file;
      file.function = result.function;
      file.target = args->target;
      file.side = side;
      file.frame = frame;
      file.loss = options.loss;
      file.loss_scale = options.loss_scale;
      file.scaling = result.scaling;
      file.statistics = result.statistics;
      file.solver_iterations = result.solver.iterations;
      file.solver_termination = result.solver.message;
      file.provenance = {args->sweep, sidecar.vehicle_file, sidecar.vehicle_sha256, kToolVersion,
                         sweep.grid};
      const std::filesystem::path path = outputFor(out, side, both);
      coefficient_texts.emplace_back(path, fit::checkedCoefficientFileText(file, path));
      reports.push_back(report::fitReport(file, sweep, path, report_dir));
      const std::filesystem::path page = report_dir / (path.stem().string() + ".md");
      const fit::FitStatistics& s = result.statistics;
      const double deg = 180.0 / std::numbers::pi;
      const report::DisplayUnit unit = report::displayUnit(args->target);
      const std::string line = fmt::format(
          "{} {} {} {}: {} coefficients, {} samples, RMS {:.5f} {}, max {:.5f} {} at z = {:.1f} "
          "mm, r = {:.1f} mm, phi = {:.2f} deg, R^2 = {:.8f}",
          fit::formName(options.form), fit::targetName(args->target), sideName(side),
          fit::frameName(frame), result.function.coefficients().size(), s.samples,
          s.rms * unit.per_si, unit.unit, s.max_abs * unit.per_si, unit.unit, s.max_z * 1e3,
          s.max_r * 1e3, s.max_phi * deg, s.r_squared);
      lines.push_back(line + " -> " + path.string() + " (report " + page.string() + ")");
      if (side == Side::Left) {
        left_function = result.function;
      } else if (left_function) {
        reportMirrorIdentity(*left_function, result.function, args->target, samples);
      }
    }
    if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
    std::filesystem::create_directories(report_dir);
    OutputFileSet outputs;
    for (const auto& [path, text] : coefficient_texts) outputs.add(path) << text;
    for (const report::ReportFiles& report : reports) report.addTo(outputs);
    outputs.commit();
    for (const std::string& line : lines) std::cout << line << '\n';
  });
}

}  // namespace steercal::cli
