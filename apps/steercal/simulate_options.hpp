#pragma once
// The model, integrator and coefficient options shared by simulate, compare and bench.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "steercal/dynamics/vehicle/simulation.hpp"

namespace steercal::cli {

struct ModelArguments {
  std::string model = "1";
  std::string coeffs;  // Model 4: PREFIX of PREFIX_{delta,gamma}_{left,right}.json
  std::string integrator = "rk4";
  double dt = 1e-3;
  double output_dt = 0.0;
  std::string on_range = "warn";
  std::string longitudinal = "rolling";
  bool strict = false;  // a set fitted to another vehicle file is an error
  double max_steps = dynamics::SimulationOptions{}.max_steps;
  double max_rows = dynamics::SimulationOptions{}.max_rows;
};

/// The model names the CLI accepts: the registry's (dynamics/vehicle/model_registry.hpp) and,
/// when asked, "linear".
std::vector<std::string> modelChoices(bool with_linear);
/// Names joined for a help text: `separator` between them, `last` before the last one.
std::string joinedNames(const std::vector<std::string>& names, const std::string& separator,
                        const std::string& last);
/// The files of a model's coefficient set, for a message.
std::string coefficientSetText(const dynamics::VehicleModelEntry& entry);
/// The choices for a help text or a message: "1, 2, 3, 4 or linear".
std::string modelChoiceText(bool with_linear);

void addModelOptions(CLI::App& command, ModelArguments& args);
dynamics::SimulationOptions simulationOptions(const ModelArguments& args);

/// Runs a registered model or "linear"; a model that needs coefficient files reads
/// args.coeffs (a CommandError if missing).
/// With a `sink`, the rows go to it (dynamics::simulate).
dynamics::SimulationResult runModel(const VehicleSpec& spec, const dynamics::Maneuver& maneuver,
                                    const std::string& model, const ModelArguments& args,
                                    const dynamics::RowSink& sink = {},
                                    const dynamics::InputSink& inputs = {});

/// A run's warnings on stderr, each after `prefix`, and the count of those not kept (a run
/// keeps the first SimulationResult::kMaxKeptWarnings).
void printWarnings(const std::string& prefix, const dynamics::SimulationResult& result);

}  // namespace steercal::cli
