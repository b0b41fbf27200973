#include "steercal/dynamics/vehicle/maneuver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "steercal/common/file_bytes.hpp"
#include "steercal/common/linear_table.hpp"
#include "steercal/common/units.hpp"
#include "steercal/common/yaml_input.hpp"

namespace steercal::dynamics {

void InputProfile::evaluate(double t, double& v, double& rate, double& acceleration) const {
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
    case SteeringShape::Linear: {
      const LinearSample s = linearAt(table_times, table_values, t);
      v = s.value;
      rate = s.slope;
      return;
    }
  }
}

double Maneuver::steeringWheelTorque(double t) const {
  double torque = 0.0, rate = 0.0, acceleration = 0.0;
  steering.evaluate(t, torque, rate, acceleration);
  return torque;
}

namespace {

/// A pedal's fraction at t, clamped to [0, 1]; 0 without the pedal.
double pedalAt(const std::optional<InputProfile>& pedal, double t) {
  if (!pedal) return 0.0;
  double b = 0.0, rate = 0.0, acceleration = 0.0;
  pedal->evaluate(t, b, rate, acceleration);
  return std::clamp(b, 0.0, 1.0);
}

}  // namespace

double Maneuver::brakeAt(double t) const {
  return pedalAt(brake, t);
}

double Maneuver::throttleAt(double t) const {
  return pedalAt(throttle, t);
}

double DriverSpec::targetSpeedAt(double t) const {
  if (target_speeds.size() == 1) return target_speeds.front();
  return linearAt(speed_times, target_speeds, t).value;
}

int Maneuver::manualGearAt(double t) const {
  std::size_t k = 0;
  while (k + 1 < manual_gear_times.size() && manual_gear_times[k + 1] <= t) ++k;
  return manual_gears.empty() ? 0 : manual_gears[k];
}

void rackMotion(const Maneuver& maneuver, double gain, double t, double& r, double& rdot,
                double& rddot) {
  maneuver.steering.evaluate(t, r, rdot, rddot);
  steeringToRack(maneuver.steering.input, gain, r, rdot, rddot);
}

void steeringToRack(SteeringInput input, double gain, double& r, double& rdot, double& rddot) {
  if (input != SteeringInput::SteeringWheel) return;
  r *= gain;
  rdot *= gain;
  rddot *= gain;
}

LargestRack largestRack(const Maneuver& maneuver, double gain) {
  const InputProfile& s = maneuver.steering;
  if (maneuver.torqueSteered()) return {};
  const bool wheel = s.input == SteeringInput::SteeringWheel;
  const double scale = wheel ? gain : 1.0;
  const std::string suffix = wheel ? "_deg" : "";
  switch (s.shape) {
    case SteeringShape::RampStep:
      return {std::abs(s.value) * scale, "steering.value" + suffix};
    case SteeringShape::Sine:
      return {std::abs(s.amplitude) * scale, "steering.amplitude" + suffix};
    case SteeringShape::Table:
    case SteeringShape::Linear:
      break;
  }
  // A cubic spline may overshoot its samples: look between them too.
  double largest = 0.0;
  for (std::size_t i = 0; i + 1 < s.table_times.size(); ++i) {
    for (int k = 0; k <= 16; ++k) {
      const double t = s.table_times[i] + (s.table_times[i + 1] - s.table_times[i]) * k / 16.0;
      double r = 0.0, rdot = 0.0, rddot = 0.0;
      s.evaluate(t, r, rdot, rddot);
      largest = std::max(largest, std::abs(r));
    }
  }
  return {largest * scale, "steering.values" + suffix};
}

