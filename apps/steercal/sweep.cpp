// steercal sweep: the Model 1 front corner over a rack × height × roll grid, both wheels,
// to a CSV table with a JSON sidecar, and optionally the characteristics report.

#include "steercal/kinematics/sweep.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <sstream>

#include "report/sweep_report.hpp"
#include "steercal/commands.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/sha256.hpp"
#include "steercal/common/version.hpp"
#include "steercal/kinematics/sweep_sidecar.hpp"
#include "steercal/kinematics/vehicle_file.hpp"
#include "steercal/quantity.hpp"

namespace steercal::cli {
namespace {

struct SweepArguments {
  std::string vehicle, rack, height, roll = "0", out, report;
  bool ignore_limits = false;
  bool quiet = false;
  double max_rows = 500000;  // about 0.7 GB of memory and 0.25 GB of CSV
};

// What one row costs: the solved point, and its CSV line (about 480 characters) twice,
// in the text being built and in the stream that builds it.
constexpr double kCsvBytesPerRow = 480.0;
constexpr double kMemoryBytesPerRow = sizeof(SweepPoint) + 2 * kCsvBytesPerRow;

/// Bounded work: the grid's rows are estimated before any is solved, and a grid above the
/// limit is refused with the estimate (docs/reliability.md).
void checkSweepSize(const SweepGrid& grid, double max_rows) {
  const double rows = 2.0 * grid.rack.count * grid.height.count * grid.roll.count;
  if (rows <= max_rows) return;
  throw CommandError(fmt::format(
      "the grid is {} rack × {} height × {} roll values × 2 sides = {:.4g} rows, about "
      "{:.3g} GB of memory and {:.3g} GB of CSV; the limit is {:.4g} rows (raise it with "
      "--max-rows)",
      grid.rack.count, grid.height.count, grid.roll.count, rows, rows * kMemoryBytesPerRow / 1e9,
      rows * kCsvBytesPerRow / 1e9, max_rows));
}

/// The sidecar sits beside the table: sweep.csv → sweep.json.
std::filesystem::path sidecarPath(const std::filesystem::path& csv) {
  std::filesystem::path sidecar = csv;
  sidecar.replace_extension(".json");
  return sidecar;
}

SweepSidecar sidecarOf(const SweepArguments& args, const std::string& sha,
                       const std::string& table_sha, const VehicleSpec& spec,
                       const SweepResult& result, const CornerSolverOptions& options) {
  SweepSidecar s;
  s.tool_version = kToolVersion;
  s.vehicle_file = args.vehicle;
  s.vehicle_sha256 = sha;
  s.vehicle_name = spec.name;
  s.table = std::filesystem::path(args.out).filename().string();
  s.table_sha256 = table_sha;
  s.grid = result.grid;
  s.row_order = "side, r, z, phi (phi fastest)";
  s.columns = sweepCsvColumns();
  s.conventions = {{"axes", "ISO 8855 chassis frame: x forward, y left, z up"},
                   {"z", "vertical displacement of LCA_U from design, chassis frame, + bump"},
                   {"r", "rack displacement from centre, + to the left"},
                   {"delta", "steer angle, + to the left; delta = atan2(-s_x, s_y)"},
                   {"gamma", "camber, + top of wheel away from the car"},
                   {"road_frame", "angles of Rx(phi)·s"},
                   {"derivatives", "exact (automatic differentiation), rad/m"}};
  s.residual_tolerance = options.residual_tolerance;
  s.travel_limits_enforced = options.enforce_travel_limits;
  s.rows_total = result.points.size();
  for (const SweepPoint& p : result.points) ++s.rows_by_status[std::string(statusWord(p.status))];
  return s;
}

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO)) {}
  void operator()(std::size_t done, std::size_t total) {
    if (!enabled_) return;
    const int percent = static_cast<int>(100 * done / total);
    if (percent == last_ && done != total) return;
    last_ = percent;
    const int filled = percent / 4;
    fmt::print(stderr, "\rsweep [{:#<{}}{:<{}}] {:>3}% {}/{} poses", "", filled, "", 25 - filled,
               percent, done, total);
    if (done == total) std::fputc('\n', stderr);
  }

 private:
  bool enabled_;
  int last_ = -1;
};

}  // namespace

