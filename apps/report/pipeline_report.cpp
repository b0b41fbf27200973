#include "report/pipeline_report.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "steercal/common/format.hpp"
#include "steercal/common/version.hpp"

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

Json readJson(const fs::path& path) {
  try {
    return Json::parse(readText(path));
  } catch (const Json::exception& e) {
    throw std::runtime_error("report.html: " + path.string() + " is not valid JSON: " + e.what());
  }
}

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// An SVG file's <svg> element, for inlining (the XML prolog and doctype dropped).
std::string inlineSvg(const fs::path& path) {
  const std::string svg = readText(path);
  const auto start = svg.find("<svg");
  if (start == std::string::npos) throw std::runtime_error("report.html: " + path.string() + " holds no <svg> element");
  return svg.substr(start);
}

std::string commandOf(const std::vector<PipelineStageRecord>& stages, const std::string& name) {
  for (const auto& s : stages)
    if (s.name == name) return "<p class=\"cmd\">Produced by <code>" + escaped(s.command) + "</code></p>\n";
  return "";
}

std::string percent(double fraction) { return formatted("%.2f %%", 100.0 * fraction); }

/// The comparison.json of a validation stage as a table: RMS over peak and steady gain error.
std::string comparisonTable(const fs::path& file, const std::string& label) {
  const Json doc = readJson(file);
  std::string html = "<table><tr><th>model</th><th>channel</th><th>RMS / Model 1 peak</th><th>max error</th><th>steady gain error</th></tr>\n";
  for (const auto& [model, channels] : doc["models"].items())
    for (const auto& [channel, e] : channels.items()) {
      const double steady_ref = e["steady_reference"].get<double>();
      const std::string gain =
          steady_ref != 0.0 ? formatted("%+.1f %%", 100.0 * (e["steady_model"].get<double>() / steady_ref - 1.0)) : "n/a";
      const std::string over = e["rms_over_peak"].is_number() ? percent(e["rms_over_peak"].get<double>()) : "n/a";
      html += "<tr><td>" + escaped(model == "linear" ? "linear" : "Model " + model + (model == "4" ? " (" + label + ")" : "")) +
              "</td><td>" + escaped(channel) + "</td><td>" + over + "</td><td>" + formatted("%.4g", e["max_abs"].get<double>()) +
              "</td><td>" + gain + "</td></tr>\n";
    }
  return html + "</table>\n";
}

}  // namespace