namespace {

constexpr std::string_view kSchema = "steercal.maneuver/1";

/// A number, or nothing after a problem (reported) or when an optional key is absent.
std::optional<double> numberOf(YamlMap& m, std::string_view key, std::string_view rule_unit,
                               Need need = Need::Required) {
  std::optional<double> x;
  m.read(key, need, "a number in " + std::string(rule_unit),
         [&](const YAML::Node&, const YAML::Node& v, const std::string& field) {
           x = m.toNumber(v, field, rule_unit);
         });
  return x;
}

constexpr std::string_view kTopSpeedReason = "no road car is faster";

/// A number that must be positive; left unset if it is not.
void positive(YamlMap& m, std::string_view key, std::string_view unit, double& out) {
  const auto x = numberOf(m, key, unit);
  if (!x) return;
  if (*x > 0.0) {
    out = *x;
  } else {
    m.fail(key, "a positive number in " + std::string(unit));
  }
}

/// A positive number (or, when `zero_allowed`, zero too) up to a plausible `high`, with the
/// reason for the bound.
void positiveUpTo(YamlMap& m, std::string_view key, std::string_view unit, double high,
                  std::string_view reason, double& out, bool zero_allowed = false) {
  const auto x = numberOf(m, key, unit);
  if (!x) return;
  if ((*x > 0.0 || (zero_allowed && *x == 0.0)) && *x <= high) {
    out = *x;
  } else {
    m.fail(key,
           fmt::format("{} up to {:g} {}: {}",
                       zero_allowed ? "0 (from rest) or a positive number" : "a positive number",
                       high, unit, reason));
  }
}

/// Reports each entry of `times` (the map's key "times") not after the one before; returns
/// whether they all were.
bool timesIncrease(YamlMap& m, const std::vector<double>& times) {
  bool increasing = true;
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] > times[i - 1]) continue;
    m.fail("times", "times strictly increasing", i);
    increasing = false;
  }
  return increasing;
}

/// An input's keys for one shape, under names ending in `suffix`, in `unit` (times `scale`
/// in SI).
void readShape(YamlMap& m, InputProfile& s, std::string_view suffix, const std::string& unit,
               double scale) {
  const auto key = [&](std::string_view name) { return std::string(name) + std::string(suffix); };
  switch (s.shape) {
    case SteeringShape::RampStep: {
      const auto start = numberOf(m, "start", "s"), end = numberOf(m, "end", "s");
      if (start && end) {
        s.start = *start;
        s.end = *end;
        if (!(s.end > s.start)) m.fail("end", "a time after start");
      }
      m.number(key("value"), unit, s.value, Need::Required, scale);
      return;
    }
    case SteeringShape::Sine:
      m.number("start", "s", s.start);
      m.number(key("amplitude"), unit, s.amplitude, Need::Required, scale);
      positive(m, "frequency", "Hz", s.frequency);
      m.number("cycles", "", s.cycles, Need::Optional);
      if (s.cycles < 0.0) m.fail("cycles", "0 or more (0: to the end of the maneuver)");
      return;
    case SteeringShape::Table:
    case SteeringShape::Linear: {
      m.numbers("times", "s", s.table_times, 2);
      std::vector<double> values;
      m.numbers(key("values"), unit, values, 2);
      bool ok = s.table_times.size() >= 2;
      if (ok && !values.empty() && values.size() != s.table_times.size()) {
        m.fail(key("values"), std::to_string(s.table_times.size()) + " entries, one per time");
        ok = false;
      }
      if (!timesIncrease(m, s.table_times)) ok = false;
      if (!ok || values.size() != s.table_times.size()) return;
      for (double& v : values) v *= scale;
      s.table_values = std::move(values);
      if (s.shape == SteeringShape::Table)
        s.table = NaturalCubicSpline(s.table_times, s.table_values);
      return;
    }
  }
}

void readSteering(YamlMap& m, InputProfile& s) {
  const auto input = m.choice("input", kSteeringInputNames);
  const auto shape = m.choice("shape", kSteeringShapeNames);
  if (!input || !shape) {
    // Without the input or the shape the keys that belong are unknown: accept any of them.
    for (const char* k :
         {"start", "end", "value", "value_deg", "value_nm", "amplitude", "amplitude_deg",
          "amplitude_nm", "frequency", "cycles", "times", "values", "values_deg", "values_nm"})
      m.has(k);
    return;
  }
  s.input = *input;
  s.shape = *shape;
  // The steering wheel's angles are in degrees under keys ending in _deg, its torques in
  // N·m under keys ending in _nm, the rack's values in m.
  switch (s.input) {
    case SteeringInput::Rack:
      readShape(m, s, "", "m", 1.0);
      return;
    case SteeringInput::SteeringWheel:
      readShape(m, s, "_deg", "deg", kRadiansPerDegree);
      return;
    case SteeringInput::SteeringWheelTorque:
      readShape(m, s, "_nm", "N·m", 1.0);
      return;
  }
}

