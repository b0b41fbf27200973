#pragma once
// The model, integrator and coefficient options shared by simulate, compare and bench.

#include <CLI/CLI.hpp>
#include <string>

#include "steercal/dynamics/vehicle/simulation.hpp"

namespace steercal::cli {

struct ModelArguments {
  std::string model = "1";
  std::string coeffs;                // Model 4: PREFIX of PREFIX_{delta,gamma}_{left,right}.json
  std::string integrator = "rk4";
  double dt = 1e-3;
  double output_dt = 0.0;
  std::string on_range = "warn";
  std::string longitudinal = "rolling";
};

void addModelOptions(CLI::App& command, ModelArguments& args);
dynamics::SimulationOptions simulationOptions(const ModelArguments& args);

/// Runs "1".."4" or "linear"; Model 4 reads args.coeffs (a CommandError if missing).
dynamics::SimulationResult runModel(const VehicleSpec& spec, const dynamics::Maneuver& maneuver, const std::string& model,
                                    const ModelArguments& args);

}  // namespace steercal::cli
