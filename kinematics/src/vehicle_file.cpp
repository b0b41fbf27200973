// Vehicle file reader: YAML (schema steercal.vehicle/1) → VehicleSpec in SI.
//
// The reader never stops at the first problem. Every value that cannot be used is reported
// with its line and column, the file is still read to the end, and the validator then runs
// on whatever could be read; its findings in sections that already failed to parse are
// dropped, because they would only echo the parse problem.

#include "steercal/kinematics/vehicle_file.hpp"
#include "spec_fields.hpp"
#include "steercal/common/sha256.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include "steercal/kinematics/validate.hpp"

namespace steercal {

namespace {

constexpr std::string_view kSchema = "steercal.vehicle/1";
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr std::size_t kMaxShownValue = 60;
constexpr std::string_view kDocument = "document";  // field name for the file as a whole

std::string joinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += "\n" + line;
  return out;
}

std::string lowercase(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

/// The known key a mistyped one most likely meant: a small edit distance (case-insensitive),
/// or the key with its unit suffix forgotten (`toe` for `toe_deg`).
std::optional<std::string> closestKey(std::string_view typed,
                                      const std::vector<std::string>& known) {
  const std::string t = lowercase(typed);
  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : known) {
    const std::string c = lowercase(candidate);
    const std::size_t allowed = std::max<std::size_t>(1, std::min<std::size_t>(3, c.size() / 3));
    std::size_t d = editDistance(t, c);
    if (c.starts_with(t + "_")) d = std::min(d, allowed);
    if (d <= allowed && d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  return best;
}

/// A node as the user wrote it, short enough for a one-line message.
std::string describe(const YAML::Node& node) {
  std::string out;
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
      return "nothing";
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      out = node.Tag() == "!" ? "\"" + node.Scalar() + "\"" : node.Scalar();
      break;
    case YAML::NodeType::Sequence:
      out = "[";
      for (std::size_t i = 0; i < node.size(); ++i) out += (i ? ", " : "") + describe(node[i]);
      out += "]";
      break;
  }
  if (out.size() > kMaxShownValue) out = out.substr(0, kMaxShownValue) + "...";
  return out;
}

/// A YAML 1.2 core-schema number, including .inf and .nan (rejected later as non-finite).
/// Out-of-range values come back as infinities for the same reason.
std::optional<double> parseNumber(std::string_view text) {
  double sign = 1.0;
  std::string_view digits = text;
  if (!digits.empty() && (digits.front() == '+' || digits.front() == '-')) {
    sign = digits.front() == '-' ? -1.0 : 1.0;
    digits.remove_prefix(1);
  }
  const std::string special = lowercase(digits);
  if (special == ".inf") return sign * std::numeric_limits<double>::infinity();
  if (special == ".nan") return std::numeric_limits<double>::quiet_NaN();
  if (digits.empty() || digits.front() == '+' || digits.front() == '-') return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (end != digits.data() + digits.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) return sign * std::numeric_limits<double>::infinity();
  if (ec != std::errc()) return std::nullopt;
  return sign * value;
}

std::string numberRule(std::string_view unit) {
  return unit.empty() ? "a number" : "a number in " + std::string(unit);
}

std::string position(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null()) return source + ":1:1";
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

bool withinScope(std::string_view field, std::string_view scope) {
  if (scope.empty() || field == scope) return true;
  return field.starts_with(scope) && (field[scope.size()] == '.' || field[scope.size()] == ' ');
}

/// The part of the file a parse failure at `field` makes unreliable for validation: the
/// whole file for the unit and schema, else the body or tyre concerned, else the section.
std::string failureScope(const std::string& field) {
  if (field == kDocument || field == "schema" || field == "hardpoint_unit") return "";
  const std::size_t first = field.find('.');
  std::string section = field.substr(0, first);
  if ((section == "bodies" || section == "tyres") && first != std::string::npos) {
    return field.substr(0, field.find('.', first + 1));
  }
  return section;
}

std::string withoutRight(std::string field) {
  constexpr std::string_view kRight = "_right";
  for (std::size_t at; (at = field.find(kRight)) != std::string::npos;)
    field.erase(at, kRight.size());
  return field;
}

/// Collects problems and remembers where in the file each field was written.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  /// A value that cannot be used; also marks its part of the file as unreliable.
  void fail(const YAML::Mark& mark, const std::string& field, std::string_view got,
            std::string_view rule) {
    failed_.insert(failureScope(field));
    report(mark, field, got, rule);
  }

  /// A problem that leaves the values read intact (unknown or duplicate keys).
  void report(const YAML::Mark& mark, const std::string& field, std::string_view got,
              std::string_view rule) {
    problems_.push_back({mark, position(source_, mark) + ": " + field + ": got " +
                                   std::string(got) + "; expected " + std::string(rule)});
  }

  void syntaxError(const YAML::Exception& e) {
    report(e.mark, "YAML syntax", "\"" + e.msg + "\"", "well-formed YAML");
  }

  void remember(const std::string& field, const YAML::Mark& mark) { marks_.emplace(field, mark); }

  void addValidation(const std::vector<ValidationProblem>& problems) {
    for (const auto& p : problems) {
      const bool echoes_parse_failure =
          std::any_of(failed_.begin(), failed_.end(),
                      [&](const auto& scope) { return withinScope(p.field, scope); });
      if (!echoes_parse_failure) report(markOf(p.field), p.field, p.value, p.rule);
    }
  }

  bool ok() const { return problems_.empty(); }

  /// Problems in file order, so they can be worked through top to bottom.
  VehicleFileError error() const {
    auto sorted = problems_;
    std::stable_sort(sorted.begin(), sorted.end(), [](const Problem& a, const Problem& b) {
      return std::pair(a.mark.line, a.mark.column) < std::pair(b.mark.line, b.mark.column);
    });
    std::vector<std::string> lines;
    for (const auto& p : sorted) lines.push_back(p.text);
    return VehicleFileError(source_, std::move(lines));
  }

  // Points are divided, not multiplied: 768 / 1000 rounds exactly as "0.768" does.
  double unit_per_metre = 1.0;
  std::string unit_name = "m";

 private:
  struct Problem {
    YAML::Mark mark;
    std::string text;
  };

  /// The field's own mark, else its left-side twin's (a mirrored right-side value was
  /// written there), else the nearest parent's.
  YAML::Mark markOf(const std::string& field) const {
    for (std::string path = field.substr(0, field.find(' ')); !path.empty();) {
      for (const auto& candidate : {path, withoutRight(path)}) {
        if (auto it = marks_.find(candidate); it != marks_.end()) return it->second;
      }
      const std::size_t dot = path.rfind('.');
      path = dot == std::string::npos ? "" : path.substr(0, dot);
    }
    const auto top = marks_.find("");
    return top != marks_.end() ? top->second : YAML::Mark::null_mark();
  }

  std::string source_;
  std::vector<Problem> problems_;
  std::map<std::string, YAML::Mark> marks_;
  std::set<std::string> failed_;
};

enum class Need { Required, Optional };

/// One YAML map at a dotted path. Each accessor names a key it knows; after the map has
/// been read, keys nobody asked for are reported as unknown.
class MapView {
 public:
  MapView(Reader& reader, const YAML::Node& node, std::string path, YAML::Mark mark)
      : reader_(reader), node_(node), path_(std::move(path)), mark_(mark) {
    reader_.remember(path_, mark_);
  }