/// A pedal's profile (the brake's or the throttle's): a fraction of full travel, 0 to 1.
void readPedal(YamlMap& m, InputProfile& s, const char* pedal) {
  const auto shape = m.choice("shape", kPedalShapeNames);
  if (!shape) {
    for (const char* k : {"start", "end", "value", "times", "values"}) m.has(k);
    return;
  }
  s.shape = *shape;
  readShape(m, s, "", "", 1.0);
  const auto fraction = [](double b) { return b >= 0.0 && b <= 1.0; };
  const std::string rule = std::string("a fraction of full ") + pedal + ", from 0 to 1";
  if (s.shape == SteeringShape::RampStep && !fraction(s.value)) m.fail("value", rule);
  for (std::size_t i = 0; i < s.table_values.size(); ++i)
    if (!fraction(s.table_values[i])) m.fail("values", rule, i);
}

/// `gear: drive | neutral | reverse | manual` (drive when absent), and with manual
/// `manual_gears: {times, gears}`: from each time on, the gear of the same index.
/// A time table's two lists, `times` and `values_key`, at least `min_count` of each, the
/// times increasing; returns whether they pair up, one value (a `noun`) per time.
bool readTimeTable(YamlMap& m, std::string_view values_key, std::string_view unit,
                   std::size_t min_count, std::vector<double>& times, std::vector<double>& values,
                   std::string_view noun) {
  m.numbers("times", "s", times, min_count);
  m.numbers(values_key, unit, values, min_count);
  timesIncrease(m, times);
  if (values.size() == times.size()) return true;
  m.fail(values_key, fmt::format("{} {}, one per time", times.size(), noun));
  return false;
}

void readGear(YamlMap& top, Maneuver& m) {
  if (top.has("gear"))
    if (const auto selector = top.choice("gear", kGearSelectorNames)) m.gear = *selector;
  const Need need = m.gear == GearSelector::Manual ? Need::Required : Need::Optional;
  top.map(
      "manual_gears",
      [&](YamlMap& g) {
        std::vector<double> gears;
        if (!readTimeTable(g, "gears", "", 1, m.manual_gear_times, gears, "gears")) return;
        for (std::size_t i = 0; i < gears.size(); ++i) {
          if (gears[i] != std::round(gears[i]) || gears[i] < -1.0 || gears[i] > 12.0)
            g.fail("gears", "a gear number: 1 first, 0 neutral, -1 reverse", i);
          m.manual_gears.push_back(static_cast<int>(gears[i]));
        }
      },
      need);
  if (m.gear != GearSelector::Manual && !m.manual_gear_times.empty())
    top.fail("manual_gears", "gear: manual with manual_gears");
}

