#pragma once
// Reading vehicle files (YAML, schema `steercal.vehicle/1`). The format is documented in
// docs/vehicle-file.md and exemplified by data/vehicles/reference.yaml.
//
// Every problem found is reported, not just the first: a VehicleFileError carries one line
// per problem, each naming the file, the line, the field, the value and the rule broken.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "steercal/common/input_error.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal {

/// problems(): one line per problem, "FILE:LINE:COL: FIELD: got VALUE; expected RULE".
class VehicleFileError : public InputFileError {
 public:
  VehicleFileError(std::string file, std::vector<std::string> problems)
      : InputFileError("vehicle", std::move(file), std::move(problems)) {}
};

/// Reads, converts to SI, mirrors the right side and validates. Throws VehicleFileError.
VehicleSpec loadVehicleFile(const std::filesystem::path& path);

struct LoadedVehicle {
  VehicleSpec spec;
  std::string sha256;  // of exactly the bytes that were parsed
};

/// As loadVehicleFile, with the SHA-256 of the file for provenance.
LoadedVehicle loadVehicleFileWithDigest(const std::filesystem::path& path);

/// As loadVehicleFile, from text; `source_name` is used in messages in place of a path.
VehicleSpec parseVehicleText(std::string_view yaml_text, const std::string& source_name);

}  // namespace steercal
