#include "steercal/output_files.hpp"

#include "steercal/commands.hpp"
#include "steercal/dynamics/vehicle/steering_files.hpp"

namespace steercal::cli {

namespace fs = std::filesystem;

void checkOutputDirectory(const std::string& option, const fs::path& dir) {
  std::error_code error;
  fs::path existing = fs::absolute(dir, error);
  while (!existing.empty() && !fs::exists(fs::status(existing, error)) &&
         existing != existing.parent_path())
    existing = existing.parent_path();
  if (fs::is_directory(fs::status(existing, error))) return;
  throw CommandError(option + " '" + dir.string() + "': '" + existing.string() +
                     "' is not a directory, so the output directory cannot be made there");
}

std::vector<fs::path> coefficientFiles(const fs::path& prefix) {
  std::vector<fs::path> files;
  for (const char* side : {"left", "right"})
    for (const char* target : {"delta", "gamma"})
      files.push_back(fs::path(prefix.string() + "_" + target + "_" + side + ".json"));
  return files;
}

std::vector<fs::path> wheelPathFiles(const fs::path& prefix) {
  const auto names = dynamics::wheelPathFileNames(prefix);
  return {names.begin(), names.end()};
}

fs::path PipelineFiles::coefficientPrefix(const std::string& name) const {
  return coefficients / name;
}

ValidationFiles PipelineFiles::validation(const std::string& name) const {
  const fs::path out = dir / "validation" / name;
  return {out, out / kComparisonJson, out / (std::string(kFig2) + ".svg"),
          out / (std::string(kFig3) + ".svg")};
}

PipelineFiles pipelineFiles(const fs::path& dir) {
  PipelineFiles f;
  f.dir = dir;
  f.state_json = dir / "pipeline.json";
  f.sweep_csv = dir / "sweep.csv";
  f.sweep_json = dir / "sweep.json";  // the sweep's sidecar, beside its table
  f.sweep_report = dir / "report";
  f.coefficients = dir / "coefficients";
  f.fit_report = dir / "report" / "fit";
  f.calibration = dir / "calibration";
  f.crv_json = f.calibration / kCrvJson;
  f.crv_md = f.calibration / kCrvMarkdown;
  f.tuning_json = f.calibration / kTuningJson;
  f.tuning_md = f.calibration / kTuningMarkdown;
  f.tuning_log = f.calibration / kTuningLog;
  f.bench = dir / "bench";
  f.bench_json = f.bench / kBenchJson;
  f.report_html = dir / "report.html";
  return f;
}

}  // namespace steercal::cli
