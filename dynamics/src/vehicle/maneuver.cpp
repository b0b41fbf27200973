#include "steercal/dynamics/vehicle/maneuver.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "steercal/common/format.hpp"

namespace steercal::dynamics {

void SteeringProfile::evaluate(double t, double& v, double& rate, double& acceleration) const {
  v = rate = acceleration = 0.0;
  switch (shape) {
    case SteeringShape::RampStep:
      if (t <= start) return;
      if (t >= end) {
        v = value;
        return;
      }
      rate = value / (end - start);
      v = rate * (t - start);
      return;
    case SteeringShape::Sine: {
      if (t <= start) return;
      const double omega = 2.0 * std::numbers::pi * frequency, phase = omega * (t - start);
      if (cycles > 0.0 && phase >= 2.0 * std::numbers::pi * cycles) return;
      v = amplitude * std::sin(phase);
      rate = amplitude * omega * std::cos(phase);
      acceleration = -amplitude * omega * omega * std::sin(phase);
      return;
    }
    case SteeringShape::Table:
      if (t <= table_times.front()) {
        v = table_values.front();
        return;
      }
      if (t >= table_times.back()) {
        v = table_values.back();
        return;
      }
      table.evaluate(t, v, rate, acceleration);
      return;
  }
}

void rackMotion(const Maneuver& maneuver, double gain, double t, double& r, double& rdot, double& rddot) {
  maneuver.steering.evaluate(t, r, rdot, rddot);
  if (maneuver.steering.input == SteeringInput::SteeringWheel) {
    r *= gain;
    rdot *= gain;
    rddot *= gain;
  }
}

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

/// A strict reader: every key is known, every value checked, every error located.
class Reader {
 public:
  Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& value,
                         const std::string& expected) const {
    const YAML::Mark mark = node.Mark();
    throw ManeuverFileError(formatted("%s:%d:%d: field '%s' = %s: expected %s", source_.c_str(), mark.line + 1,
                                      mark.column + 1, field.c_str(), value.c_str(), expected.c_str()));
  }

  void onlyKeys(const YAML::Node& map, const std::string& path, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, path, "not a mapping", "a mapping of keys");
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(entry.first, path.empty() ? key : path + "." + key, "(unknown key)", "one of: " + list);
      }
    }
  }

  std::optional<double> number(const YAML::Node& map, const std::string& path, const std::string& key,
                               const std::string& rule, bool required) const {
    const YAML::Node node = map[key];
    const std::string field = path.empty() ? key : path + "." + key;
    if (!node) {
      if (required) fail(map, field, "(missing)", rule);
      return std::nullopt;
    }
    double x = 0.0;
    try {
      x = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, field, "'" + scalarText(node) + "'", rule);
    }
    if (!std::isfinite(x)) fail(node, field, scalarText(node), rule);
    return x;
  }

  double positive(const YAML::Node& map, const std::string& path, const std::string& key, const std::string& unit) const {
    const std::string rule = "a positive number in " + unit;
    const double x = *number(map, path, key, rule, true);
    if (!(x > 0.0)) fail(map[key], path.empty() ? key : path + "." + key, scalarText(map[key]), rule);
    return x;
  }

  std::vector<double> list(const YAML::Node& map, const std::string& path, const std::string& key) const {
    const YAML::Node node = map[key];
    const std::string field = path + "." + key;
    if (!node) fail(map, field, "(missing)", "a list of numbers");
    if (!node.IsSequence() || node.size() < 2) fail(node, field, scalarText(node), "a list of at least two numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < node.size(); ++i) {
      try {
        out.push_back(node[i].as<double>());
      } catch (const YAML::Exception&) {
        fail(node[i], field + "[" + std::to_string(i) + "]", scalarText(node[i]), "a number");
      }
    }
    return out;
  }

  static std::string scalarText(const YAML::Node& node) {
    if (node.IsScalar()) return node.Scalar();
    std::ostringstream out;
    out << node;
    return out.str();
  }

 private:
  std::string source_;
};

}  // namespace

