#include "steercal/simulate_options.hpp"

#include <fmt/format.h>

#include <iostream>

#include "steercal/commands.hpp"
#include "steercal/dynamics/vehicle/linear_model.hpp"
#include "steercal/dynamics/vehicle/steering_files.hpp"
#include "steercal/set_vehicle_check.hpp"

namespace steercal::cli {

std::vector<std::string> modelChoices(bool with_linear) {
  std::vector<std::string> names = dynamics::vehicleModelNames();
  if (with_linear) names.emplace_back("linear");
  return names;
}

std::string joinedNames(const std::vector<std::string>& names, const std::string& separator,
                        const std::string& last) {
  std::string text;
  for (std::size_t k = 0; k < names.size(); ++k)
    text += (k == 0 ? "" : k + 1 == names.size() ? last : separator) + names[k];
  return text;
}

std::string coefficientSetText(const dynamics::VehicleModelEntry& entry) {
  return entry.needs_wheel_path ? "the steering and camber functions and the wheel path, "
                                  "PREFIX_{delta,gamma,wc_x,wc_y,wc_z}_{left,right}.json"
                                : "the steering and camber functions "
                                  "PREFIX_{delta,gamma}_{left,right}.json";
}

std::string modelChoiceText(bool with_linear) {
  return joinedNames(modelChoices(with_linear), ", ", " or ");
}

void addModelOptions(CLI::App& command, ModelArguments& args) {
  command.add_option("--coeffs", args.coeffs,
                     "Model 4: coefficient-file prefix P of P_{delta,gamma}_{left,right}.json (as "
                     "`steercal fit --side both` writes)");
  command.add_option("--integrator", args.integrator, "euler, semi-euler, rk4 or adaptive")
      ->check(CLI::IsMember(enumNameList(dynamics::kIntegratorNames)));
  command.add_option("--dt", args.dt, "Fixed step, s (the adaptive method's first step)")
      ->check(kPositiveNumber);
  command
      .add_option("--output-dt", args.output_dt,
                  "Output interval, s (default: every step; 0.01 s adaptive)")
      ->check(kNonNegativeNumber);
  command
      .add_option("--on-range", args.on_range,
                  "Model 4 leaving its coefficient files' validity range: warn or stop")
      ->check(CLI::IsMember(enumNameList(dynamics::kRangePolicyNames)));
  command
      .add_option("--longitudinal", args.longitudinal, "Tyre longitudinal mode: rolling or slip")
      ->check(CLI::IsMember(enumNameList(dynamics::kLongitudinalModeNames)));
  addStrictOption(command, args.strict);
  command
      .add_option("--max-steps", args.max_steps,
                  "Refuse a run of more steps than this (the estimate is checked before it starts)")
      ->check(kPositiveNumber);
  command
      .add_option("--max-rows", args.max_rows,
                  "Refuse a run of more output rows than this (about 420 bytes of CSV each)")
      ->check(kPositiveNumber);
}

dynamics::SimulationOptions simulationOptions(const ModelArguments& args) {
  dynamics::SimulationOptions o;
  // The option checks admit only the tables' names.
  o.integrator = *enumValue(dynamics::kIntegratorNames, args.integrator);
  o.dt = args.dt;
  o.output_interval = args.output_dt;
  o.range_policy = *enumValue(dynamics::kRangePolicyNames, args.on_range);
  o.longitudinal = *enumValue(dynamics::kLongitudinalModeNames, args.longitudinal);
  o.max_steps = args.max_steps;
  o.max_rows = args.max_rows;
  return o;
}

dynamics::SimulationResult runModel(const VehicleSpec& spec, const dynamics::Maneuver& maneuver,
                                    const std::string& model, const ModelArguments& args,
                                    const dynamics::RowSink& sink,
                                    const dynamics::InputSink& inputs) {
  const dynamics::SimulationOptions options = simulationOptions(args);
  if (model == "linear") {
    if (inputs) throw CommandError("--record-inputs: the linear model is driven by the rack alone");
    return dynamics::simulateLinear(spec, maneuver, options, sink);
  }
  const dynamics::VehicleModelEntry* entry = dynamics::findVehicleModel(model);
  if (!entry) throw CommandError("--model '" + model + "': expected " + modelChoiceText(true));
  std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2> steering;
  if (entry->needs_coefficients) {
    if (args.coeffs.empty())
      throw CommandError("--model " + model +
                         " needs --coeffs PREFIX: " + coefficientSetText(*entry));
    steering = dynamics::loadSteeringFiles(args.coeffs, entry->needs_wheel_path);
  }
  return dynamics::simulate(spec, entry->kind, maneuver, options, steering, sink, inputs);
}

void printWarnings(const std::string& prefix, const dynamics::SimulationResult& result) {
  // std::cerr, as every message of the commands (the tests capture it).
  for (const std::string& warning : result.warnings) std::cerr << prefix << warning << '\n';
  const long kept = static_cast<long>(result.warnings.size());
  if (result.warning_count > kept)
    std::cerr << fmt::format("{}... and {} more like these, {} in all\n", prefix,
                             result.warning_count - kept, result.warning_count);
}

}  // namespace steercal::cli