/// `driver: {path: {x, y}, target_speed_kph | target_speed: {times, speeds_kph}, preview_time,
/// steering_lead, steering_bandwidth}`.
void readDriver(YamlMap& m, DriverSpec& d) {
  m.map(
      "path",
      [&](YamlMap& path) {
        path.numbers("x", "m", d.path_x, 2);
        path.numbers("y", "m", d.path_y, 2);
        if (d.path_x.size() != d.path_y.size()) {
          path.fail("y", std::to_string(d.path_x.size()) + " entries, one per x");
          d.path_x.clear();
          return;
        }
        double length = 0.0;
        for (std::size_t i = 0; i < d.path_x.size(); ++i) {
          if (!(std::abs(d.path_x[i]) <= 1e5 && std::abs(d.path_y[i]) <= 1e5))
            path.fail(std::abs(d.path_x[i]) <= 1e5 ? "y" : "x",
                      "a coordinate within 100 km of the start", i);
          if (i == 0) continue;
          const double chord =
              std::hypot(d.path_x[i] - d.path_x[i - 1], d.path_y[i] - d.path_y[i - 1]);
          if (!(chord >= 0.01)) path.fail("x", "each point at least 0.01 m from the one before", i);
          length += chord;
        }
        if (!(length <= 1e5)) path.fail("x", "a path up to 100 km long: the driver searches it");
      },
      Need::Optional);
  constexpr double kTopSpeedKph = 500.0;
  if (m.has("target_speed_kph")) {
    double kph = 0.0;
    positiveUpTo(m, "target_speed_kph", "km/h", kTopSpeedKph, kTopSpeedReason, kph, true);
    d.target_speeds = {kph / 3.6};
  }
  m.map(
      "target_speed",
      [&](YamlMap& speed) {
        std::vector<double> kph;
        if (!readTimeTable(speed, "speeds_kph", "km/h", 2, d.speed_times, kph, "speeds")) return;
        for (std::size_t i = 0; i < kph.size(); ++i)
          if (!(kph[i] >= 0.0 && kph[i] <= kTopSpeedKph))
            speed.fail("speeds_kph", "0 to 500 km/h: " + std::string(kTopSpeedReason), i);
        for (double v : kph) d.target_speeds.push_back(v / 3.6);
      },
      Need::Optional);
  if (m.has("target_speed_kph") && m.has("target_speed"))
    m.fail("target_speed", "at most one of target_speed_kph and target_speed");
  if (m.has("preview_time"))
    positiveUpTo(m, "preview_time", "s", 5.0,
                 "drivers look a fraction of a second to a few seconds ahead", d.preview_time);
  if (m.has("steering_lead")) {
    const auto lead = numberOf(m, "steering_lead", "s");
    if (lead && *lead >= 0.0 && *lead <= 2.0) {
      d.steering_lead = *lead;
    } else if (lead) {
      m.fail("steering_lead", "0 to 2 s: drivers lead by up to a second or so");
    }
  }
  if (m.has("steering_bandwidth"))
    positiveUpTo(m, "steering_bandwidth", "Hz", 20.0, "a driver's arms follow up to a few Hz",
                 d.steering_bandwidth);
}

constexpr double kCourseReach = 1e5;  // m
constexpr std::string_view kCourseReachRule = "a coordinate within 100 km of the start";

/// `course: {iso_3888_1: {entry}}` or `course: {lanes: [{name, start, end, right, left}]}`.
void readCourse(YamlMap& m, CourseSpec& c) {
  m.map(
      "iso_3888_1",
      [&](YamlMap& iso) {
        double entry = 0.0;
        iso.number("entry", "m", entry);
        if (!(std::abs(entry) <= kCourseReach)) iso.fail("entry", kCourseReachRule);
        c.iso_3888_1_entry = entry;
      },
      Need::Optional);
  const auto readLane = [&](YamlMap& lane) {
    LaneSection l;
    lane.text("name", l.name);
    lane.number("start", "m", l.start);
    lane.number("end", "m", l.end);
    lane.number("right", "m", l.right);
    lane.number("left", "m", l.left);
    for (const auto& [key, value] : {std::pair{"start", l.start}, std::pair{"end", l.end},
                                     std::pair{"right", l.right}, std::pair{"left", l.left}})
      if (!(std::abs(value) <= kCourseReach)) lane.fail(key, kCourseReachRule);
    if (!(l.end > l.start)) lane.fail("end", "an x after start");
    if (!(l.left > l.right)) lane.fail("left", "a y to the left of (greater than) right");
    if (!c.lanes.empty() && !(l.start >= c.lanes.back().end))
      lane.fail("start", "at or after the end of the section before: sections in driving order");
    c.lanes.push_back(l);
  };
  constexpr std::string_view kLanesRule = "a list of one or more lane sections, each a map";
  m.read("lanes", Need::Optional, kLanesRule,
         [&](const YAML::Node&, const YAML::Node& v, const std::string& field) {
           if (!v.IsSequence() || v.size() == 0 || v.size() > 1000) {
             m.reader().fail(v.Mark(), field, describeYaml(v), kLanesRule);
             return;
           }
           for (std::size_t i = 0; i < v.size(); ++i) {
             const std::string name = fmt::format("{}[{}]", field, i);
             if (!v[i].IsMap()) {
               m.reader().fail(v[i].Mark(), name, describeYaml(v[i]), "a map");
               continue;
             }
             YamlMap lane(m.reader(), v[i], name, v[i].Mark());
             readLane(lane);
             lane.rejectUnknownKeys();
           }
         });
  if (m.has("iso_3888_1") == m.has("lanes"))
    m.fail("lanes", "exactly one of iso_3888_1 (the standard's lanes) and lanes");
}