  void number(std::string_view key, std::string_view unit, double& out,
              Need need = Need::Required) {
    read(key, need, numberRule(unit), [&](const Entry& e, const std::string& field) {
      if (auto x = toNumber(e.value, field, unit)) out = *x;
    });
  }

  /// Optional value, set only when present (so it can override an inherited one).
  void number(std::string_view key, std::string_view unit, std::optional<double>& out) {
    read(key, Need::Optional, numberRule(unit), [&](const Entry& e, const std::string& field) {
      if (auto x = toNumber(e.value, field, unit)) out = *x;
    });
  }

  /// Angles are written in degrees, always under a key ending in `_deg`.
  void angle(std::string_view key, double& out, Need need = Need::Required) {
    read(key, need, numberRule("deg"), [&](const Entry& e, const std::string& field) {
      if (auto x = toNumber(e.value, field, "deg")) out = *x * kRadPerDeg;
    });
  }

  /// A point [x, y, z] in the file's hardpoint_unit.
  void point(std::string_view key, Vec3& out, Need need = Need::Required) {
    const std::string rule = "a point [x, y, z] in " + reader_.unit_name;
    read(key, need, rule, [&](const Entry& e, const std::string& field) {
      const YAML::Node& v = e.value;
      if (!v.IsSequence() || v.size() != 3) {
        reader_.fail(v.Mark(), field, describe(v), rule);
        return;
      }
      Vec3 p;
      bool ok = true;
      for (std::size_t i = 0; i < 3; ++i) {
        const auto c = toNumber(v[i], field, reader_.unit_name, std::string(1, "xyz"[i]) + " = ");
        ok = ok && c.has_value();
        p[static_cast<Eigen::Index>(i)] = c.value_or(0.0) / reader_.unit_per_metre;
      }
      if (ok) out = p;
    });
  }

