#include "steercal/fit/coefficient_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "steercal/common/atomic_file.hpp"

namespace steercal::fit {
namespace {

using Json = nlohmann::ordered_json;

Json rangeJson(const Range& r) { return Json::array({r.min, r.max}); }
Json axisJson(const SweepAxis& a) { return {{"min", a.min}, {"max", a.max}, {"count", a.count}}; }

const char* variableNote(char variable) {
  switch (variable) {
    case 'z': return "m: vertical travel of the LCA ball joint LCA_U from design, chassis frame, + bump";
    case 'r': return "m: rack displacement from centre, + to the left";
    case 'p': return "rad: chassis roll angle phi";
    default: return "m/s: vehicle speed V (eq19 correction term)";
  }
}

/// Reads fields of one JSON document and reports problems with file, field and value.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const Json* value, const std::string& expected) const {
    const std::string got = value == nullptr ? "nothing (the field is missing)" : value->dump();
    throw CoefficientFileError("coefficient file " + source_ + ": field '" + field + "': got " + got +
                               "; expected " + expected);
  }
  const Json& at(const Json& parent, const std::string& field, const std::string& key) const {
    if (!parent.is_object() || !parent.contains(key)) fail(field + key, nullptr, "a value here");
    return parent[key];
  }
  double number(const Json& parent, const std::string& field, const std::string& key) const {
    const Json& v = at(parent, field, key);
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(field + key, &v, "a finite number");
    return v.get<double>();
  }
  int integer(const Json& parent, const std::string& field, const std::string& key, int min, int max) const {
    const Json& v = at(parent, field, key);
    if (!v.is_number_integer() || v.get<int>() < min || v.get<int>() > max)
      fail(field + key, &v, "a whole number from " + std::to_string(min) + " to " + std::to_string(max));
    return v.get<int>();
  }
  std::string text(const Json& parent, const std::string& field, const std::string& key) const {
    const Json& v = at(parent, field, key);
    if (!v.is_string()) fail(field + key, &v, "a string");
    return v.get<std::string>();
  }
  template <typename Enum, std::size_t N>
  Enum choice(const Json& parent, const std::string& field, const std::string& key,
              const std::array<std::pair<const char*, Enum>, N>& options) const {
    const Json& v = at(parent, field, key);
    std::string names;
    for (const auto& [name, value] : options) {
      if (v.is_string() && v.get<std::string>() == name) return value;
      names += names.empty() ? std::string("'") + name + "'" : std::string(", '") + name + "'";
    }
    fail(field + key, &v, "one of " + names);
  }
  /// A validity range [min, max] that contains zero.
  Range range(const Json& parent, const std::string& field, const std::string& key) const {
    const Json& v = at(parent, field, key);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
        !std::isfinite(v[0].get<double>()) || !std::isfinite(v[1].get<double>()))
      fail(field + key, &v, "[min, max] with two finite numbers");
    const Range r{v[0].get<double>(), v[1].get<double>()};
    if (!(r.min <= 0.0 && 0.0 <= r.max))
      fail(field + key, &v, "[min, max] with min <= 0 <= max: a range that contains zero (the design position)");
    return r;
  }

 private:
  std::string source_;
};

constexpr std::array<std::pair<const char*, Form>, 3> kForms{{{"eq19", Form::Eq19}, {"eq20", Form::Eq20}, {"poly", Form::Poly}}};
constexpr std::array<std::pair<const char*, Target>, 2> kTargets{{{"delta", Target::Delta}, {"gamma", Target::Gamma}}};
constexpr std::array<std::pair<const char*, Side>, 2> kSides{{{"left", Side::Left}, {"right", Side::Right}}};
constexpr std::array<std::pair<const char*, Frame>, 2> kFrames{{{"road", Frame::Road}, {"chassis", Frame::Chassis}}};
constexpr std::array<std::pair<const char*, Loss>, 4> kLosses{
    {{"none", Loss::None}, {"huber", Loss::Huber}, {"cauchy", Loss::Cauchy}, {"soft_l1", Loss::SoftL1}}};

}  // namespace