std::string pipelineReportHtml(const PipelineReportInputs& in) {
  const fs::path& d = in.dir;
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>steercal pipeline: " + escaped(in.vehicle_name) +
      "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}table{border-collapse:collapse;"
      "margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}td:first-child,td:nth-child(2)"
      "{text-align:left}.cmd{font-size:90%;color:#444}code{background:#f4f4f4}svg{max-width:100%;height:auto}</style></head><body>\n";
  html += "<h1>steercal pipeline: " + escaped(in.vehicle_name) + "</h1>\n<p>Vehicle file <code>" + escaped(in.vehicle_file.string()) +
          "</code> (SHA-256 <code>" + in.vehicle_sha256 + "</code>), steercal " + kToolVersion +
          formatted(". This run took %.1f s wall (stages that were up to date list the time they took when they ran).</p>\n", in.wall_seconds);

  html += "<h2>Stages</h2>\n<table><tr><th>stage</th><th>what</th><th>status</th><th>seconds</th><th>command</th></tr>\n";
  for (const auto& s : in.stages)
    html += "<tr><td>" + escaped(s.name) + "</td><td>" + escaped(s.purpose) + "</td><td>" + s.status + "</td><td>" +
            formatted("%.2f", s.seconds) + "</td><td style=\"text-align:left\"><code>" + escaped(s.command) + "</code></td></tr>\n";
  html += "</table>\n";

  html += "<h2>Fig. 2: Model 1 and the linear model</h2>\n" + inlineSvg(d / "validation" / "untuned" / "fig2.svg") +
          commandOf(in.stages, "validate-untuned");
  html += "<h2>Fig. 3 before tuning: Models 1–4 (Model 4 with the fitted eq. 20)</h2>\n" +
          inlineSvg(d / "validation" / "untuned" / "fig3.svg") + comparisonTable(d / "validation" / "untuned" / "comparison.json", "eq20") +
          commandOf(in.stages, "validate-untuned");
  html += "<h2>Fig. 3 after tuning: Model 1 and the tuned Model 4</h2>\n" + inlineSvg(d / "validation" / "tuned" / "fig3.svg") +
          comparisonTable(d / "validation" / "tuned" / "comparison.json", "eq20 tuned") + commandOf(in.stages, "validate-tuned");

  const Json tuning = readJson(d / "calibration" / "tuning.json");
  const double before = tuning["training"]["untuned"]["objective"].get<double>(), after = tuning["training"]["tuned"]["objective"].get<double>();
  html += "<h2>Tuning</h2>\n<p>" + escaped(tuning["algorithm"].get<std::string>()) +
          formatted(", %d evaluations, %.1f s: ", tuning["evaluations"].get<int>(), tuning["seconds"].get<double>()) +
          escaped(tuning["termination"].get<std::string>()) +
          formatted(". Objective %.5f → %.5f (%.0f %% of the untuned).</p>\n", before, after, 100.0 * after / before);
  html += "<table><tr><th>parameter</th><th>before</th><th>after</th></tr>\n";
  for (const auto& [name, p] : tuning["parameters"].items())
    html += "<tr><td>" + escaped(name) + formatted("</td><td>%.4g</td><td>%.4g</td></tr>\n", p["before"].get<double>(), p["after"].get<double>());
  html += "</table>\n<table><tr><th>set</th><th>maneuver</th><th>ay</th><th>yaw rate</th><th>roll rate</th><th>roll</th><th>oscillation</th></tr>\n";
  for (const char* set : {"training", "holdout"}) {
    if (!tuning.contains(set)) continue;
    const Json& untuned = tuning[set]["untuned"]["cases"];
    const Json& tuned = tuning[set]["tuned"]["cases"];
    for (std::size_t k = 0; k < untuned.size(); ++k) {
      html += "<tr><td>" + std::string(set == std::string("holdout") ? "held out" : "training") + "</td><td>" +
              escaped(untuned[k]["maneuver"].get<std::string>()) + "</td>";
      for (const char* channel : {"ay_mps2", "yaw_rate_radps", "roll_rate_radps", "roll_rad"})
        html += "<td>" + percent(untuned[k]["rms_over_peak"][channel].get<double>()) + " → " +
                percent(tuned[k]["rms_over_peak"][channel].get<double>()) + "</td>";
      html += formatted("<td>%.2g → %.2g</td></tr>\n", untuned[k]["oscillation"].get<double>(), tuned[k]["oscillation"].get<double>());
    }
  }
  html += "</table>\n" + commandOf(in.stages, "tune");

  const Json crv = readJson(d / "calibration" / "crv.json");
  const Json& c = crv["c"];
  html += "<h2>C_r(V) of eq. 19</h2>\n<p>" + escaped(crv["tendency"].get<std::string>()) +
          formatted(" C_r(V) = %.6g %+.6g·V %+.6g·V² %+.6g·V³ rad/m, V in m/s; residual RMS %.3g rad/m.</p>\n", c[0].get<double>(),
                    c[1].get<double>(), c[2].get<double>(), c[3].get<double>(), crv["cubic_rms_residual"].get<double>());
  html += "<table><tr><th>speed km/h</th><th>best C_r</th><th>cubic</th><th>yaw error without → with</th><th>ay error without → with</th></tr>\n";
  for (const Json& p : crv["points"])
    html += formatted("<tr><td>%g</td><td>%.4g</td><td>%.4g</td><td>", p["speed_kph"].get<double>(), p["cr"].get<double>(),
                      p["cubic_cr"].get<double>()) +
            percent(p["yaw_error_uncorrected"].get<double>()) + " → " + percent(p["yaw_error_corrected"].get<double>()) + "</td><td>" +
            percent(p["ay_error_uncorrected"].get<double>()) + " → " + percent(p["ay_error_corrected"].get<double>()) + "</td></tr>\n";
  html += "</table>\n" + commandOf(in.stages, "crv");
  html += "<h3>Model 4 with eq. 19 and C_r(V) against Model 1</h3>\n" +
          comparisonTable(d / "validation" / "eq19_crv" / "comparison.json", "eq19 + C_r(V)") + commandOf(in.stages, "validate-eq19_crv");

  // Only a table this run's stages vouch for (a bench.json left from another run is not).
  const bool benched = std::any_of(in.stages.begin(), in.stages.end(), [](const PipelineStageRecord& s) { return s.name == "bench"; });
  if (benched) {
    const Json bench = readJson(d / "bench" / "bench.json");
    html += "<h2>Fig. 4: compute time per simulated second</h2>\n<p>" + escaped(bench["machine"].get<std::string>()) +
            formatted(", medians of %d repeats.</p>\n", bench["repeats"].get<int>()) +
            "<table><tr><th>model</th><th>RK4 20 ms</th><th>Euler 7 ms</th><th>RK4 1 ms</th><th>one right-hand side</th></tr>\n";
    for (const Json& m : bench["models"]) {
      const Json& s = m["seconds_per_simulated_second"];
      const double rhs = m["rhs_microseconds"].get<double>();
      html += "<tr><td>" + escaped(m["model"].get<std::string>()) +
              formatted("</td><td>%.3f ms</td><td>%.3f ms</td><td>%.3f ms</td><td>", 1e3 * s["rk4_20ms"].get<double>(),
                        1e3 * s["euler_7ms"].get<double>(), 1e3 * s["rk4_1ms"].get<double>()) +
              (rhs > 0.0 ? formatted("%.2f µs", rhs) : std::string("—")) + "</td></tr>\n";
    }
    if (bench.contains("simbody_model1"))
      html += formatted("<tr><td>Simbody, Model 1</td><td>%.3f ms</td><td>—</td><td>—</td><td>%.2f µs</td></tr>\n",
                        1e3 * bench["simbody_model1"]["seconds_per_simulated_second"].get<double>(),
                        bench["simbody_model1"]["rhs_microseconds"].get<double>());
    html += "</table>\n" + commandOf(in.stages, "bench");
  }
  html += "<p>Every other output of the stages is under <code>" + escaped(d.string()) +
          "</code>: the sweep and its report, the coefficient files (each records its fit and calibration), the run CSVs, "
          "and the Markdown and JSON of each table above.</p>\n</body></html>\n";
  return html;
}

}  // namespace steercal::report