  void text(std::string_view key, std::string& out) {
    read(key, Need::Required, "a string", [&](const Entry& e, const std::string& field) {
      if (e.value.IsScalar() && !e.value.Scalar().empty()) {
        out = e.value.Scalar();
      } else {
        reader_.fail(e.value.Mark(), field, describe(e.value), "a non-empty string");
      }
    });
  }

  /// A required string that must be one of `options`; returns it when it is.
  std::optional<std::string> choice(std::string_view key,
                                    std::initializer_list<std::string_view> options) {
    std::string rule;
    for (const auto option : options) rule += (rule.empty() ? "" : " or ") + std::string(option);
    std::optional<std::string> chosen;
    read(key, Need::Required, rule, [&](const Entry& e, const std::string& field) {
      const bool valid = e.value.IsScalar() && std::find(options.begin(), options.end(),
                                                         e.value.Scalar()) != options.end();
      if (valid) {
        chosen = e.value.Scalar();
      } else {
        reader_.fail(e.value.Mark(), field, describe(e.value), rule);
      }
    });
    return chosen;
  }

  /// Runs `read_map(MapView&)` on the nested map `key`; returns whether it was there.
  template <typename ReadFn>
  bool map(std::string_view key, ReadFn&& read_map, Need need = Need::Required) {
    bool present = false;
    read(key, need, "a map", [&](const Entry& e, const std::string& field) {
      if (!e.value.IsMap()) {
        reader_.fail(e.value.Mark(), field, describe(e.value), "a map");
        return;
      }
      // Problems about the map as a whole point at its key, where it is introduced.
      MapView child(reader_, e.value, field, e.key.Mark());
      read_map(child);
      child.rejectUnknownKeys();
      present = true;
    });
    return present;
  }