std::string coefficientFileText(const CoefficientFile& file) {
  const SteeringFunction& f = file.function;
  Json coefficients = Json::array();
  for (std::size_t k = 0; k < f.monomials().size(); ++k) {
    const Monomial& m = f.monomials()[k];
    coefficients.push_back({{"name", m.name}, {"z", m.z}, {"r", m.r}, {"phi", m.phi}, {"value", f.coefficients()[k]}});
  }
  Json function = {{"form", formName(f.form())},
                   {"target", targetName(file.target)},
                   {"side", std::string(sideName(file.side))},
                   {"frame", frameName(file.frame)},
                   {"degrees", {{"z", f.degrees().z}, {"r", f.degrees().r}, {"phi", f.degrees().phi}}},
                   {"output", std::string("rad: ") + (file.target == Target::Delta ? "steer angle delta, + left" : "camber gamma, + top of the wheel away from the car") +
                                  ", in the " + frameName(file.frame) + " frame"},
                   {"variables", {{"z", variableNote('z')}, {"r", variableNote('r')}, {"phi", variableNote('p')}, {"V", variableNote('V')}}},
                   {"coefficients", coefficients}};
  if (f.form() == Form::Eq19) {
    const Correction& c = f.correction();
    function["correction"] = {{"form", c.literal ? "literal" : "odd"},
                              {"definition", c.literal ? "-C_r(V) * r * (1 - exp(-r/r0)), r >= 0 only"
                                                       : "-C_r(V) * sign(r) * |r| * (1 - exp(-|r|/r0))"},
                              {"r0_m", c.r0},
                              {"c", Json::array({c.c[0], c.c[1], c.c[2], c.c[3]})}};
  }
  Json doc = {{"schema", kCoefficientSchema},
              {"tool", {{"name", "steercal"}, {"version", file.provenance.tool_version}}},
              {"function", function},
              {"validity", {{"z_m", rangeJson(f.z_range)}, {"r_m", rangeJson(f.r_range)},
                            {"phi_rad", f.phi_range ? rangeJson(*f.phi_range) : Json(nullptr)}}}};
  const FitStatistics& s = file.statistics;
  doc["fit"] = {{"loss", lossName(file.loss)},
                {"loss_scale_rad", file.loss_scale},
                {"scaling", {{"z_m", file.scaling.z}, {"r_m", file.scaling.r}, {"phi_rad", file.scaling.phi}}},
                {"samples", s.samples},
                {"rms_rad", s.rms},
                {"max_abs_rad", s.max_abs},
                {"max_at", {{"z_m", s.max_z}, {"r_m", s.max_r}, {"phi_rad", s.max_phi}}},
                {"r_squared", s.r_squared},
                {"solver", {{"iterations", file.solver_iterations}, {"termination", file.solver_termination}}}};
  const CoefficientProvenance& p = file.provenance;
  doc["source"] = {{"sweep", p.sweep_file},
                   {"vehicle_file", p.vehicle_file},
                   {"vehicle_sha256", p.vehicle_sha256},
                   {"grid", {{"r_m", axisJson(p.grid.rack)}, {"z_m", axisJson(p.grid.height)}, {"phi_rad", axisJson(p.grid.roll)}}}};
  if (!file.calibration.empty()) {
    Json steps = Json::array();
    for (const CalibrationRecord& c : file.calibration) {
      Json parameters = Json::object();
      for (const auto& [name, value] : c.parameters) parameters[name] = value;
      steps.push_back({{"step", c.step}, {"description", c.description}, {"vehicle_file", c.vehicle_file},
                       {"vehicle_sha256", c.vehicle_sha256}, {"training", c.training}, {"objective", c.objective},
                       {"objective_before", c.objective_before}, {"objective_after", c.objective_after},
                       {"parameters", parameters}});
    }
    doc["calibration"] = steps;
  }
  return doc.dump(2) + "\n";
}

void writeCoefficientFile(const CoefficientFile& file, const std::filesystem::path& path) {
  const std::string text = coefficientFileText(file);
  parseCoefficientFile(text, path.string() + " (before writing)");
  writeFileAtomically(path, text);
}

namespace {

CoefficientFile parseDocument(const std::string& text, const std::string& source);

}  // namespace

CoefficientFile parseCoefficientFile(const std::string& text, const std::string& source) {
  try {
    return parseDocument(text, source);
  } catch (const nlohmann::json::exception& e) {
    // For example a number too large for a double (1e999).
    throw CoefficientFileError("coefficient file " + source + ": " + e.what());
  }
}

namespace {

CoefficientFile parseDocument(const std::string& text, const std::string& source) {
  const Reader in(source);
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw CoefficientFileError("coefficient file " + source + ": not valid JSON: " + e.what());
  }
  const std::string schema = in.text(doc, "", "schema");
  if (schema != kCoefficientSchema) {
    const Json v = schema;
    in.fail("schema", &v, std::string("'") + kCoefficientSchema + "' (a schema version this steercal reads)");
  }
  CoefficientFile file;
  file.provenance.tool_version = in.text(in.at(doc, "", "tool"), "tool.", "version");

