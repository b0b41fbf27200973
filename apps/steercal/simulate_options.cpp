#include "steercal/simulate_options.hpp"

#include "steercal/commands.hpp"
#include "steercal/dynamics/vehicle/linear_model.hpp"
#include "steercal/dynamics/vehicle/steering_files.hpp"

namespace steercal::cli {

void addModelOptions(CLI::App& command, ModelArguments& args) {
  command.add_option("--coeffs", args.coeffs,
                     "Model 4: coefficient-file prefix P of P_{delta,gamma}_{left,right}.json (as `steercal fit --side both` writes)");
  command.add_option("--integrator", args.integrator, "euler, semi-euler, rk4 or adaptive")
      ->check(CLI::IsMember(enumNameList(dynamics::kIntegratorNames)));
  command.add_option("--dt", args.dt, "Fixed step, s (the adaptive method's first step)")->check(CLI::PositiveNumber);
  command.add_option("--output-dt", args.output_dt, "Output interval, s (default: every step; 0.01 s adaptive)")
      ->check(CLI::NonNegativeNumber);
  command.add_option("--on-range", args.on_range, "Model 4 leaving its coefficient files' validity range: warn or stop")
      ->check(CLI::IsMember(enumNameList(dynamics::kRangePolicyNames)));
  command.add_option("--longitudinal", args.longitudinal, "Tyre longitudinal mode: rolling or slip")
      ->check(CLI::IsMember(enumNameList(dynamics::kLongitudinalModeNames)));
}

dynamics::SimulationOptions simulationOptions(const ModelArguments& args) {
  dynamics::SimulationOptions o;
  // The option checks admit only the tables' names.
  o.integrator = *enumValue(dynamics::kIntegratorNames, args.integrator);
  o.dt = args.dt;
  o.output_interval = args.output_dt;
  o.range_policy = *enumValue(dynamics::kRangePolicyNames, args.on_range);
  o.longitudinal = *enumValue(dynamics::kLongitudinalModeNames, args.longitudinal);
  return o;
}

dynamics::SimulationResult runModel(const VehicleSpec& spec, const dynamics::Maneuver& maneuver, const std::string& model,
                                    const ModelArguments& args) {
  const dynamics::SimulationOptions options = simulationOptions(args);
  if (model == "linear") return dynamics::simulateLinear(spec, maneuver, options);
  const dynamics::VehicleModelKind kind = model == "1"   ? dynamics::VehicleModelKind::Model1
                                          : model == "2" ? dynamics::VehicleModelKind::Model2
                                          : model == "3" ? dynamics::VehicleModelKind::Model3
                                          : model == "4" ? dynamics::VehicleModelKind::Model4
                                                         : throw CommandError("--model '" + model + "': expected 1, 2, 3, 4 or linear");
  std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2> steering;
  if (kind == dynamics::VehicleModelKind::Model4) {
    if (args.coeffs.empty())
      throw CommandError("--model 4 needs --coeffs PREFIX: the steering and camber functions PREFIX_{delta,gamma}_{left,right}.json");
    steering = dynamics::loadSteeringFiles(args.coeffs);
  }
  return dynamics::simulate(spec, kind, maneuver, options, steering);
}

}  // namespace steercal::cli
