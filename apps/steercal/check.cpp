// steercal check --vehicle FILE: read and validate a vehicle file, nothing else.

#include <iostream>
#include <string>

#include "steercal/commands.hpp"
#include "steercal/kinematics/vehicle_file.hpp"

namespace steercal::cli {

void addCheckCommand(CLI::App& app) {
  auto* command = app.add_subcommand("check", "Validate a vehicle file and report every problem");
  auto vehicle = std::make_shared<std::string>();
  command->add_option("--vehicle", *vehicle, "Vehicle file (YAML)")->required();
  command->callback([vehicle] {
    const VehicleSpec spec = loadVehicleFile(*vehicle);
    std::cout << *vehicle << ": ok (" << spec.name
              << "): parsed, validated, and both front corners assemble at design\n";
  });
}

}  // namespace steercal::cli