void addSweepCommand(CLI::App& app) {
  auto* command =
      app.add_subcommand("sweep", "Solve the front corners over a grid and write a CSV table");
  auto args = std::make_shared<SweepArguments>();
  command->add_option("--vehicle", args->vehicle, "Vehicle file (YAML)")->required();
  command->add_option("--rack", args->rack, "Rack range MIN:MAX:N (m, or with mm)")->required();
  command->add_option("--height", args->height, "Wheel-height range MIN:MAX:N (m, or with mm)")
      ->required();
  command->add_option("--roll", args->roll, "Roll range MIN:MAX:N (rad, or with deg)");
  command
      ->add_option("--out", args->out,
                   "Output table FILE.csv; the sidecar FILE.json goes beside it")
      ->required();
  command->add_option("--report", args->report,
                      "Also write the characteristics report and plots to this directory");
  command->add_flag("--ignore-travel-limits", args->ignore_limits,
                    "Solve beyond the rack travel and LCA rotation range (geometry permitting)");
  command->add_flag("--quiet", args->quiet, "No progress bar");
  command
      ->add_option("--max-rows", args->max_rows,
                   "Refuse a grid of more rows than this (default 500000)")
      ->check(kPositiveNumber);
  command->callback([args] {
    const SweepGrid grid{parseRange("--rack", args->rack, Dimension::Length),
                         parseRange("--height", args->height, Dimension::Length),
                         parseRange("--roll", args->roll, Dimension::Angle)};
    checkSweepSize(grid, args->max_rows);
    const std::filesystem::path out = args->out;
    if (out.extension() == ".json")
      throw CommandError("--out '" + args->out +
                         "': the table is CSV; its JSON sidecar is written beside it");
    const LoadedVehicle vehicle = loadVehicleFileWithDigest(args->vehicle);
    const VehicleSpec& spec = vehicle.spec;
    const std::string& sha = vehicle.sha256;
    CornerSolverOptions options;
    options.enforce_travel_limits = !args->ignore_limits;
    ProgressBar bar(!args->quiet);
    const SweepResult result = runSweep(spec, grid, options, std::ref(bar));

    if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
    // The table and its sidecar are a set: both reach the disk before either is renamed.
    std::ostringstream csv;
    writeSweepCsv(result, csv);
    const std::string text = csv.str();
    OutputFileSet outputs;
    outputs.add(out) << text;
    // A device or FIFO (/dev/stdout) has no directory for the sidecar to sit in, and the
    // table may be on stdout: the summary then goes to stderr.
    const bool through = isWrittenThrough(out);
    if (!through)
      outputs.add(sidecarPath(out))
          << sweepSidecarText(sidecarOf(*args, sha, sha256OfBytes(text), spec, result, options));
    // The report, if asked for, is part of the set.
    if (!args->report.empty()) {
      const report::ReportFiles report =
          report::sweepReport(spec, result, {args->vehicle, sha, out.string()}, args->report);
      std::filesystem::create_directories(args->report);
      report.addTo(outputs);
    }
    outputs.commit();
    (through ? std::cerr : std::cout)
        << "wrote " << out.string() << " (" << result.points.size() << " rows, " << result.okCount()
        << " ok)"
        << (through ? std::string(", and no provenance sidecar, since it is a device or FIFO "
                                  "(fit needs a table file with its sidecar)")
                    : " and " + sidecarPath(out).string())
        << '\n';
    if (!args->report.empty())
      std::cout << "wrote " << (std::filesystem::path(args->report) / "characteristics.md").string()
                << " and its figures\n";
    if (result.okCount() != result.points.size())
      std::cout << "note: " << result.points.size() - result.okCount()
                << " rows could not be assembled; their status column says why\n";
  });
}

}  // namespace steercal::cli