  void rejectUnknownKeys() const {
    std::set<std::string> seen;
    for (const auto& entry : node_) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : describe(entry.first);
      const YAML::Mark mark = entry.first.Mark();
      if (!seen.insert(key).second) {
        reader_.report(mark, field(key), "a duplicate key",
                       "each key once (the first occurrence is the one used)");
      } else if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
        const auto suggestion = closestKey(key, known_);
        reader_.report(mark, field(key), "an unknown key",
                       suggestion ? "a key of " + where() + "; did you mean " + *suggestion + "?"
                                  : "one of the keys of " + where() + ": " + knownList());
      }
    }
  }

 private:
  struct Entry {
    YAML::Node key;
    YAML::Node value;
  };

  std::string field(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  std::string where() const { return path_.empty() ? "the top level" : path_; }
  std::string knownList() const {
    std::string out;
    for (const auto& k : known_) out += (out.empty() ? "" : ", ") + k;
    return out;
  }

  /// The first entry with this key; also registers the key as known.
  std::optional<Entry> find(std::string_view key) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
    for (const auto& entry : node_) {
      if (entry.first.IsScalar() && entry.first.Scalar() == key) {
        return Entry{entry.first, entry.second};
      }
    }
    return std::nullopt;
  }

  /// Finds `key`, reports it if required and absent, else hands the entry to `convert`.
  /// An explicit null counts as absent.
  template <typename ConvertFn>
  void read(std::string_view key, Need need, std::string_view rule, ConvertFn&& convert) {
    const auto entry = find(key);
    const std::string name = field(key);
    if (!entry || entry->value.IsNull()) {
      if (need == Need::Required) {
        // A null value's own mark is past the end of its line; its key's is where it is.
        reader_.fail(entry ? entry->key.Mark() : mark_, name,
                     entry ? "null" : "nothing (key missing)", rule);
      }
      return;
    }
    reader_.remember(name, entry->value.Mark());
    convert(*entry, name);
  }

  std::optional<double> toNumber(const YAML::Node& v, const std::string& name,
                                 std::string_view unit, const std::string& label = "") {
    const std::string got = label + describe(v);
    // A quoted scalar is a string in YAML, even when its text is a number.
    const auto x = v.IsScalar() && v.Tag() != "!" ? parseNumber(v.Scalar()) : std::nullopt;
    if (!x) {
      reader_.fail(v.Mark(), name, got, numberRule(unit));
      return std::nullopt;
    }
    if (!std::isfinite(*x)) {
      reader_.fail(v.Mark(), name, got,
                   "a finite number" + (unit.empty() ? "" : " in " + std::string(unit)));
      return std::nullopt;
    }
    return x;
  }

  Reader& reader_;
  YAML::Node node_;
  std::string path_;
  YAML::Mark mark_;
  std::vector<std::string> known_;
};

// ---- sections -------------------------------------------------------------------------

template <typename PointEnum>
constexpr const auto& pointNames();
template <>
constexpr const auto& pointNames<FrontPoint>() {
  return kFrontPointNames;
}
template <>
constexpr const auto& pointNames<RearPoint>() {
  return kRearPointNames;
}

/// Left hardpoints need every name; right ones override any subset of the mirrored left.
template <typename PointEnum>
void readPoints(MapView& m, PointSet<PointEnum>& points, Need need) {
  const auto& names = pointNames<PointEnum>();
  for (std::size_t i = 0; i < names.size(); ++i) m.point(names[i], points[i], need);
}

void readAlignment(MapView& m, Alignment& alignment, Need need) {
  m.angle("toe_deg", alignment.toe, need);
  m.angle("camber_deg", alignment.camber, need);
}

template <typename Corner>
struct CornerTraits;

/// A corner's optional link length and its file key.
template <typename Corner>
struct LengthField {
  std::string_view key;
  std::optional<double> Corner::*member;
};

template <>
struct CornerTraits<FrontCornerSpec> {
  using Point = FrontPoint;
  static constexpr std::array<LengthField<FrontCornerSpec>, 1> lengths{
      {{"tie_rod_length", &FrontCornerSpec::tie_rod_length}}};
};

template <>
struct CornerTraits<RearCornerSpec> {
  using Point = RearPoint;
  static constexpr std::array<LengthField<RearCornerSpec>, 2> lengths{
      {{"lower_link_length", &RearCornerSpec::lower_link_length},
       {"upper_link_length", &RearCornerSpec::upper_link_length}}};
};

/// Both corners of an axle: the left as written, the right mirrored from it and then
/// overridden by the `*_right` keys.
template <typename Corner>
std::array<Corner, 2> readCorners(MapView& section) {
  using Traits = CornerTraits<Corner>;
  using Point = typename Traits::Point;
  Corner left;
  section.map("hardpoints", [&](MapView& m) { readPoints<Point>(m, left.points, Need::Required); });
  section.map("alignment", [&](MapView& m) { readAlignment(m, left.alignment, Need::Required); });
  for (const auto& [key, member] : Traits::lengths) section.number(key, "m", left.*member);

  Corner right = left;
  for (auto& p : right.points) p = mirrorY(p);
  section.map(
      "hardpoints_right", [&](MapView& m) { readPoints<Point>(m, right.points, Need::Optional); },
      Need::Optional);
  section.map(
      "alignment_right", [&](MapView& m) { readAlignment(m, right.alignment, Need::Optional); },
      Need::Optional);
  for (const auto& [key, member] : Traits::lengths) {
    section.number(std::string(key) + "_right", "m", right.*member);
  }
  return {left, right};
}

