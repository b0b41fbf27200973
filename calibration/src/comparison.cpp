#include "steercal/calibration/comparison.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace steercal::calibration {

double sampleAt(const std::vector<double>& t, const std::vector<double>& v, double at) {
  if (at <= t.front()) return v.front();
  if (at >= t.back()) return v.back();
  const auto above = std::upper_bound(t.begin(), t.end(), at);
  const auto i = static_cast<std::size_t>(above - t.begin());
  const double w = (at - t[i - 1]) / (t[i] - t[i - 1]);
  return (1.0 - w) * v[i - 1] + w * v[i];
}

Comparison compareRuns(const std::map<std::string, dynamics::SimulationResult>& runs,
                       const std::string& reference) {
  Comparison c;
  c.reference = reference;
  const dynamics::SimulationResult& ref = runs.at(reference);
  const std::vector<double> t_ref = ref.column("t_s");
  const double steady_from = 0.8 * t_ref.back();
  for (const auto& [model, run] : runs) {
    if (model == reference) continue;
    const std::vector<double> t = run.column("t_s");
    for (const char* channel : kComparedChannels) {
      const std::vector<double> v_ref = ref.column(channel), v = run.column(channel);
      ChannelComparison e;
      e.channel = channel;
      int steady_count = 0;
      for (std::size_t i = 0; i < t_ref.size(); ++i) {
        const double d = sampleAt(t, v, t_ref[i]) - v_ref[i];
        e.rms += d * d;
        e.max_abs = std::max(e.max_abs, std::abs(d));
        e.reference_peak = std::max(e.reference_peak, std::abs(v_ref[i]));
        if (t_ref[i] >= steady_from) {
          e.steady_model += sampleAt(t, v, t_ref[i]);
          e.steady_reference += v_ref[i];
          ++steady_count;
        }
      }
      e.rms = std::sqrt(e.rms / static_cast<double>(t_ref.size()));
      e.steady_model /= steady_count;
      e.steady_reference /= steady_count;
      c.models[model].push_back(e);
    }
  }
  return c;
}

std::string comparisonMarkdown(const Comparison& comparison, const std::string& title) {
  std::string md = "# " + title + ": errors against " +
                   (comparison.reference == "linear" ? std::string("the linear model")
                                                     : "Model " + comparison.reference) +
                   "\n\nRMS and largest error over the run, also as % of the reference's peak; "
                   "steady state is the mean over "
                   "the last 20 % of the run.\n\n| model | channel | RMS | RMS / peak | max error "
                   "| steady: model | steady: "
                   "reference | steady gain error |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [model, channels] : comparison.models)
    for (const ChannelComparison& e : channels) {
      // A reference that does not have the channel (the linear model's roll) gives no ratio.
      const std::string over_peak = e.reference_peak > 0.0
                                        ? fmt::format("{:.2f} %", 100.0 * e.rms / e.reference_peak)
                                        : "n/a";
      const std::string gain =
          e.steady_reference != 0.0
              ? fmt::format("{:+.1f} %", 100.0 * (e.steady_model / e.steady_reference - 1.0))
              : "n/a";
      md += fmt::format("| {} | {} | {:.4g} | {} | {:.4g} | {:.4g} | {:.4g} | {} |\n",
                        model.c_str(), e.channel.c_str(), e.rms, over_peak.c_str(), e.max_abs,
                        e.steady_model, e.steady_reference, gain.c_str());
    }
  return md;
}

}  // namespace steercal::calibration
