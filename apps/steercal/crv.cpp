// steercal crv: C_r(V) of eq. 19 from simulations (paper §4–5, docs/calibration.md), written into a
// copy of the eq. 19 coefficient files, with a report of the per-speed values.

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "steercal/calibration/crv_file.hpp"
#include "steercal/calibration_arguments.hpp"
#include "steercal/commands.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/sha256.hpp"
#include "steercal/kinematics/vehicle_file.hpp"
#include "steercal/output_files.hpp"
#include "steercal/set_vehicle_check.hpp"

namespace steercal::cli {
namespace {

struct CrvArguments {
  std::string vehicle, coeffs, maneuver, out, report;
  bool strict = false;
  std::vector<double> speeds_kph{40, 60, 80, 100, 120, 140};
  bool same_input = false;
  double dt = 0.01, ay = 3.0;
};

std::string crvMarkdown(const calibration::CrvResult& r, const std::string& command) {
  std::string md = "# C_r(V) of eq. 19\n\n" + r.tendency + "\n\n" +
                   fmt::format(
                       "C_r(V) = {:.6g} {:+.6g}·V {:+.6g}·V² {:+.6g}·V³ rad/m (V in m/s); the "
                       "cubic's residual against the "
                       "per-speed values: RMS {:.3g} rad/m, largest {:.3g} rad/m.\n\n",
                       r.c[0], r.c[1], r.c[2], r.c[3], r.cubic_rms_residual, r.cubic_max_residual) +
                   "Errors are RMS over Model 1's peak, Model 4 with eq. 19 against Model 1, "
                   "without C_r and with the "
                   "cubic.\n\n| speed km/h | steering × | best C_r rad/m | cubic C_r | yaw error "
                   "without | yaw error with | ay "
                   "error without | ay error with | steady yaw gain without | Model 4 runs "
                   "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : r.points)
    md += fmt::format(
        "| {:g} | {:.3g} | {:.4g} | {:.4g} | {:.2f} % | {:.2f} % | {:.2f} % | {:.2f} % | {:+.1f} % "
        "| {} |\n",
        p.speed_kph, p.input_scale, p.cr, p.cubic_cr, 100 * p.yaw_error_uncorrected,
        100 * p.yaw_error_corrected, 100 * p.ay_error_uncorrected, 100 * p.ay_error_corrected,
        100 * p.steady_yaw_gain_error_uncorrected, p.model4_runs);
  md += "\nProduced by `" + command + "`.\n";
  return md;
}

}  // namespace

void addCrvCommand(CLI::App& app) {
  auto args = std::make_shared<CrvArguments>();
  auto* command = app.add_subcommand(
      "crv", "Fit eq. 19's speed correction C_r(V) from Model 1 and Model 4 simulations");
  command->add_option("--vehicle", args->vehicle, "Vehicle file (YAML)")->required();
  command
      ->add_option("--coeffs", args->coeffs,
                   "The eq. 19 coefficient-file prefix P of P_{delta,gamma}_{left,right}.json")
      ->required();
  command->add_option("--maneuver", args->maneuver, "The rack input, run at every speed (YAML)")
      ->required();
  command->add_option("--out", args->out, "Prefix of the corrected eq. 19 files")->required();
  command->add_option("--report", args->report,
                      "Directory for crv.md and crv.json (default: beside --out)");
  command->add_option("--speeds", args->speeds_kph, "Speeds, km/h (four or more)")->delimiter(',');
  command
      ->add_option("--ay", args->ay,
                   "Steady lateral acceleration every speed is run at, m/s², by scaling the "
                   "steering input on Model 1's runs "
                   "(0: Model 1's on the maneuver as written)")
      ->check(kNonNegativeNumber);
  command->add_flag("--same-input", args->same_input,
                    "Run the maneuver's steering input unchanged at every speed instead");
  command->add_option("--dt", args->dt, "RK4 step of the runs, s")->check(kPositiveNumber);
  addStrictOption(*command, args->strict);
  command->callback([args] {
    const LoadedVehicle vehicle = loadVehicleFileWithDigest(args->vehicle);
    const VehicleSpec& spec = vehicle.spec;
    const dynamics::Maneuver maneuver = dynamics::loadManeuverFile(args->maneuver);
    calibration::CoefficientSet set =
        readCoefficientSetOfForm(args->coeffs, fit::Form::Eq19, "C_r(V) belongs to eq19");
    checkSetIsForVehicle("crv", args->coeffs, args->vehicle, vehicle, args->strict);
    calibration::CrvOptions options;
    options.speeds_kph = args->speeds_kph;
    options.hold_lateral_acceleration = !args->same_input;
    options.lateral_acceleration = args->ay;
    options.simulation.dt = args->dt;
    const calibration::CrvResult result =
        calibration::fitCrv(spec, set.functions(), maneuver, options);
    for (const calibration::CrvPoint& p : result.points)
      if (p.model4_range_warnings > 0)
        std::cerr << fmt::format(
            "steercal crv: warning: at {:g} km/h (steering x{:.3g}) Model 4 left its functions' "
            "validity ranges ({} warnings): C_r there is fitted on extrapolated functions; fit "
            "them on a wider sweep, or leave this speed out of --speeds\n",
            p.speed_kph, p.input_scale, p.model4_range_warnings);
    std::string speeds;
    for (double kph : args->speeds_kph)
      speeds += (speeds.empty() ? "" : ",") + fmt::format("{:g}", kph);
    const std::string invocation =
        "steercal crv --vehicle " + args->vehicle + " --coeffs " + args->coeffs + " --maneuver " +
        args->maneuver + " --speeds " + speeds +
        (args->same_input ? std::string(" --same-input") : fmt::format(" --ay {:g}", args->ay)) +
        fmt::format(" --dt {:g}", args->dt) + " --out " + args->out;
    fit::CalibrationRecord record;
    record.step = "crv";
    record.description =
        "C_r(V) coefficients c0..c3 of the delta functions, from Model 4 against Model 1 at a held "
        "speed; by `" +
        invocation + "`";
    record.vehicle_file = args->vehicle;
    record.vehicle_sha256 = sha256OfFile(args->vehicle);
    double before = 0.0, after = 0.0;
    for (const auto& p : result.points) {
      record.training.push_back(fmt::format("{} at {:g} km/h, steering x{:.4g}",
                                            maneuver.source.c_str(), p.speed_kph, p.input_scale));
      before += p.yaw_error_uncorrected + p.ay_error_uncorrected;
      after += p.yaw_error_corrected + p.ay_error_corrected;
    }
    record.objective =
        "mean over the speeds of (RMS yaw-rate error + RMS ay error) / Model 1's peak, Model 4 "
        "against Model 1";
    record.objective_before = before / static_cast<double>(result.points.size());
    record.objective_after = after / static_cast<double>(result.points.size());
    for (int k = 0; k < 4; ++k)
      record.parameters.emplace_back("c" + std::to_string(k),
                                     result.c[static_cast<std::size_t>(k)]);
    const auto [slowest, fastest] =
        std::minmax_element(result.points.begin(), result.points.end(),
                            [](const auto& a, const auto& b) { return a.speed_mps < b.speed_mps; });
    for (std::size_t k : {0u, 2u}) {  // the δ files
      set.files[k].function.correction().c = result.c;
      set.files[k].function.correction().speeds =
          fit::Range{slowest->speed_mps, fastest->speed_mps};
      set.files[k].calibration.push_back(record);
    }
    const std::filesystem::path out = args->out;
    if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
    calibration::writeCoefficientSet(set, out);
    const std::filesystem::path dir = reportDirectory(args->report, out);
    std::filesystem::create_directories(dir);
    const std::string md = crvMarkdown(result, invocation);
    const nlohmann::json json = calibration::crvFile(result);
    OutputFileSet outputs;  // both files or neither
    outputs.add(dir / kCrvMarkdown) << md;
    outputs.add(dir / kCrvJson) << json.dump(2) << "\n";
    outputs.commit();
    std::fputs(md.c_str(), stdout);
    fmt::print("wrote {}_{{delta,gamma}}_{{left,right}}.json and {}\n", args->out.c_str(),
               (dir / kCrvMarkdown).string().c_str());
  });
}

}  // namespace steercal::cli