Maneuver readManeuver(YamlReader& reader, const YAML::Node& root, const std::string& source) {
  Maneuver m;
  m.source = source;
  if (!root.IsMap()) {
    reader.fail(root.IsDefined() && !root.IsNull() ? root.Mark() : YAML::Mark(), "document",
                describeYaml(root), "a map with schema: " + std::string(kSchema));
    return m;
  }
  YamlMap top(reader, root, "", root.Mark());
  top.choice("schema", {kSchema});
  top.text("name", m.name, Need::Optional);
  const bool in_mps = top.has("initial_speed"), in_kph = top.has("initial_speed_kph");
  if (in_mps == in_kph) {
    top.fail(in_mps ? "initial_speed_kph" : "initial_speed",
             "exactly one of initial_speed (m/s) and initial_speed_kph (km/h)");
  } else if (in_mps) {
    positiveUpTo(top, "initial_speed", "m/s", 140.0, kTopSpeedReason, m.initial_speed, true);
  } else {
    double kph = 0.0;
    positiveUpTo(top, "initial_speed_kph", "km/h", 500.0, kTopSpeedReason, kph, true);
    m.initial_speed = kph / 3.6;
  }
  positiveUpTo(top, "duration", "s", 1e5,
               "a maneuver lasts seconds to minutes (1e5 s is more than a day)", m.duration);
  top.boolean("speed_hold", m.speed_hold);
  top.map(
      "driver", [&](YamlMap& driver) { readDriver(driver, m.driver.emplace()); }, Need::Optional);
  top.map(
      "course", [&](YamlMap& course) { readCourse(course, m.course.emplace()); }, Need::Optional);
  if (m.driver) {
    // The driver steers by the steering wheel, in angle mode.
    m.steering.input = SteeringInput::SteeringWheel;
    if (top.has("steering"))
      top.fail("steering", "no steering: the driver steers (leave out one of steering and driver)");
    if (m.driver->path_x.empty() && !m.course)
      top.fail("driver", "a driver.path, or a course whose centreline the driver follows");
  } else {
    top.map("steering", [&](YamlMap& steering) { readSteering(steering, m.steering); });
  }
  top.map(
      "brake", [&](YamlMap& brake) { readPedal(brake, m.brake.emplace(), "brake"); },
      Need::Optional);
  top.map(
      "throttle", [&](YamlMap& throttle) { readPedal(throttle, m.throttle.emplace(), "throttle"); },
      Need::Optional);
  readGear(top, m);
  if (m.driverPedals())
    for (const char* pedal : {"throttle", "brake", "speed_hold"})
      if (top.has(pedal) && (std::string_view(pedal) != "speed_hold" || m.speed_hold))
        top.fail(pedal, "none with driver.target_speed: the driver works the pedals");
  top.rejectUnknownKeys();
  return m;
}

}  // namespace

Maneuver parseManeuverText(const std::string& text, const std::string& source_name) {
  InputProblems problems(source_name);
  YamlReader reader(problems);
  const auto root = reader.loadDocument(text);
  if (!root) problems.throwIfAny<ManeuverFileError>();
  Maneuver m = readManeuver(reader, *root, source_name);
  problems.throwIfAny<ManeuverFileError>();
  return m;
}

Maneuver loadManeuverFile(const std::filesystem::path& path) {
  try {
    return parseManeuverText(readFileBytes(path, kMaxTextInputBytes), path.string());
  } catch (const FileReadError& e) {
    throw ManeuverFileError(path.string(), {e.what()});
  }
}

}  // namespace steercal::dynamics