SpringSpec readSpring(MapView& section) {
  SpringSpec spring;
  section.map("spring", [&](MapView& m) { m.number("stiffness", "N/m", spring.stiffness); });
  return spring;
}

DamperSpec readDamper(MapView& section) {
  DamperSpec damper;
  section.map("damper", [&](MapView& m) { m.number("damping", "N·s/m", damper.damping); });
  return damper;
}

std::optional<BumpStopSpec> readBumpStop(MapView& section) {
  BumpStopSpec stop;
  const bool present = section.map(
      "bump_stop",
      [&](MapView& m) {
        m.number("clearance", "m", stop.clearance);
        m.number("stiffness", "N/m", stop.stiffness);
      },
      Need::Optional);
  return present ? std::optional(stop) : std::nullopt;
}

FrontSuspensionSpec readFront(MapView& m) {
  FrontSuspensionSpec front;
  m.choice("suspension", {"double_wishbone"});
  front.corners = readCorners<FrontCornerSpec>(m);
  m.angle("lca_rotation_range_deg", front.lca_rotation_range);
  front.spring = readSpring(m);
  front.damper = readDamper(m);
  m.map("anti_roll_bar",
        [&](MapView& bar) { bar.number("stiffness", "N·m/rad", front.anti_roll_bar.stiffness); });
  front.bump_stop = readBumpStop(m);
  return front;
}

RearSuspensionSpec readRear(MapView& m) {
  RearSuspensionSpec rear;
  m.choice("suspension", {"four_link_rigid_axle"});
  rear.corners = readCorners<RearCornerSpec>(m);
  rear.spring = readSpring(m);
  rear.damper = readDamper(m);
  rear.bump_stop = readBumpStop(m);
  return rear;
}

SteeringSpec readSteering(MapView& m) {
  SteeringSpec steering;
  for (const auto& [key, unit, member] : fields::kSteering) m.number(key, unit, steering.*member);
  return steering;
}

/// Inertia about the CG in chassis axes; the products are the tensor's off-diagonal
/// elements and default to zero.
Mat3 readInertia(MapView& m) {
  struct Element {
    std::string_view key;
    Eigen::Index row, col;
    Need need;
  };
  static constexpr std::array<Element, 6> kElements{{{"ixx", 0, 0, Need::Required},
                                                     {"iyy", 1, 1, Need::Required},
                                                     {"izz", 2, 2, Need::Required},
                                                     {"ixy", 0, 1, Need::Optional},
                                                     {"ixz", 0, 2, Need::Optional},
                                                     {"iyz", 1, 2, Need::Optional}}};
  Mat3 inertia = Mat3::Zero();
  for (const auto& e : kElements) {
    double value = 0.0;
    m.number(e.key, "kg·m²", value, e.need);
    inertia(e.row, e.col) = inertia(e.col, e.row) = value;
  }
  return inertia;
}

RigidBodySpec readBody(MapView& m) {
  RigidBodySpec body;
  m.number("mass", "kg", body.mass);
  m.point("cg", body.cg);
  m.map("inertia", [&](MapView& i) { body.inertia = readInertia(i); });
  return body;
}

WheelInertiaSpec readWheel(MapView& m) {
  WheelInertiaSpec wheel;
  m.number("mass", "kg", wheel.mass);
  m.number("spin_inertia", "kg·m²", wheel.spin_inertia);
  m.number("transverse_inertia", "kg·m²", wheel.transverse_inertia);
  return wheel;
}