  const Json& fn = in.at(doc, "", "function");
  const Form form = in.choice(fn, "function.", "form", kForms);
  file.target = in.choice(fn, "function.", "target", kTargets);
  file.side = in.choice(fn, "function.", "side", kSides);
  file.frame = in.choice(fn, "function.", "frame", kFrames);
  const Json& deg = in.at(fn, "function.", "degrees");
  const FormDegrees degrees{in.integer(deg, "function.degrees.", "z", 0, kMaxDegree),
                            in.integer(deg, "function.degrees.", "r", form == Form::Eq20 ? 1 : 0, kMaxDegree),
                            in.integer(deg, "function.degrees.", "phi", 0, kMaxDegree)};
  const SteeringFunction shape(form, degrees, std::vector<double>(formMonomials(form, degrees).size()));
  if (shape.degrees().z != degrees.z || shape.degrees().r != degrees.r || shape.degrees().phi != degrees.phi)
    in.fail("function.degrees", &deg,
            std::string("the degrees of ") + formName(form) + ": z " + std::to_string(shape.degrees().z) + ", r " +
                (form == Form::Eq20 ? "1 or more" : std::to_string(shape.degrees().r)) + ", phi " +
                std::to_string(shape.degrees().phi));
  const std::vector<Monomial> expected = formMonomials(form, degrees);
  const Json& list = in.at(fn, "function.", "coefficients");
  if (!list.is_array()) in.fail("function.coefficients", &list, "a list of coefficients");
  std::vector<double> values(expected.size());
  std::vector<bool> seen(expected.size(), false);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "function.coefficients[" + std::to_string(i) + "].";
    const std::string name = in.text(list[i], field, "name");
    std::size_t k = 0;
    while (k < expected.size() && expected[k].name != name) ++k;
    if (k == expected.size()) in.fail(field + "name", &list[i]["name"], std::string("a coefficient of ") + formName(form));
    if (seen[k]) in.fail(field + "name", &list[i]["name"], "each coefficient once");
    const Monomial& m = expected[k];
    if (in.integer(list[i], field, "z", 0, kMaxDegree) != m.z || in.integer(list[i], field, "r", 0, kMaxDegree) != m.r ||
        in.integer(list[i], field, "phi", 0, kMaxDegree) != m.phi)
      in.fail(field + "z/r/phi", &list[i], name + " with exponents z^" + std::to_string(m.z) + " r^" +
                                                std::to_string(m.r) + " phi^" + std::to_string(m.phi));
    values[k] = in.number(list[i], field, "value");
    seen[k] = true;
  }
  for (std::size_t k = 0; k < expected.size(); ++k)
    if (!seen[k]) in.fail("function.coefficients", nullptr, "coefficient '" + expected[k].name + "' (it is missing)");

  Correction correction;
  if (form == Form::Eq19) {
    const Json& c = in.at(fn, "function.", "correction");
    const std::string kind = in.text(c, "function.correction.", "form");
    if (kind != "odd" && kind != "literal") in.fail("function.correction.form", &c["form"], "'odd' or 'literal'");
    correction.literal = kind == "literal";
    correction.r0 = in.number(c, "function.correction.", "r0_m");
    if (!(correction.r0 > 0.0)) in.fail("function.correction.r0_m", &c["r0_m"], "a positive length in metres");
    const Json& cs = in.at(c, "function.correction.", "c");
    if (!cs.is_array() || cs.size() != 4) in.fail("function.correction.c", &cs, "[c0, c1, c2, c3]");
    for (std::size_t k = 0; k < 4; ++k) {
      if (!cs[k].is_number() || !std::isfinite(cs[k].get<double>()))
        in.fail("function.correction.c[" + std::to_string(k) + "]", &cs[k], "a finite number");
      correction.c[k] = cs[k].get<double>();
    }
  }
  file.function = SteeringFunction(form, degrees, std::move(values), correction);

  const Json& validity = in.at(doc, "", "validity");
  file.function.z_range = in.range(validity, "validity.", "z_m");
  file.function.r_range = in.range(validity, "validity.", "r_m");
  if (file.function.dependsOnRoll()) file.function.phi_range = in.range(validity, "validity.", "phi_rad");
  if (file.function.correction().literal && file.function.r_range.min < 0.0)
    in.fail("validity.r_m", &validity["r_m"], "r >= 0 only: the literal correction form grows without bound for r < 0");

  const Json& fit = in.at(doc, "", "fit");
  file.loss = in.choice(fit, "fit.", "loss", kLosses);
  file.loss_scale = in.number(fit, "fit.", "loss_scale_rad");
  const Json& scaling = in.at(fit, "fit.", "scaling");
  file.scaling = {in.number(scaling, "fit.scaling.", "z_m"), in.number(scaling, "fit.scaling.", "r_m"),
                  in.number(scaling, "fit.scaling.", "phi_rad")};
  FitStatistics& s = file.statistics;
  s.samples = static_cast<std::size_t>(in.integer(fit, "fit.", "samples", 0, 1 << 30));
  s.rms = in.number(fit, "fit.", "rms_rad");
  s.max_abs = in.number(fit, "fit.", "max_abs_rad");
  const Json& at = in.at(fit, "fit.", "max_at");
  s.max_z = in.number(at, "fit.max_at.", "z_m");
  s.max_r = in.number(at, "fit.max_at.", "r_m");
  s.max_phi = in.number(at, "fit.max_at.", "phi_rad");
  s.r_squared = in.number(fit, "fit.", "r_squared");
  for (const auto& [key, value] : {std::pair{"rms_rad", s.rms}, {"max_abs_rad", s.max_abs}})
    if (value < 0.0) in.fail(std::string("fit.") + key, &fit[key], "a non-negative angle");
  for (const auto& [key, value] : {std::pair{"z_m", file.scaling.z}, {"r_m", file.scaling.r}, {"phi_rad", file.scaling.phi}})
    if (!(value > 0.0)) in.fail(std::string("fit.scaling.") + key, &scaling[key], "a positive scale");
  const Json& solver = in.at(fit, "fit.", "solver");
  file.solver_iterations = in.integer(solver, "fit.solver.", "iterations", 0, 1 << 30);
  file.solver_termination = in.text(solver, "fit.solver.", "termination");

  const Json& src = in.at(doc, "", "source");
  CoefficientProvenance& p = file.provenance;
  p.sweep_file = in.text(src, "source.", "sweep");
  p.vehicle_file = in.text(src, "source.", "vehicle_file");
  p.vehicle_sha256 = in.text(src, "source.", "vehicle_sha256");
  const Json& grid = in.at(src, "source.", "grid");
  auto axis = [&](const char* key) {
    const std::string field = std::string("source.grid.") + key + ".";
    const Json& a = in.at(grid, "source.grid.", key);
    return SweepAxis{in.number(a, field, "min"), in.number(a, field, "max"), in.integer(a, field, "count", 1, 1 << 20)};
  };
  p.grid = {axis("r_m"), axis("z_m"), axis("phi_rad")};
  for (const auto& [key, a] : {std::pair{"r_m", &p.grid.rack}, {"z_m", &p.grid.height}, {"phi_rad", &p.grid.roll}})
    if (!(a->min <= a->max)) in.fail(std::string("source.grid.") + key, &grid[key], "min <= max");
  if (p.vehicle_sha256.size() != 64 || p.vehicle_sha256.find_first_not_of("0123456789abcdef") != std::string::npos)
    in.fail("source.vehicle_sha256", &src["vehicle_sha256"], "64 lower-case hex digits (a SHA-256)");
  if (doc.contains("calibration")) {
    const Json& steps = doc["calibration"];
    if (!steps.is_array()) in.fail("calibration", &steps, "a list of calibration steps");
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const std::string field = "calibration[" + std::to_string(k) + "].";
      const Json& step = steps[k];
      CalibrationRecord c;
      c.step = in.text(step, field, "step");
      c.description = in.text(step, field, "description");
      c.vehicle_file = in.text(step, field, "vehicle_file");
      c.vehicle_sha256 = in.text(step, field, "vehicle_sha256");
      if (c.vehicle_sha256.size() != 64 || c.vehicle_sha256.find_first_not_of("0123456789abcdef") != std::string::npos)
        in.fail(field + "vehicle_sha256", &step["vehicle_sha256"], "64 lower-case hex digits (a SHA-256)");
      c.objective = in.text(step, field, "objective");
      c.objective_before = in.number(step, field, "objective_before");
      c.objective_after = in.number(step, field, "objective_after");
      const Json& training = in.at(step, field, "training");
      if (!training.is_array()) in.fail(field + "training", &training, "a list of maneuvers");
      for (std::size_t t = 0; t < training.size(); ++t) {
        if (!training[t].is_string()) in.fail(field + "training[" + std::to_string(t) + "]", &training[t], "a string");
        c.training.push_back(training[t].get<std::string>());
      }
      const Json& parameters = in.at(step, field, "parameters");
      if (!parameters.is_object()) in.fail(field + "parameters", &parameters, "an object of named values");
      for (const auto& [name, value] : parameters.items()) c.parameters.emplace_back(name, in.number(parameters, field + "parameters.", name));
      file.calibration.push_back(std::move(c));
    }
  }
  return file;
}

}  // namespace

CoefficientFile readCoefficientFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CoefficientFileError("coefficient file " + path.string() + ": cannot be opened: " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  return parseCoefficientFile(text.str(), path.string());
}

}  // namespace steercal::fit
