#pragma once
// report.html of `steercal pipeline`: one self-contained page (figures inlined as SVG) with
// the paper's Fig. 2 and Fig. 3 before and after tuning, the error tables, C_r(V), the
// tuning and the Fig. 4 timing table, each with the command that produced it.

#include <filesystem>
#include <string>
#include <vector>

namespace steercal::report {

struct PipelineStageRecord {
  std::string name, purpose, command;
  std::string status;  // "ran" or "up to date"
  double seconds = 0.0;
};

struct PipelineReportInputs {
  std::filesystem::path dir, vehicle_file;
  std::string vehicle_sha256, vehicle_name;
  std::vector<PipelineStageRecord> stages;
  double wall_seconds = 0.0;
};

/// Reads the stages' JSON outputs and figures under `dir`. Throws std::runtime_error naming a
/// missing or unreadable file.
std::string pipelineReportHtml(const PipelineReportInputs& inputs);

}  // namespace steercal::report