MassSpec readBodies(MapView& m) {
  struct SideBody {
    std::string_view key;
    std::array<RigidBodySpec, 2> MassSpec::*member;
  };
  static constexpr std::array<SideBody, 3> kSideBodies{
      {{"lca", &MassSpec::lca}, {"uca", &MassSpec::uca}, {"knuckle", &MassSpec::knuckle}}};
  MassSpec masses;
  m.map("chassis", [&](MapView& b) { masses.chassis = readBody(b); });
  for (const auto& [key, member] : kSideBodies) {
    m.map(key, [&](MapView& b) {
      RigidBodySpec left = readBody(b);
      RigidBodySpec right{left.mass, mirrorY(left.cg), mirrorY(left.inertia)};
      masses.*member = {left, right};
    });
  }
  m.map("rear_axle", [&](MapView& b) { masses.rear_axle = readBody(b); });
  m.map("front_wheel", [&](MapView& b) { masses.front_wheel = readWheel(b); });
  m.map("rear_wheel", [&](MapView& b) { masses.rear_wheel = readWheel(b); });
  return masses;
}

TyreSpec readTyre(MapView& m) {
  TyreSpec tyre;
  for (const auto& [key, unit, member] : fields::kTyre) m.number(key, unit, tyre.*member);
  return tyre;
}

/// hardpoint_unit comes first: every point read after it is scaled by it.
void readHardpointUnit(MapView& top, Reader& reader) {
  if (top.choice("hardpoint_unit", {"m", "mm"}) == "mm") {
    reader.unit_per_metre = 1000.0;
    reader.unit_name = "mm";
  }
}

VehicleSpec readVehicle(Reader& reader, const YAML::Node& root) {
  VehicleSpec spec;
  const YAML::Mark root_mark = root.IsDefined() && !root.IsNull() ? root.Mark() : YAML::Mark();
  if (!root.IsMap()) {
    reader.fail(root_mark, std::string(kDocument), describe(root),
                "a map with schema: " + std::string(kSchema));
    return spec;
  }
  MapView top(reader, root, "", root_mark);
  top.choice("schema", {kSchema});
  top.text("name", spec.name);
  readHardpointUnit(top, reader);
  top.map("front", [&](MapView& m) { spec.front = readFront(m); });
  top.map("steering", [&](MapView& m) { spec.steering = readSteering(m); });
  top.map("rear", [&](MapView& m) { spec.rear = readRear(m); });
  top.map("bodies", [&](MapView& m) { spec.masses = readBodies(m); });
  top.map("tyres", [&](MapView& m) {
    m.map("front", [&](MapView& t) { spec.tyres.front = readTyre(t); });
    m.map("rear", [&](MapView& t) { spec.tyres.rear = readTyre(t); });
  });
  top.rejectUnknownKeys();
  return spec;
}

}  // namespace

VehicleFileError::VehicleFileError(std::string file, std::vector<std::string> problems)
    : std::runtime_error("vehicle file " + file + ": " + std::to_string(problems.size()) +
                         " problem(s):" + joinLines(problems)),
      file_(std::move(file)),
      problems_(std::move(problems)) {}

VehicleSpec parseVehicleText(std::string_view yaml_text, const std::string& source_name) {
  Reader reader(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    reader.syntaxError(e);
    throw reader.error();
  }
  VehicleSpec spec = readVehicle(reader, root);
  reader.addValidation(validateVehicle(spec));
  if (!reader.ok()) throw reader.error();
  return spec;
}

VehicleSpec loadVehicleFile(const std::filesystem::path& path) { return loadVehicleFileWithDigest(path).spec; }

LoadedVehicle loadVehicleFileWithDigest(const std::filesystem::path& path) {
  const std::string name = path.string();
  const auto cannotRead = [&](int error) {
    return VehicleFileError(
        name, {name + ": cannot read the file: " + std::generic_category().message(error)});
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw cannotRead(EISDIR);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw cannotRead(errno != 0 ? errno : ENOENT);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw cannotRead(errno != 0 ? errno : EIO);
  // One read serves both, so the digest is of exactly the bytes that were parsed.
  const std::string bytes = text.str();
  return {parseVehicleText(bytes, name), sha256OfBytes(bytes)};
}

}  // namespace steercal
