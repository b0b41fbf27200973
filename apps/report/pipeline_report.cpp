#include "report/pipeline_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "steercal/bench_file.hpp"
#include "steercal/calibration/comparison_file.hpp"
#include "steercal/calibration/crv_file.hpp"
#include "steercal/calibration/tuning_file.hpp"
#include "steercal/common/version.hpp"
#include "steercal/output_files.hpp"

namespace steercal::report {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("report.html: cannot read " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A stage's JSON output as its typed record.
template <class Record>
Record readRecord(const fs::path& path) {
  try {
    return Json::parse(readText(path)).get<Record>();
  } catch (const Json::exception& e) {
    throw std::runtime_error("report.html: " + path.string() +
                             " is not valid JSON of its kind: " + e.what());
  }
}

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// An SVG file's <svg> element, for inlining (the XML prolog and doctype dropped).
std::string inlineSvg(const fs::path& path) {
  const std::string svg = readText(path);
  const auto start = svg.find("<svg");
  if (start == std::string::npos)
    throw std::runtime_error("report.html: " + path.string() + " holds no <svg> element");
  return svg.substr(start);
}

std::string commandOf(const std::vector<PipelineStageRecord>& stages, const std::string& name) {
  for (const auto& s : stages)
    if (s.name == name)
      return "<p class=\"cmd\">Produced by <code>" + escaped(s.command) + "</code></p>\n";
  return "";
}

std::string percent(double fraction) {
  return fmt::format("{:.2f} %", 100.0 * fraction);
}

/// A channel's steady state over the reference's, less one; none where the reference's is 0.
std::optional<double> steadyGainError(const calibration::ChannelErrorRecord& e) {
  if (e.steady_reference == 0.0) return std::nullopt;
  return e.steady_model / e.steady_reference - 1.0;
}

/// The comparison.json of a validation stage as a table: RMS over peak and steady gain error.
std::string comparisonTable(const fs::path& file, const std::string& label) {
  const auto doc = readRecord<calibration::ComparisonFile>(file);
  std::string html =
      "<table><tr><th>model</th><th>channel</th><th>RMS / Model 1 peak</th><th>max "
      "error</th><th>steady gain error</th></tr>\n";
  for (const auto& [model, channels] : doc.models)
    for (const auto& [channel, e] : channels) {
      const auto gain_error = steadyGainError(e);
      const std::string gain =
          gain_error ? fmt::format("{:+.1f} %", 100.0 * *gain_error) : std::string("n/a");
      const std::string over = e.rms_over_peak ? percent(*e.rms_over_peak) : "n/a";
      html +=
          "<tr><td>" +
          escaped(model == "linear" ? "linear"
                                    : "Model " + model + (model == "4" ? " (" + label + ")" : "")) +
          "</td><td>" + escaped(channel) + "</td><td>" + over + "</td><td>" +
          fmt::format("{:.4g}", e.max_abs) + "</td><td>" + gain + "</td></tr>\n";
    }
  return html + "</table>\n";
}

/// An evaluation's objective; NaN (printed as such) when one of its runs failed.
double objectiveOf(const calibration::TuningEvaluationRecord& e) {
  return e.objective.value_or(std::numeric_limits<double>::quiet_NaN());
}

/// One set's rows of the tuning table: each maneuver's errors untuned → tuned.
std::string tuningRows(const std::string& set, const calibration::TuningSetRecord& record) {
  std::string html;
  for (std::size_t k = 0; k < record.untuned.cases.size(); ++k) {
    const calibration::TuningCaseRecord& before = record.untuned.cases[k];
    const calibration::TuningCaseRecord& after = record.tuned.cases[k];
    html += "<tr><td>" + set + "</td><td>" + escaped(before.maneuver) + "</td>";
    if (before.failed || after.failed) {
      html += "<td colspan=\"5\">run failed: " +
              escaped(before.failed ? *before.failed : *after.failed) + "</td></tr>\n";
      continue;
    }
    for (const char* channel : calibration::kTunedChannels)
      html += "<td>" + percent(before.rms_over_peak.at(channel)) + " → " +
              percent(after.rms_over_peak.at(channel)) + "</td>";
    html += fmt::format("<td>{:.2g} → {:.2g}</td></tr>\n", before.oscillation, after.oscillation);
  }
  return html;
}

/// Steady state of `channel` of `model` over Model 1's, less one; none without a reference.
std::optional<double> steadyGainError(const calibration::ComparisonFile& doc,
                                      const std::string& model, const std::string& channel) {
  const auto m = doc.models.find(model);
  if (m == doc.models.end() || !m->second.count(channel)) return std::nullopt;
  return steadyGainError(m->second.at(channel));
}

/// Whether the paper's Model 4 oversteers or understeers against Model 1, from the steady
/// yaw rate each reaches on the same steering input, and what Model 4k changes.
std::string steerTendencySentence(const calibration::ComparisonFile& doc) {
  const auto m4 = steadyGainError(doc, "4", "yaw_rate_radps");
  const auto m4k = steadyGainError(doc, "4k", "yaw_rate_radps");
  if (!m4 || !m4k) return "";
  const auto ay = steadyGainError(doc, "4", "ay_mps2");
  const auto change = [](double e) {
    return fmt::format("{:.1f} % {}", 100.0 * std::abs(e), e < 0.0 ? "lower" : "higher");
  };
  return fmt::format(
      "<p><b>On {}, the paper's Model 4 {} against Model 1</b>: on the same steering input its "
      "steady yaw rate is {}{}. Model 4k, whose wheels follow the double wishbone's own path, "
      "reaches Model 1's within {:+.2f} %.</p>\n",
      escaped(fs::path(doc.maneuver).filename().string()), *m4 < 0.0 ? "understeers" : "oversteers",
      change(*m4), ay ? " and its lateral acceleration " + change(*ay) : "", 100.0 * *m4k);
}

/// The section of the pipeline's Fig. 3: Models 1, 4 (fitted and tuned) and 4k on the
/// reference maneuver, with each validate-4k stage's table.
std::string model4kSection(const std::vector<PipelineStageRecord>& stages,
                           const cli::PipelineFiles& files) {
  std::string html =
      "<h2>Fig. 3: Model 1, the paper's Model 4 fitted and tuned, and Model 4k</h2>\n";
  bool first = true;
  for (const PipelineStageRecord& stage : stages) {
    if (stage.name.rfind("validate-4k-", 0) != 0) continue;
    const cli::ValidationFiles v =
        files.validation(stage.name.substr(std::string("validate-").size()));
    const auto doc = readRecord<calibration::ComparisonFile>(v.comparison_json);
    if (first) html += steerTendencySentence(doc) + inlineSvg(v.fig3_svg);
    html += "<h3>" + escaped(fs::path(doc.maneuver).filename().string()) + "</h3>\n" +
            comparisonTable(v.comparison_json, "eq20") + commandOf(stages, stage.name);
    first = false;
  }
  return first ? "" : html;
}

}  // namespace

std::string pipelineReportHtml(const PipelineReportInputs& in) {
  const fs::path& d = in.dir;
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>steercal "
      "pipeline: " +
      escaped(in.vehicle_name) +
      "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em "
      "auto;line-height:1.4}table{border-collapse:collapse;"
      "margin:1em 0}td,th{border:1px solid #bbb;padding:3px "
      "8px;text-align:right}th{background:#eee}td:first-child,td:nth-child(2)"
      "{text-align:left}.cmd{font-size:90%;color:#444}code{background:#f4f4f4}svg{max-width:100%;"
      "height:auto}</style></head><body>\n";
  html += "<h1>steercal pipeline: " + escaped(in.vehicle_name) + "</h1>\n<p>Vehicle file <code>" +
          escaped(in.vehicle_file.string()) + "</code> (SHA-256 <code>" + in.vehicle_sha256 +
          "</code>), steercal " + kToolVersion +
          fmt::format(
              ". This run took {:.1f} s wall (stages that were up to date list the time they took "
              "when they ran).</p>\n",
              in.wall_seconds);

  html +=
      "<h2>Stages</h2>\n<table><tr><th>stage</th><th>what</th><th>status</th><th>seconds</"
      "th><th>command</th></tr>\n";
  for (const auto& s : in.stages)
    html += "<tr><td>" + escaped(s.name) + "</td><td>" + escaped(s.purpose) + "</td><td>" +
            s.status + "</td><td>" + fmt::format("{:.2f}", s.seconds) +
            "</td><td style=\"text-align:left\"><code>" + escaped(s.command) +
            "</code></td></tr>\n";
  html += "</table>\n";

  const cli::PipelineFiles files = cli::pipelineFiles(d);
  const cli::ValidationFiles untuned = files.validation("untuned"),
                             tuned = files.validation("tuned"),
                             eq19_crv = files.validation("eq19_crv");
  html += "<h2>Fig. 2: Model 1 and the linear model</h2>\n" + inlineSvg(untuned.fig2_svg) +
          commandOf(in.stages, "validate-untuned");
  html += "<h2>Fig. 3 before tuning: Models 1–4 (Model 4 with the fitted eq. 20)</h2>\n" +
          inlineSvg(untuned.fig3_svg) + comparisonTable(untuned.comparison_json, "eq20") +
          commandOf(in.stages, "validate-untuned");
  html += "<h2>Fig. 3 after tuning: Model 1 and the tuned Model 4</h2>\n" +
          inlineSvg(tuned.fig3_svg) + comparisonTable(tuned.comparison_json, "eq20 tuned") +
          commandOf(in.stages, "validate-tuned");

  html += model4kSection(in.stages, files);

  const auto tuning = readRecord<calibration::TuningFile>(files.tuning_json);
  const double before = objectiveOf(tuning.training.untuned),
               after = objectiveOf(tuning.training.tuned);
  html += "<h2>Tuning</h2>\n<p>" + escaped(tuning.algorithm) +
          fmt::format(", {} evaluations, {:.1f} s: ", tuning.evaluations, tuning.seconds) +
          escaped(tuning.termination) +
          fmt::format(". Objective {:.5f} → {:.5f} ({:.0f} % of the untuned).</p>\n", before, after,
                      100.0 * after / before);
  html += "<table><tr><th>parameter</th><th>before</th><th>after</th></tr>\n";
  for (const auto& [name, p] : tuning.parameters)
    html += "<tr><td>" + escaped(name) +
            fmt::format("</td><td>{:.4g}</td><td>{:.4g}</td></tr>\n", p.before, p.after);
  html +=
      "</table>\n<p>Constrained: the tuned set's ay and yaw-rate errors are no larger than "
      "the untuned set's on every training and held-out maneuver.";
  const auto listed = [](const std::vector<std::string>& items) {
    std::string text;
    for (const std::string& item : items) text += (text.empty() ? "" : "; ") + escaped(item);
    return text;
  };
  html += tuning.on_bounds.empty() ? std::string(" No parameter ended on a bound.")
                                   : " On a bound: " + listed(tuning.on_bounds) + ".";
  html += tuning.active_constraints.empty()
              ? std::string(" No constraint held it back.</p>\n")
              : " Held back by the constraints on " + listed(tuning.active_constraints) + ".</p>\n";
  html +=
      "<table><tr><th>set</th><th>maneuver</th><th>ay</th><th>yaw rate</th><th>roll "
      "rate</th><th>roll</th><th>oscillation</th></tr>\n";
  html += tuningRows("training", tuning.training);
  if (tuning.holdout) html += tuningRows("held out", *tuning.holdout);
  html += "</table>\n" + commandOf(in.stages, "tune");

  const auto crv = readRecord<calibration::CrvFile>(files.crv_json);
  const auto& c = crv.c;
  html +=
      "<h2>C_r(V) of eq. 19</h2>\n<p>" + escaped(crv.tendency) +
      fmt::format(
          " C_r(V) = {:.6g} {:+.6g}·V {:+.6g}·V² {:+.6g}·V³ rad/m, V in m/s; residual RMS {:.3g} "
          "rad/m.</p>\n",
          c[0], c[1], c[2], c[3], crv.cubic_rms_residual);
  html +=
      "<table><tr><th>speed km/h</th><th>best C_r</th><th>cubic</th><th>yaw error without → "
      "with</th><th>ay error without → with</th></tr>\n";
  for (const calibration::CrvPointRecord& p : crv.points)
    html += fmt::format("<tr><td>{:g}</td><td>{:.4g}</td><td>{:.4g}</td><td>", p.speed_kph, p.cr,
                        p.cubic_cr) +
            percent(p.yaw_error_uncorrected) + " → " + percent(p.yaw_error_corrected) +
            "</td><td>" + percent(p.ay_error_uncorrected) + " → " + percent(p.ay_error_corrected) +
            "</td></tr>\n";
  html += "</table>\n" + commandOf(in.stages, "crv");
  html += "<h3>Model 4 with eq. 19 and C_r(V) against Model 1</h3>\n" +
          comparisonTable(eq19_crv.comparison_json, "eq19 + C_r(V)") +
          commandOf(in.stages, "validate-eq19_crv");

  // Only a table this run's stages vouch for (a bench.json left from another run is not).
  const bool benched = std::any_of(in.stages.begin(), in.stages.end(),
                                   [](const PipelineStageRecord& s) { return s.name == "bench"; });
  if (benched) {
    const auto bench = readRecord<cli::BenchFile>(files.bench_json);
    html += "<h2>Fig. 4: compute time per simulated second</h2>\n<p>" + escaped(bench.machine) +
            fmt::format(", medians of {} repeats.</p>\n", bench.repeats) +
            "<table><tr><th>model</th><th>RK4 20 ms</th><th>Euler 7 ms</th><th>RK4 1 "
            "ms</th><th>one right-hand side</th></tr>\n";
    for (const cli::BenchModelRecord& m : bench.models) {
      const cli::BenchSchemesRecord& s = m.seconds_per_simulated_second;
      html += "<tr><td>" + escaped(m.model) +
              fmt::format("</td><td>{:.3f} ms</td><td>{:.3f} ms</td><td>{:.3f} ms</td><td>",
                          1e3 * s.rk4_20ms, 1e3 * s.euler_7ms, 1e3 * s.rk4_1ms) +
              (m.rhs_microseconds > 0.0 ? fmt::format("{:.2f} µs", m.rhs_microseconds)
                                        : std::string("—")) +
              "</td></tr>\n";
    }
    if (bench.simbody_model1)
      html += fmt::format(
          "<tr><td>Simbody, Model 1</td><td>{:.3f} ms</td><td>—</td><td>—</td><td>{:.2f} "
          "µs</td></tr>\n",
          1e3 * bench.simbody_model1->seconds_per_simulated_second,
          bench.simbody_model1->rhs_microseconds);
    html += "</table>\n" + commandOf(in.stages, "bench");
  }
  html += "<p>Every other output of the stages is under <code>" + escaped(d.string()) +
          "</code>: the sweep and its report, the coefficient files (each records its fit and "
          "calibration), the run CSVs, "
          "and the Markdown and JSON of each table above.</p>\n</body></html>\n";
  return html;
}

}  // namespace steercal::report
