// steercal tune: Model 4's eq. 20 roll terms tuned against Model 1 with NLopt (paper §5,
// docs/calibration.md). Writes the tuned coefficient files with their provenance, and a table of
// the per-channel errors before and after, on the training set and on held-out maneuvers.

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "steercal/calibration/crv.hpp"
#include "steercal/calibration/tuning_file.hpp"
#include "steercal/calibration_arguments.hpp"
#include "steercal/commands.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/sha256.hpp"
#include "steercal/common/version.hpp"
#include "steercal/kinematics/vehicle_file.hpp"
#include "steercal/output_files.hpp"
#include "steercal/set_vehicle_check.hpp"

namespace steercal::cli {
namespace {

struct TuneArguments {
  std::string vehicle, coeffs, out, report, algorithm = "cobyla";
  std::vector<std::string> weights;
  bool strict = false, free_cr = false, free_roll_stiffness = false;
  std::vector<std::string> train{std::string(kDataDirectory) + "/maneuvers/step-steer-100kph.yaml",
                                 std::string(kDataDirectory) + "/maneuvers/ramp-steer-100kph.yaml"};
  std::vector<std::string> holdout;
  std::vector<double> speeds_kph;
  int evaluations = 120;
  unsigned seed = 1;
  double dt = 0.01, oscillation_weight = 1.0, cutoff_hz = 4.0;
};

/// The training maneuvers: each file as is, or at each of the given speeds with the steering
/// scaled for about the same lateral acceleration.
std::vector<dynamics::Maneuver> maneuvers(const std::vector<std::string>& files,
                                          const std::vector<double>& speeds_kph) {
  std::vector<dynamics::Maneuver> out;
  for (const std::string& file : files) {
    const dynamics::Maneuver m = dynamics::loadManeuverFile(file);
    if (speeds_kph.empty()) {
      out.push_back(m);
      continue;
    }
    const double own_kph = m.initial_speed * 3.6;
    for (double kph : speeds_kph)
      out.push_back(calibration::maneuverAtSpeed(m, kph, std::pow(own_kph / kph, 2)));
  }
  return out;
}

std::string errorRows(const std::string& set, const std::vector<dynamics::Maneuver>& maneuvers,
                      const calibration::Evaluation& before, const calibration::Evaluation& after) {
  std::string md;
  for (std::size_t k = 0; k < maneuvers.size(); ++k) {
    const auto& b = before.cases[k];
    const auto& a = after.cases[k];
    md += fmt::format("| {} | {} |", set.c_str(), maneuvers[k].name.c_str());
    if (!before.failures[k].empty() ||
        !after.failures[k].empty()) {  // no numbers for a run that stopped
      md += " run failed: " +
            (before.failures[k].empty() ? "tuned: " + after.failures[k]
                                        : "untuned: " + before.failures[k]) +
            " | | | | | |\n";
      continue;
    }
    for (std::size_t c = 0; c < calibration::kTunedChannels.size(); ++c)
      md +=
          fmt::format(" {:.2f} % → {:.2f} % |", 100 * b.rms_over_peak[c], 100 * a.rms_over_peak[c]);
    md += fmt::format(" {:.4f} → {:.4f} | {:.2g} → {:.2g} |\n", b.weighted, a.weighted,
                      b.oscillation, a.oscillation);
  }
  return md;
}

/// A tuned channel's name without its unit: ay, yaw_rate, roll_rate, roll.
std::string channelShortName(std::size_t channel) {
  const std::string name = calibration::kTunedChannels[channel];
  return name.substr(0, name.rfind('_'));
}

/// The weights as --weights takes them, when any is not 1.
std::string weightsText(const calibration::ChannelWeights& weights) {
  std::string text;
  for (std::size_t c = 0; c < weights.weight.size(); ++c) {
    text +=
        fmt::format("{}{}={:g}", text.empty() ? "" : ",", channelShortName(c), weights.weight[c]);
  }
  const bool all_one =
      std::all_of(weights.weight.begin(), weights.weight.end(), [](double w) { return w == 1.0; });
  return all_one ? "" : " --weights " + text;
}

/// What held the tuning: the parameters on a bound and the constraints at their bound.
std::string limitsText(const calibration::TuningResult& result,
                       const calibration::TuningOptions& options) {
  std::string md = "What held the tuning back:\n\n";
  if (result.after == result.before)
    return md +
           "- no set it tried that kept ay and yaw rate from getting worse lowered the "
           "objective, so the untuned set is kept: what is left of Model 4's error cannot "
           "be traded away by the roll terms of eq. 20 (on a car whose roll error comes "
           "from the wheel's path, Model 4k is the model that follows it).\n";
  if (result.on_bounds.empty() && result.active_constraints.empty())
    return md +
           "- nothing: no parameter on a bound and no constraint active; the optimizer "
           "stopped on its own criteria (" +
           result.termination + ").\n";
  for (const std::string& name : result.on_bounds)
    md += name == "delta.cr"
              ? fmt::format(
                    "- delta.cr ended on a bound of [{:g}, {:g}] rad/m: a change of the "
                    "steer gain (about 10 rad/m on a car) beyond that is no correction\n",
                    options.cr_min, options.cr_max)
              : fmt::format(
                    "- {} ended on a bound of [{:g}, {:g}]: a scale beyond it changes the "
                    "fitted roll term's sign or triples it\n",
                    name, options.scale_min, options.scale_max);
  for (const std::string& constraint : result.active_constraints)
    md += "- the constraint on " + constraint +
          ": going further on roll would make it worse, which the tuning may not\n";
  return md;
}

/// --weights ay=W,yaw_rate=W,roll_rate=W,roll=W: any of the four, the others 1.
calibration::ChannelWeights parseWeights(const std::vector<std::string>& items) {
  calibration::ChannelWeights weights;
  const std::string names = "ay, yaw_rate, roll_rate or roll";
  for (const std::string& item : items) {
    const auto equals = item.find('=');
    const std::string name = item.substr(0, equals);
    std::size_t c = 0;
    while (c < calibration::kTunedChannels.size() && channelShortName(c) != name) ++c;
    if (equals == std::string::npos || c == calibration::kTunedChannels.size())
      throw CommandError("--weights '" + item + "': expected CHANNEL=WEIGHT, CHANNEL one of " +
                         names);
    const std::string text = item.substr(equals + 1);
    std::size_t used = 0;
    double w = -1.0;
    try {
      w = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || !std::isfinite(w) || w < 0.0)
      throw CommandError("--weights '" + item + "': the weight '" + text +
                         "' must be a finite number >= 0");
    weights.weight[c] = w;
  }
  double total = 0.0;
  for (double w : weights.weight) total += w;
  if (!(total > 0.0)) throw CommandError("--weights: at least one weight must be above 0");
  return weights;
}

}  // namespace

void addTuneCommand(CLI::App& app) {
  auto args = std::make_shared<TuneArguments>();
  auto* command =
      app.add_subcommand("tune", "Tune Model 4's eq. 20 roll terms against Model 1 with NLopt");
  command->add_option("--vehicle", args->vehicle, "Vehicle file (YAML)")->required();
  command
      ->add_option("--coeffs", args->coeffs,
                   "The eq. 20 coefficient-file prefix P of P_{delta,gamma}_{left,right}.json")
      ->required();
  command->add_option("--out", args->out, "Prefix of the tuned files")->required();
  command->add_option(
      "--report", args->report,
      "Directory for tuning.md, tuning.json and tuning.log (default: beside --out)");
  command->add_option("--train", args->train, "Training maneuvers (YAML), comma-separated")
      ->delimiter(',');
  command
      ->add_option("--holdout", args->holdout,
                   "Held-out maneuvers: outside the objective, but their ay and yaw-rate errors "
                   "are constrained as the training ones' are")
      ->delimiter(',');
  command
      ->add_option("--speeds", args->speeds_kph,
                   "Run each training maneuver at these speeds, km/h, steering scaled by "
                   "(V_file/V)² (default: as written)")
      ->delimiter(',');
  command->add_flag("--free-cr", args->free_cr,
                    "Also tune a constant C_r (rad/m, within ±20) of -C_r·g(r) on delta: the steer "
                    "gain's own error (parameter delta.cr)");
  command->add_flag("--free-roll-stiffness", args->free_roll_stiffness,
                    "Also tune Model 4's front anti-roll bar, a factor in [0, 4] on its stiffness "
                    "(parameter front_arb.scale), stored in the tuned files");
  command
      ->add_option("--weights", args->weights,
                   "Channel weights of the objective, e.g. ay=2,yaw_rate=2,roll_rate=1,roll=1 "
                   "(default all 1)")
      ->delimiter(',');
  command
      ->add_option("--algorithm", args->algorithm,
                   "cobyla (local, default), bobyqa (local), direct-l or crs2 (global); all under "
                   "the constraint that ay and yaw rate get no worse")
      ->check(CLI::IsMember(enumNameList(calibration::kTuningAlgorithmNames)));
  command->add_option("--evaluations", args->evaluations, "Budget of objective evaluations")
      ->check(CLI::Range(17, 100000));
  command->add_option("--seed", args->seed, "Seed of CRS2's random numbers");
  command->add_option("--dt", args->dt, "RK4 step of the runs, s")->check(kPositiveNumber);
  command
      ->add_option("--oscillation-weight", args->oscillation_weight,
                   "Weight of the roll-oscillation penalty")
      ->check(kNonNegativeNumber);
  command->add_option("--cutoff", args->cutoff_hz, "The penalty's high-pass cut-off, Hz")
      ->check(kPositiveNumber);
  addStrictOption(*command, args->strict);
  command->callback([args] {
    const LoadedVehicle vehicle = loadVehicleFileWithDigest(args->vehicle);
    const VehicleSpec& spec = vehicle.spec;
    calibration::CoefficientSet set = readCoefficientSetOfForm(
        args->coeffs, fit::Form::Eq20, "tuning scales the roll terms of eq20");
    checkSetIsForVehicle("tune", args->coeffs, args->vehicle, vehicle, args->strict);
    for (double kph : args->speeds_kph)
      if (!(std::isfinite(kph) && kph > 0.0))
        throw CommandError(
            fmt::format("--speeds: {:g} km/h: expected a finite speed above zero", kph));
    const std::vector<dynamics::Maneuver> training = maneuvers(args->train, args->speeds_kph);
    const std::vector<dynamics::Maneuver> holdout = maneuvers(args->holdout, {});
    calibration::TuningOptions options;
    options.algorithm = *enumValue(calibration::kTuningAlgorithmNames, args->algorithm);
    options.max_evaluations = args->evaluations;
    options.seed = args->seed;
    options.simulation.dt = args->dt;
    options.oscillation_weight = args->oscillation_weight;
    options.oscillation_cutoff_hz = args->cutoff_hz;
    options.weights = parseWeights(args->weights);
    options.tune_cr = args->free_cr;
    options.tune_front_anti_roll_bar = args->free_roll_stiffness;
    const std::filesystem::path out = args->out;
    const std::filesystem::path dir = reportDirectory(args->report, out);
    std::filesystem::create_directories(dir);
    std::string log;
    // One progress line, rewritten in place on a terminal; every tenth evaluation otherwise.
    const bool terminal = isatty(fileno(stderr)) != 0;
    options.progress = [&log, terminal](int evaluations, double best, double seconds) {
      const std::string line =
          fmt::format("evaluation {}: best objective {:.6f}, {:.1f} s", evaluations, best, seconds);
      log += line + "\n";
      if (terminal)
        fmt::print(stderr, "\r{}", line.c_str());
      else if (evaluations % 10 == 0)
        fmt::print(stderr, "{}\n", line.c_str());
    };
    const calibration::ReferenceRuns references =
        calibration::referenceRuns(spec, training, options.simulation);
    const calibration::ReferenceRuns holdout_references =
        calibration::referenceRuns(spec, holdout, options.simulation);
    const calibration::TuningResult result =
        calibration::tuneModel4(spec, set.functions(), references, options, holdout_references);
    if (terminal) std::fputc('\n', stderr);

    auto joined = [](const auto& items) {
      std::string text;
      for (const std::string& item : items) text += (text.empty() ? "" : ",") + item;
      return text;
    };
    std::string speeds;
    for (double kph : args->speeds_kph)
      speeds += (speeds.empty() ? "" : ",") + fmt::format("{:g}", kph);
    const std::string invocation =
        "steercal tune --vehicle " + args->vehicle + " --coeffs " + args->coeffs + " --train " +
        joined(args->train) +
        (args->holdout.empty() ? std::string() : " --holdout " + joined(args->holdout)) +
        (speeds.empty() ? "" : " --speeds " + speeds) + " --algorithm " + args->algorithm +
        fmt::format(" --evaluations {} --seed {} --dt {:g} --oscillation-weight {:g} --cutoff {:g}",
                    args->evaluations, args->seed, args->dt, args->oscillation_weight,
                    args->cutoff_hz) +
        weightsText(options.weights) + (args->free_cr ? " --free-cr" : "") +
        (args->free_roll_stiffness ? " --free-roll-stiffness" : "") + " --out " + args->out;
    fit::CalibrationRecord record;
    record.step = "tune";
    record.description =
        std::string(
            "scale factors on the roll-dependent eq20 terms (p_j1, p_j2, q_j1, "
            "q_j2 of delta and gamma), ") +
        (args->free_cr ? "a constant C_r of -C_r g(r) on delta (delta.cr), " : "") +
        (args->free_roll_stiffness ? "a factor on the front anti-roll bar (front_arb.scale), "
                                   : "") +
        tuningAlgorithmName(options.algorithm) +
        fmt::format(", seed {}, RK4 at {:g} s, ", args->seed, args->dt) +
        std::to_string(result.evaluations) + " evaluations: " + result.termination + "; by `" +
        invocation + "`";
    record.vehicle_file = args->vehicle;
    record.vehicle_sha256 = sha256OfFile(args->vehicle);
    for (const auto& m : training) record.training.push_back(m.name + " (" + m.source + ")");
    const auto& w = options.weights.weight;
    record.objective = fmt::format(
        "mean over the training maneuvers of the weighted mean RMS error / Model 1's peak of ay "
        "(weight {:g}), yaw rate ({:g}), roll rate ({:g}) and roll ({:g}), plus {:g} x the "
        "roll-rate energy above {:g} Hz in excess of Model 1's, over Model 1's; subject to the "
        "RMS errors of ay and yaw rate on every training and held-out maneuver being no larger "
        "than the untuned set's",
        w[0], w[1], w[2], w[3], options.oscillation_weight, options.oscillation_cutoff_hz);
    record.objective_before = result.untuned.objective;
    record.objective_after = result.tuned.objective;
    for (std::size_t k = 0; k < result.parameter_names.size(); ++k)
      record.parameters.emplace_back(result.parameter_names[k], result.after[k]);
    const calibration::SteeringSet tuned = result.functions;
    for (std::size_t s = 0; s < 2; ++s) {
      set.files[2 * s].function = tuned[s]->delta;
      set.files[2 * s + 1].function = tuned[s]->gamma;
      set.files[2 * s].calibration.push_back(record);
      set.files[2 * s + 1].calibration.push_back(record);
      for (std::size_t k : {2 * s, 2 * s + 1})
        set.files[k].front_anti_roll_bar_stiffness = tuned[s]->front_anti_roll_bar_stiffness;
    }
    if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
    calibration::writeCoefficientSet(set, out);

    std::string md = "# Model 4 tuning\n\n" +
                     fmt::format(
                         "{}, {} evaluations ({} failed runs), {:.1f} s: {}.\n\nObjective: "
                         "{}.\n\nObjective {:.5f} → {:.5f} "
                         "({:.0f} % of the untuned).\n\n",
                         tuningAlgorithmName(options.algorithm), result.evaluations,
                         result.failed_evaluations, result.seconds, result.termination.c_str(),
                         record.objective.c_str(), result.untuned.objective, result.tuned.objective,
                         100.0 * result.tuned.objective / result.untuned.objective) +
                     "| parameter | before | after |\n|---|---|---|\n";
    for (std::size_t k = 0; k < result.parameter_names.size(); ++k)
      md += fmt::format("| {} | {:.4g} | {:.4g} |\n", result.parameter_names[k].c_str(),
                        result.before[k], result.after[k]);
    md +=
        "\nRMS error over Model 1's peak, untuned → tuned:\n\n| set | maneuver | ay | yaw rate | "
        "roll rate | roll | weighted | "
        "oscillation |\n|---|---|---|---|---|---|---|---|\n";
    md += errorRows("training", training, result.untuned, result.tuned);
    if (!holdout.empty())
      md += errorRows("held out", holdout, result.holdout_untuned, result.holdout_tuned);
    md += "\n" + limitsText(result, options);
    md += "\nProduced by `" + invocation + "`.\n";
    const nlohmann::json json =
        calibration::tuningFile(result, options.algorithm, training, holdout);
    OutputFileSet outputs;  // all three files or none
    outputs.add(dir / kTuningMarkdown) << md;
    outputs.add(dir / kTuningJson) << json.dump(2) << "\n";
    outputs.add(dir / kTuningLog) << log;
    outputs.commit();
    std::fputs(md.c_str(), stdout);
    fmt::print("wrote {}_{{delta,gamma}}_{{left,right}}.json and {}\n", args->out.c_str(),
               (dir / kTuningMarkdown).string().c_str());
  });
}

}  // namespace steercal::cli
