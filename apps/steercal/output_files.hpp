#pragma once
// The names of the files the commands write, and where the pipeline puts each stage's
// outputs under its directory. The commands, the pipeline's stages and its report all take
// their file names from here.

#include <filesystem>
#include <string>
#include <vector>

namespace steercal::cli {

// compare, in its --out directory (besides run_<model>.csv and the figures' .gp scripts).
inline constexpr const char* kComparisonJson = "comparison.json";
inline constexpr const char* kComparisonMarkdown = "comparison.md";
inline constexpr const char* kFig2 = "fig2";  // stems: FIG.gp renders FIG.svg
inline constexpr const char* kFig3 = "fig3";
// crv and tune, in their --report directory.
inline constexpr const char* kCrvJson = "crv.json";
inline constexpr const char* kCrvMarkdown = "crv.md";
inline constexpr const char* kTuningJson = "tuning.json";
inline constexpr const char* kTuningMarkdown = "tuning.md";
inline constexpr const char* kTuningLog = "tuning.log";
// bench, in its --out directory.
inline constexpr const char* kBenchJson = "bench.json";
inline constexpr const char* kBenchMarkdown = "bench.md";

/// Checks, before any work, that `dir` (given as `option`) can hold a command's outputs: it
/// is a directory, or its nearest existing ancestor is one. Throws CommandError naming the
/// option and the path in the way, so that no model runs only to fail at its output.
void checkOutputDirectory(const std::string& option, const std::filesystem::path& dir);

/// A coefficient set's four files: PREFIX_{delta,gamma}_{left,right}.json.
std::vector<std::filesystem::path> coefficientFiles(const std::filesystem::path& prefix);
/// The wheel path's files of a Model 4k set, PREFIX_wc_{x,y,z}_{left,right}.json.
std::vector<std::filesystem::path> wheelPathFiles(const std::filesystem::path& prefix);

/// One validation stage's directory (`compare --out`) and what the pipeline reads from it.
struct ValidationFiles {
  std::filesystem::path dir, comparison_json, fig2_svg, fig3_svg;
};

/// Every path of a pipeline run under its directory.
struct PipelineFiles {
  std::filesystem::path dir;
  std::filesystem::path state_json;  // pipeline.json
  std::filesystem::path sweep_csv, sweep_json, sweep_report;
  std::filesystem::path coefficients, fit_report;  // the fits' prefixes and reports
  std::filesystem::path calibration;               // crv's and tune's --report
  std::filesystem::path crv_json, crv_md, tuning_json, tuning_md, tuning_log;
  std::filesystem::path bench, bench_json;  // bench's --out
  std::filesystem::path report_html;

  /// The coefficient set `name` (eq19, eq20_tuned, …) as a prefix for --coeffs and --out.
  std::filesystem::path coefficientPrefix(const std::string& name) const;
  /// The validation stage `name` (untuned, tuned, eq19_crv).
  ValidationFiles validation(const std::string& name) const;
};

PipelineFiles pipelineFiles(const std::filesystem::path& dir);

}  // namespace steercal::cli
