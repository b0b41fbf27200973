#include "steercal/fit/coefficient_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>

#include "steercal/common/atomic_file.hpp"
#include "steercal/common/json_input.hpp"
#include "steercal/common/units.hpp"

namespace steercal::fit {
namespace {

using Json = nlohmann::ordered_json;

Json rangeJson(const Range& r) {
  return Json::array({r.min, r.max});
}
Json axisJson(const SweepAxis& a) {
  return {{"min", a.min}, {"max", a.max}, {"count", a.count}};
}

const char* variableNote(char variable) {
  switch (variable) {
    case 'z':
      return "m: vertical travel of the LCA ball joint LCA_U from design, chassis frame, + bump";
    case 'r':
      return "m: rack displacement from centre, + to the left";
    case 'p':
      return "rad: chassis roll angle phi";
    default:
      return "m/s: vehicle speed V (eq19 correction term)";
  }
}

std::string outputNote(Target target) {
  switch (target) {
    case Target::Delta:
      return "rad: steer angle delta, + left";
    case Target::Gamma:
      return "rad: camber gamma, + top of the wheel away from the car";
    default:
      return std::string("m: the wheel centre's ") + "xyz"[wheelCentreAxis(target)] +
             " coordinate (Model 4k's wheel path)";
  }
}

/// A polynomial's degrees and its coefficients, each with its name and exponents.
void addMonomials(Json& function, const SteeringFunction& f) {
  function["degrees"] = {{"z", f.degrees().z}, {"r", f.degrees().r}, {"phi", f.degrees().phi}};
  Json coefficients = Json::array();
  for (std::size_t k = 0; k < f.monomials().size(); ++k) {
    const Monomial& m = f.monomials()[k];
    coefficients.push_back(
        {{"name", m.name}, {"z", m.z}, {"r", m.r}, {"phi", m.phi}, {"value", f.coefficients()[k]}});
  }
  function["coefficients"] = coefficients;
}

/// A bspline's knots and its coefficients, z-major (docs/coefficient-file.md).
void addSpline(Json& function, const SteeringFunction& f) {
  const SplineKnots& k = f.knots();
  function["knots"] = {{"z_m", rangeJson(k.z)},
                       {"z_intervals", k.z_intervals},
                       {"r_m", rangeJson(k.r)},
                       {"r_intervals", k.r_intervals}};
  if (!k.sampled_cells.empty()) {
    // One text per z interval, a character per r interval: '#' held samples, '.' did not.
    Json rows = Json::array();
    for (int i = 0; i < k.z_intervals; ++i) {
      std::string row;
      for (int j = 0; j < k.r_intervals; ++j)
        row += k.sampled_cells[static_cast<std::size_t>(i * k.r_intervals + j)] ? '#' : '.';
      rows.push_back(row);
    }
    function["knots"]["sampled_cells"] = rows;
  }
  function["control_points"] = f.coefficients();
}

}  // namespace

std::string coefficientFileText(const CoefficientFile& file) {
  const SteeringFunction& f = file.function;
  Json function = {
      {"form", formName(f.form())},
      {"target", targetName(file.target)},
      {"side", std::string(sideName(file.side))},
      {"frame", frameName(file.frame)},
      {"output", outputNote(file.target) + ", in the " + frameName(file.frame) + " frame"},
      {"variables",
       {{"z", variableNote('z')},
        {"r", variableNote('r')},
        {"phi", variableNote('p')},
        {"V", variableNote('V')}}}};
  if (f.form() == Form::Spline) {
    addSpline(function, f);
  } else {
    addMonomials(function, f);
  }
  // Eq. 19's term always; eq. 20's only when tuning gave it one.
  if (f.form() == Form::Eq19 || f.correction().active()) {
    const Correction& c = f.correction();
    function["correction"] = {
        {"form", c.literal ? "literal" : "odd"},
        {"definition", c.literal ? "-C_r(V) * r * (1 - exp(-r/r0)), r >= 0 only"
                                 : "-C_r(V) * sign(r) * |r| * (1 - exp(-|r|/r0))"},
        {"r0_m", c.r0},
        {"c", Json::array({c.c[0], c.c[1], c.c[2], c.c[3]})}};
    if (c.speeds) function["correction"]["speed_range_mps"] = rangeJson(*c.speeds);
  }
  Json doc = {{"schema", kCoefficientSchema},
              {"tool", {{"name", "steercal"}, {"version", file.provenance.tool_version}}},
              {"function", function},
              {"validity",
               {{"z_m", rangeJson(f.z_range)},
                {"r_m", rangeJson(f.r_range)},
                {"phi_rad", f.phi_range ? rangeJson(*f.phi_range) : Json(nullptr)}}}};
  const FitStatistics& s = file.statistics;
  doc["fit"] = {
      {"loss", lossName(file.loss)},
      {"loss_scale_rad", file.loss_scale},
      {"scaling",
       {{"z_m", file.scaling.z}, {"r_m", file.scaling.r}, {"phi_rad", file.scaling.phi}}},
      {"samples", s.samples},
      {"rms_rad", s.rms},
      {"max_abs_rad", s.max_abs},
      {"max_at", {{"z_m", s.max_z}, {"r_m", s.max_r}, {"phi_rad", s.max_phi}}},
      {"r_squared", s.r_squared},
      {"solver",
       {{"iterations", file.solver_iterations}, {"termination", file.solver_termination}}}};
  const CoefficientProvenance& p = file.provenance;
  doc["source"] = {{"sweep", p.sweep_file},
                   {"vehicle_file", p.vehicle_file},
                   {"vehicle_sha256", p.vehicle_sha256},
                   {"grid",
                    {{"r_m", axisJson(p.grid.rack)},
                     {"z_m", axisJson(p.grid.height)},
                     {"phi_rad", axisJson(p.grid.roll)}}}};
  if (file.front_anti_roll_bar_stiffness)
    doc["vehicle_parameters"] = {
        {"front_anti_roll_bar_Nm_per_rad", *file.front_anti_roll_bar_stiffness}};
  if (!file.calibration.empty()) {
    Json steps = Json::array();
    for (const CalibrationRecord& c : file.calibration) {
      Json parameters = Json::object();
      for (const auto& [name, value] : c.parameters) parameters[name] = value;
      steps.push_back({{"step", c.step},
                       {"description", c.description},
                       {"vehicle_file", c.vehicle_file},
                       {"vehicle_sha256", c.vehicle_sha256},
                       {"training", c.training},
                       {"objective", c.objective},
                       {"objective_before", c.objective_before},
                       {"objective_after", c.objective_after},
                       {"parameters", parameters}});
    }
    doc["calibration"] = steps;
  }
  return doc.dump(2) + "\n";
}

std::string checkedCoefficientFileText(const CoefficientFile& file,
                                       const std::filesystem::path& path) {
  std::string text = coefficientFileText(file);
  parseCoefficientFile(text, path.string() + " (before writing)");
  return text;
}

void writeCoefficientFile(const CoefficientFile& file, const std::filesystem::path& path) {
  writeFileAtomically(path, checkedCoefficientFileText(file, path));
}

namespace {

constexpr std::string_view kHexRule = "64 lower-case hex digits (a SHA-256)";

bool isSha256(const std::string& text) {
  return text.size() == 64 && text.find_first_not_of("0123456789abcdef") == std::string::npos;
}

/// A validity range [min, max] that contains zero.
std::optional<Range> readRange(JsonObject& parent, std::string_view key) {
  const auto v = parent.numbers(key, 2, "[min, max] with two finite numbers");
  if (!v) return std::nullopt;
  const Range r{(*v)[0], (*v)[1]};
  if (r.min <= 0.0 && 0.0 <= r.max) return r;
  parent.fail(key,
              "[min, max] with min <= 0 <= max: a range that contains zero (the design position)");
  return std::nullopt;
}

void readSha256(JsonObject& parent, std::string_view key, std::string& out) {
  const auto text = parent.text(key);
  if (!text) return;
  if (isSha256(*text)) {
    out = *text;
  } else {
    parent.fail(key, kHexRule);
  }
}

template <typename T>
void set(T& out, const std::optional<T>& value) {
  if (value) out = *value;
}

/// The coefficients in the form's order; each named once, with the form's exponents.
std::optional<std::vector<double>> readCoefficients(JsonObject& fn, Form form,
                                                    const FormDegrees& degrees) {
  const std::vector<Monomial> expected = formMonomials(form, degrees);
  std::vector<double> values(expected.size());
  std::vector<bool> seen(expected.size(), false);
  bool ok = true;
  for (JsonObject& c : fn.objects("coefficients")) {
    const auto name = c.text("name");
    const auto z = c.integer("z", 0, kMaxDegree), r = c.integer("r", 0, kMaxDegree),
               phi = c.integer("phi", 0, kMaxDegree);
    const auto value = c.number("value");
    c.rejectUnknownKeys();
    ok = ok && name && z && r && phi && value;
    if (!name) continue;
    std::size_t k = 0;
    while (k < expected.size() && expected[k].name != *name) ++k;
    if (k == expected.size()) {
      c.fail("name", std::string("a coefficient of ") + formName(form));
      ok = false;
      continue;
    }
    if (seen[k]) {
      c.fail("name", "each coefficient once");
      ok = false;
      continue;
    }
    seen[k] = true;
    const Monomial& m = expected[k];
    if (z && r && phi && (*z != m.z || *r != m.r || *phi != m.phi)) {
      c.failHere(
          "z/r/phi",
          "z^" + std::to_string(*z) + " r^" + std::to_string(*r) + " phi^" + std::to_string(*phi),
          *name + " with exponents z^" + std::to_string(m.z) + " r^" + std::to_string(m.r) +
              " phi^" + std::to_string(m.phi));
      ok = false;
    }
    if (value) values[k] = *value;
  }
  if (fn.value("coefficients") == nullptr || !fn.value("coefficients")->is_array())
    return std::nullopt;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    if (seen[k]) continue;
    fn.failHere("coefficients", "nothing",
                "coefficient '" + expected[k].name + "' (it is missing)");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return values;
}

std::optional<Correction> readCorrection(JsonObject& fn) {
  JsonObject c = fn.object("correction");
  Correction correction;
  bool ok = c.present();
  const auto kind = c.text("form");
  if (kind && *kind != "odd" && *kind != "literal") c.fail("form", "'odd' or 'literal'");
  ok = ok && kind && (*kind == "odd" || *kind == "literal");
  correction.literal = kind == "literal";
  c.text("definition");
  const auto r0 = c.number("r0_m");
  if (r0 && !(*r0 > 0.0)) c.fail("r0_m", "a positive length in metres");
  ok = ok && r0 && *r0 > 0.0;
  set(correction.r0, r0);
  const auto cs = c.numbers("c", 4, "[c0, c1, c2, c3]");
  if (cs) std::copy(cs->begin(), cs->end(), correction.c.begin());
  ok = ok && cs;
  if (c.value("speed_range_mps") != nullptr) {  // optional: older files lack it
    constexpr std::string_view rule = "[min, max] with 0 <= min <= max, in m/s";
    const auto speeds = c.numbers("speed_range_mps", 2, rule);
    if (speeds && (*speeds)[0] >= 0.0 && (*speeds)[0] <= (*speeds)[1]) {
      correction.speeds = Range{(*speeds)[0], (*speeds)[1]};
    } else {
      if (speeds) c.fail("speed_range_mps", rule);
      ok = false;
    }
  }
  c.rejectUnknownKeys();
  if (!ok) return std::nullopt;
  return correction;
}

/// The cells that held samples: a text of r_intervals characters, '#' or '.', per z interval.
bool readSampledCells(JsonObject& k, SplineKnots& knots) {
  const std::string rule = fmt::format(
      "{} texts (one per z interval) of {} characters (one per r interval), each '#' (the cell "
      "held samples) or '.'",
      knots.z_intervals, knots.r_intervals);
  const auto rows = k.texts("sampled_cells");
  bool ok = rows && rows->size() == static_cast<std::size_t>(knots.z_intervals);
  for (std::size_t i = 0; ok && i < rows->size(); ++i)
    ok = (*rows)[i].size() == static_cast<std::size_t>(knots.r_intervals) &&
         (*rows)[i].find_first_not_of("#.") == std::string::npos;
  if (!ok) {
    if (rows) k.fail("sampled_cells", rule);
    return false;
  }
  for (const std::string& row : *rows)
    for (char c : row) knots.sampled_cells.push_back(c == '#' ? 1 : 0);
  return true;
}

/// A bspline's knots and control points; nothing if any is wrong.
std::optional<SteeringFunction> readSpline(JsonObject& fn) {
  JsonObject k = fn.object("knots");
  SplineKnots knots;
  bool ok = k.present();
  for (const auto& [key, intervals_key, span, intervals] :
       {std::tuple{"z_m", "z_intervals", &knots.z, &knots.z_intervals},
        {"r_m", "r_intervals", &knots.r, &knots.r_intervals}}) {
    const auto ends = k.numbers(key, 2, "[min, max] with two finite numbers, min < max");
    const bool ordered = ends && (*ends)[0] < (*ends)[1] && std::isfinite((*ends)[1] - (*ends)[0]);
    if (ends && !ordered) k.fail(key, "[min, max] with min < max and a finite max - min");
    const auto n = k.integer(intervals_key, 1, kMaxSplineIntervals);
    ok = ok && ordered && n;
    if (ends) *span = Range{(*ends)[0], (*ends)[1]};
    set(*intervals, n);
  }
  if (k.value("sampled_cells") != nullptr && ok) ok = readSampledCells(k, knots);
  // The design position must be inside the function's validity.
  if (ok && !knots.sampledAt(0.0, 0.0)) {
    k.fail("sampled_cells", "a sampled cell ('#') at z = r = 0, the design position");
    ok = false;
  }
  k.rejectUnknownKeys();
  if (!ok) {
    fn.value("control_points");
    return std::nullopt;
  }
  const auto values = fn.numbers(
      "control_points", knots.coefficientCount(),
      fmt::format("{} numbers: (z_intervals + 3) x (r_intervals + 3) control points, z-major",
                  knots.coefficientCount()));
  if (!values) return std::nullopt;
  return SteeringFunction(knots, *values);
}

/// The function: its form, degrees, coefficients and correction; nothing if any is wrong.
std::optional<SteeringFunction> readFunction(JsonObject& fn, CoefficientFile& file) {
  const auto form = fn.choice("form", kFormNames);
  set(file.target, fn.choice("target", kTargetNames));
  set(file.side, fn.choice("side", kSideNames));
  set(file.frame, fn.choice("frame", kFrameNames));
  if (!isAngle(file.target) && file.frame != Frame::Chassis)
    fn.fail("frame", std::string("'chassis' for ") + targetName(file.target) +
                         ": the wheel centre is fitted in the chassis frame only");
  fn.text("output");
  fn.namedTexts("variables");
  if (form == Form::Spline) {
    if (file.frame != Frame::Chassis)
      fn.fail("frame",
              "'chassis' for bspline: a function of (z, r) alone cannot follow the road "
              "frame's roll");
    return readSpline(fn);
  }
  JsonObject deg = fn.object("degrees");
  const auto z = deg.integer("z", 0, kMaxDegree);
  const auto r = deg.integer("r", form == Form::Eq20 ? 1 : 0, kMaxDegree);
  const auto phi = deg.integer("phi", 0, kMaxDegree);
  deg.rejectUnknownKeys();
  if (!form || !z || !r || !phi) {
    fn.value("coefficients");
    fn.value("correction");
    return std::nullopt;
  }
  const FormDegrees degrees{*z, *r, *phi};
  const SteeringFunction shape(*form, degrees,
                               std::vector<double>(formMonomials(*form, degrees).size()));
  if (shape.degrees().z != degrees.z || shape.degrees().r != degrees.r ||
      shape.degrees().phi != degrees.phi) {
    fn.fail("degrees", std::string("the degrees of ") + formName(*form) + ": z " +
                           std::to_string(shape.degrees().z) + ", r " +
                           (*form == Form::Eq20 ? "1 or more" : std::to_string(shape.degrees().r)) +
                           ", phi " + std::to_string(shape.degrees().phi));
    fn.value("coefficients");
    fn.value("correction");
    return std::nullopt;
  }
  auto values = readCoefficients(fn, *form, degrees);
  std::optional<Correction> correction = Correction{};
  if (*form == Form::Eq19 || (*form == Form::Eq20 && fn.value("correction") != nullptr))
    correction = readCorrection(fn);
  if (!values || !correction) return std::nullopt;
  return SteeringFunction(*form, degrees, std::move(*values), *correction);
}

void readValidity(JsonObject& doc, CoefficientFile& file, bool function_read) {
  JsonObject validity = doc.object("validity");
  SteeringFunction& f = file.function;
  const auto z = readRange(validity, "z_m");
  const auto r = readRange(validity, "r_m");
  set(f.z_range, z);
  set(f.r_range, r);
  if (function_read && f.dependsOnRoll()) {
    f.phi_range = readRange(validity, "phi_rad");
  } else {
    validity.value("phi_rad");
  }
  if (function_read && r && f.correction().literal && f.r_range.min < 0.0)
    validity.fail("r_m", "r >= 0 only: the literal correction form grows without bound for r < 0");
  validity.rejectUnknownKeys();
}

/// Evenly spaced points of a range, both ends included.
std::vector<double> rangePoints(const Range& range, int count) {
  std::vector<double> points(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    points[static_cast<std::size_t>(i)] =
        range.min + (range.max - range.min) * static_cast<double>(i) / (count - 1);
  }
  return points;
}

/// An angle for a message: a coefficient near DBL_MAX gives one beyond a double in degrees
/// (or even in radians), which fmt would print as "inf".
std::string shownAngle(double angle) {
  const double degrees = angle * kDegreesPerRadian;
  if (std::isfinite(degrees)) return fmt::format("{:g} deg", degrees);
  const std::string beyond = angle < 0.0 ? "below -1e+308 deg" : "above 1e+308 deg";
  return std::isfinite(angle) ? fmt::format("{:g} rad, {}", angle, beyond) : beyond;
}

/// The point of the validity box the check found out of bounds, as the message shows it.
std::string boxPoint(double z, double r, double phi) {
  return fmt::format("z = {:g} m, r = {:g} m, phi = {:g} rad", z, r, phi);
}

/// Over its validity box the polynomial must give a road wheel's angles: a wheel turned 90
/// deg rolls sideways, and one leaning 45 deg stands on its sidewall; no linkage reaches
/// either (a car steers about 40 deg at lock). A coefficient of 1e308 that turned a wheel to
/// 153 deg is refused here, not met mid-simulation. A wheel centre must stay within 0.5 m of
/// where it is at design: suspensions move it by centimetres. Checked on a 9 x 9 x 5 grid of
/// (z, r, phi), a bspline's at its knots and between them. Eq. 19's speed term is checked on its
/// own (checkPlausibleCorrection): over the whole box it would combine full lock with the fastest
/// speed, which no car drives.
void checkPlausibleValues(JsonObject& fn, const CoefficientFile& file) {
  SteeringFunction polynomial = file.function;
  polynomial.correction().c = {};
  const bool angle = isAngle(file.target), steer = file.target == Target::Delta;
  const double limit = angle ? (steer ? 90.0 : 45.0) * kRadiansPerDegree : 0.5;
  const double centre = angle ? 0.0 : polynomial.value(0.0, 0.0, 0.0);
  const Range no_roll{0.0, 0.0};
  // A bspline at its knots and halfway between them: every basis function is positive at
  // some of those points, so no control point hides between them.
  const bool spline = polynomial.form() == Form::Spline;
  const int z_points = spline ? 2 * polynomial.knots().z_intervals + 1 : 9;
  const int r_points = spline ? 2 * polynomial.knots().r_intervals + 1 : 9;
  for (const double z : rangePoints(spline ? polynomial.knots().z : polynomial.z_range, z_points)) {
    for (const double r :
         rangePoints(spline ? polynomial.knots().r : polynomial.r_range, r_points)) {
      for (const double phi :
           rangePoints(polynomial.phi_range.value_or(no_roll), polynomial.phi_range ? 5 : 2)) {
        // A bspline's cells without samples are outside its validity, which runs report.
        const bool unsampled =
            polynomial.form() == Form::Spline && !polynomial.knots().sampledAt(z, r);
        const double value = polynomial.value(z, r, phi);
        if (unsampled || std::abs(value - centre) <= limit) continue;
        const std::string name = targetName(file.target);
        if (angle)
          fn.failHere("coefficients",
                      fmt::format("{} = {} at {}", name, shownAngle(value), boxPoint(z, r, phi)),
                      fmt::format("|{}| <= {:g} deg over the validity ranges: no road wheel {} "
                                  "that far, so these coefficients are not a fitted car's",
                                  name, limit * kDegreesPerRadian, steer ? "steers" : "leans"));
        else
          fn.failHere("coefficients",
                      fmt::format("{} = {:g} m at {}, {:g} m at design", name, value,
                                  boxPoint(z, r, phi), centre),
                      fmt::format("{} within {:g} m of its design value over the validity "
                                  "ranges: a suspension moves its wheel centre by centimetres",
                                  name, limit));
        return;
      }
    }
  }
}

/// C_r(V) changes the steer gain d(delta)/dr by -C_r (docs/calibration.md); a car's gain is
/// about 10 rad/m, so a change of 100 rad/m is no car's. Checked at rest and over the speeds
/// the cubic was fitted over (beyond them it is not bounded, and counts as out of range).
void checkPlausibleCorrection(JsonObject& fn, const Correction& correction) {
  constexpr double kMaxGainChange = 100.0;  // rad/m
  std::vector<double> speeds{0.0};
  if (correction.speeds) speeds = rangePoints(*correction.speeds, 9);
  for (const double speed : speeds) {
    const double gain_change = correction.speedFactor(speed);
    if (std::abs(gain_change) <= kMaxGainChange) continue;
    fn.failHere("correction.c", fmt::format("C_r = {:g} rad/m at V = {:g} m/s", gain_change, speed),
                fmt::format("|C_r(V)| <= {:g} rad/m over the fitted speeds: C_r changes the steer "
                            "gain, which is about 10 rad/m on a car",
                            kMaxGainChange));
    return;
  }
}

void readFit(JsonObject& doc, CoefficientFile& file) {
  JsonObject fit = doc.object("fit");
  set(file.loss, fit.choice("loss", kLossNames));
  set(file.loss_scale, fit.number("loss_scale_rad"));
  JsonObject scaling = fit.object("scaling");
  for (auto [key, out] : {std::pair{"z_m", &file.scaling.z},
                          {"r_m", &file.scaling.r},
                          {"phi_rad", &file.scaling.phi}}) {
    const auto x = scaling.number(key);
    if (x && !(*x > 0.0)) scaling.fail(key, "a positive scale");
    set(*out, x);
  }
  scaling.rejectUnknownKeys();
  FitStatistics& s = file.statistics;
  if (const auto n = fit.integer("samples", 0, 1 << 30)) s.samples = static_cast<std::size_t>(*n);
  for (auto [key, out] : {std::pair{"rms_rad", &s.rms}, {"max_abs_rad", &s.max_abs}}) {
    const auto x = fit.number(key);
    if (x && *x < 0.0) fit.fail(key, "a non-negative angle");
    set(*out, x);
  }
  JsonObject at = fit.object("max_at");
  set(s.max_z, at.number("z_m"));
  set(s.max_r, at.number("r_m"));
  set(s.max_phi, at.number("phi_rad"));
  at.rejectUnknownKeys();
  set(s.r_squared, fit.number("r_squared"));
  JsonObject solver = fit.object("solver");
  set(file.solver_iterations, solver.integer("iterations", 0, 1 << 30));
  set(file.solver_termination, solver.text("termination"));
  solver.rejectUnknownKeys();
  fit.rejectUnknownKeys();
}

void readSource(JsonObject& doc, CoefficientProvenance& p) {
  JsonObject src = doc.object("source");
  set(p.sweep_file, src.text("sweep"));
  set(p.vehicle_file, src.text("vehicle_file"));
  readSha256(src, "vehicle_sha256", p.vehicle_sha256);
  JsonObject grid = src.object("grid");
  for (auto [key, axis] :
       {std::pair{"r_m", &p.grid.rack}, {"z_m", &p.grid.height}, {"phi_rad", &p.grid.roll}}) {
    JsonObject a = grid.object(key);
    set(axis->min, a.number("min"));
    set(axis->max, a.number("max"));
    set(axis->count, a.integer("count", 1, 1 << 20));
    a.rejectUnknownKeys();
    if (a.present() && !(axis->min <= axis->max)) grid.fail(key, "min <= max");
  }
  grid.rejectUnknownKeys();
  src.rejectUnknownKeys();
}

void readCalibration(JsonObject& doc, std::vector<CalibrationRecord>& records) {
  for (JsonObject& step : doc.objects("calibration", false)) {
    CalibrationRecord c;
    set(c.step, step.text("step"));
    set(c.description, step.text("description"));
    set(c.vehicle_file, step.text("vehicle_file"));
    readSha256(step, "vehicle_sha256", c.vehicle_sha256);
    set(c.objective, step.text("objective"));
    set(c.objective_before, step.number("objective_before"));
    set(c.objective_after, step.number("objective_after"));
    set(c.training, step.texts("training"));
    set(c.parameters, step.namedNumbers("parameters"));
    step.rejectUnknownKeys();
    records.push_back(std::move(c));
  }
}

}  // namespace

CoefficientFile parseCoefficientFile(const std::string& text, const std::string& source) {
  InputProblems problems(source);
  JsonReader reader(problems);
  JsonObject doc = reader.document<CoefficientFileError>(
      text, kCoefficientSchema,
      std::string("'") + kCoefficientSchema + "' (a schema version this steercal reads)");
  CoefficientFile file;
  JsonObject tool = doc.object("tool");
  tool.text("name");
  set(file.provenance.tool_version, tool.text("version"));
  tool.rejectUnknownKeys();
  JsonObject fn = doc.object("function");
  const auto function = readFunction(fn, file);
  fn.rejectUnknownKeys();
  if (function) file.function = *function;
  readValidity(doc, file, function.has_value());
  // Only a function read whole, with its ranges, can be evaluated.
  if (function && problems.empty()) {
    checkPlausibleValues(fn, file);
    checkPlausibleCorrection(fn, file.function.correction());
  }
  readFit(doc, file);
  readSource(doc, file.provenance);
  readCalibration(doc, file.calibration);
  if (doc.value("vehicle_parameters") != nullptr) {
    JsonObject parameters = doc.object("vehicle_parameters");
    const auto k = parameters.number("front_anti_roll_bar_Nm_per_rad");
    if (k && !(*k >= 0.0 && *k <= 1e7))
      parameters.fail("front_anti_roll_bar_Nm_per_rad",
                      "a stiffness from 0 to 1e7 N·m/rad (a car's bar is thousands)");
    else if (k)
      file.front_anti_roll_bar_stiffness = *k;
    parameters.rejectUnknownKeys();
  }
  doc.rejectUnknownKeys();
  problems.throwIfAny<CoefficientFileError>();
  return file;
}

CoefficientFile readCoefficientFile(const std::filesystem::path& path) {
  try {
    return parseCoefficientFile(readFileBytes(path, kMaxTextInputBytes), path.string());
  } catch (const FileReadError& e) {
    throw CoefficientFileError(path.string(), {e.what()});
  }
}

}  // namespace steercal::fit