Maneuver parseManeuverText(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ManeuverFileError(formatted("%s:%d:%d: not valid YAML: %s", source_name.c_str(), e.mark.line + 1,
                                      e.mark.column + 1, e.msg.c_str()));
  }
  const Reader reader(source_name);
  reader.onlyKeys(root, "", {"schema", "name", "initial_speed", "initial_speed_kph", "duration", "speed_hold", "steering"});
  Maneuver m;
  m.source = source_name;
  const YAML::Node schema = root["schema"];
  if (!schema || Reader::scalarText(schema) != "steercal.maneuver/1")
    reader.fail(schema ? schema : root, "schema", schema ? Reader::scalarText(schema) : "(missing)", "steercal.maneuver/1");
  if (root["name"]) m.name = Reader::scalarText(root["name"]);
  const bool in_mps = static_cast<bool>(root["initial_speed"]), in_kph = static_cast<bool>(root["initial_speed_kph"]);
  if (in_mps == in_kph)
    reader.fail(root, "initial_speed", in_mps ? "given twice" : "(missing)",
                "exactly one of initial_speed (m/s) and initial_speed_kph (km/h)");
  m.initial_speed = in_mps ? reader.positive(root, "", "initial_speed", "m/s")
                           : reader.positive(root, "", "initial_speed_kph", "km/h") / 3.6;
  m.duration = reader.positive(root, "", "duration", "s");
  if (const YAML::Node hold = root["speed_hold"]) {
    try {
      m.speed_hold = hold.as<bool>();
    } catch (const YAML::Exception&) {
      reader.fail(hold, "speed_hold", Reader::scalarText(hold), "true or false");
    }
  }
  const YAML::Node steering = root["steering"];
  if (!steering) reader.fail(root, "steering", "(missing)", "a steering input mapping");
  SteeringProfile& s = m.steering;
  const YAML::Node input = steering["input"], shape = steering["shape"];
  const std::string input_name = input ? Reader::scalarText(input) : "", shape_name = shape ? Reader::scalarText(shape) : "";
  if (input_name == "rack") s.input = SteeringInput::Rack;
  else if (input_name == "steering_wheel") s.input = SteeringInput::SteeringWheel;
  else reader.fail(input ? input : steering, "steering.input", input ? input_name : "(missing)", "rack or steering_wheel");
  const bool wheel = s.input == SteeringInput::SteeringWheel;
  // Rack values are in m; steering-wheel angles are written in degrees, under keys ending
  // in _deg.
  const std::string suffix = wheel ? "_deg" : "", unit = wheel ? "deg" : "m";
  const double scale = wheel ? kRadPerDeg : 1.0;
  const std::string path = "steering";
  if (shape_name == "ramp_step") {
    s.shape = SteeringShape::RampStep;
    reader.onlyKeys(steering, path, {"input", "shape", "start", "end", "value" + suffix});
    s.start = *reader.number(steering, path, "start", "a time in s", true);
    s.end = *reader.number(steering, path, "end", "a time in s after start", true);
    if (!(s.end > s.start)) reader.fail(steering["end"], "steering.end", Reader::scalarText(steering["end"]), "a time after start");
    s.value = scale * *reader.number(steering, path, "value" + suffix, "the held value in " + unit, true);
  } else if (shape_name == "sine") {
    s.shape = SteeringShape::Sine;
    reader.onlyKeys(steering, path, {"input", "shape", "start", "amplitude" + suffix, "frequency", "cycles"});
    s.start = *reader.number(steering, path, "start", "a time in s", true);
    s.amplitude = scale * *reader.number(steering, path, "amplitude" + suffix, "the amplitude in " + unit, true);
    s.frequency = reader.positive(steering, path, "frequency", "Hz");
    s.cycles = reader.number(steering, path, "cycles", "a number of cycles (0: to the end)", false).value_or(0.0);
    if (s.cycles < 0.0) reader.fail(steering["cycles"], "steering.cycles", Reader::scalarText(steering["cycles"]), "0 or more");
  } else if (shape_name == "table") {
    s.shape = SteeringShape::Table;
    reader.onlyKeys(steering, path, {"input", "shape", "times", "values" + suffix});
    s.table_times = reader.list(steering, path, "times");
    s.table_values = reader.list(steering, path, "values" + suffix);
    if (s.table_values.size() != s.table_times.size())
      reader.fail(steering["values" + suffix], "steering.values" + suffix, std::to_string(s.table_values.size()) + " entries",
                  std::to_string(s.table_times.size()) + " entries, one per time");
    for (std::size_t i = 1; i < s.table_times.size(); ++i)
      if (!(s.table_times[i] > s.table_times[i - 1]))
        reader.fail(steering["times"][i], "steering.times[" + std::to_string(i) + "]", Reader::scalarText(steering["times"][i]),
                    "times strictly increasing");
    for (double& v : s.table_values) v *= scale;
    s.table = NaturalCubicSpline(s.table_times, s.table_values);
  } else {
    reader.fail(shape ? shape : steering, "steering.shape", shape ? shape_name : "(missing)", "ramp_step, sine or table");
  }
  return m;
}

Maneuver loadManeuverFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ManeuverFileError(path.string() + ": cannot open the maneuver file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseManeuverText(text.str(), path.string());
}

}  // namespace steercal::dynamics
