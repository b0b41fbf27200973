#include "steercal/common/yaml_input.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <system_error>
#include <utility>

namespace steercal {
namespace {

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

/// A plain (unquoted) scalar: a quoted one is a string in YAML, whatever its text.
bool plainScalar(const YAML::Node& v) {
  return v.IsScalar() && v.Tag() != "!";
}

bool withinScope(std::string_view field, std::string_view scope) {
  if (scope.empty() || field == scope) return true;
  return field.starts_with(scope) && (field[scope.size()] == '.' || field[scope.size()] == ' ');
}

}  // namespace

InputPosition positionOf(const YAML::Mark& mark) {
  if (mark.is_null()) return {};
  return {mark.line + 1, mark.column + 1};
}

namespace {

/// Appends node's text to `out` and stops as soon as `out` is longer than a message shows:
/// the walk is bounded by the length of its output, so aliases that nest a sequence in
/// itself many times over (a "billion laughs" file) cost no more than a short value.
void appendYaml(const YAML::Node& node, std::string& out, std::size_t limit) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
      out += "nothing";
      return;
    case YAML::NodeType::Null:
      out += "null";
      return;
    case YAML::NodeType::Map:
      out += "a map";
      return;
    case YAML::NodeType::Scalar:
      out += node.Tag() == "!" ? "\"" + node.Scalar() + "\"" : node.Scalar();
      return;
    case YAML::NodeType::Sequence:
      out += "[";
      for (std::size_t i = 0; i < node.size() && out.size() <= limit; ++i) {
        if (i) out += ", ";
        appendYaml(node[i], out, limit);
      }
      out += "]";
      return;
  }
}

}  // namespace

std::string describeYaml(const YAML::Node& node) {
  std::string out;
  appendYaml(node, out, kMaxShownValue);
  return shownValue(std::move(out));
}

// ---- YamlReader -----------------------------------------------------------------------

YamlReader::YamlReader(InputProblems& problems, Conventions conventions)
    : problems_(problems), conventions_(std::move(conventions)) {}

std::string YamlReader::scopeOf(const std::string& field) const {
  if (conventions_.failure_scope) return conventions_.failure_scope(field);
  return field.substr(0, field.find('.'));
}

void YamlReader::fail(const YAML::Mark& mark, const std::string& field, std::string_view got,
                      std::string_view rule) {
  failed_.insert(scopeOf(field));
  report(mark, field, got, rule);
}

void YamlReader::report(const YAML::Mark& mark, std::string_view field, std::string_view got,
                        std::string_view rule) {
  problems_.add(positionOf(mark), field, got, rule);
}

void YamlReader::check(const std::string& field, std::string_view got, std::string_view rule) {
  const bool echoes_failure = std::any_of(
      failed_.begin(), failed_.end(), [&](const auto& scope) { return withinScope(field, scope); });
  if (!echoes_failure) report(markOf(field), field, got, rule);
}

YAML::Mark YamlReader::markOf(const std::string& field) const {
  for (std::string path = field.substr(0, field.find(' ')); !path.empty();) {
    std::vector<std::string> candidates{path};
    if (conventions_.twin) candidates.push_back(conventions_.twin(path));
    for (const auto& candidate : candidates) {
      if (auto it = marks_.find(candidate); it != marks_.end()) return it->second;
    }
    const std::size_t dot = path.rfind('.');
    path = dot == std::string::npos ? "" : path.substr(0, dot);
  }
  const auto top = marks_.find("");
  return top != marks_.end() ? top->second : YAML::Mark::null_mark();
}

namespace {

/// Where each document of a stream starts, and where its root node is (the null mark for a
/// null root, as YAML::Node::Mark has it), from yaml-cpp's events, without building nodes.
class YamlDocumentStarts : public YAML::EventHandler {
 public:
  struct Document {
    YAML::Mark start;
    YAML::Mark root = YAML::Mark::null_mark();
    bool has_root = false;
  };
  std::vector<Document> documents;

  void OnDocumentStart(const YAML::Mark& mark) override { documents.push_back({mark}); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { root(YAML::Mark::null_mark()); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { root(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    root(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    root(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    root(mark);
  }
  void OnMapEnd() override {}

 private:
  void root(const YAML::Mark& mark) {
    Document& d = documents.back();
    if (d.has_root) return;
    d.root = mark;
    d.has_root = true;
  }
};

}  // namespace

std::optional<YAML::Node> YamlReader::loadDocument(std::string_view text) {
  // Not YAML::LoadAll: in yaml-cpp 0.7 (Debian 12's), a token that cannot start a node, such
  // as a ',' outside a flow collection (",", "a\n,"), gives a null document without being
  // consumed, so LoadAll collects null documents until memory runs out (yaml-cpp issue 1040,
  // fixed after 0.8; found by fuzz/maneuver.cpp). So the documents are counted with the
  // event parser, which stops at a document that starts where the one before it did (every
  // real document consumes a token), and only the first is built, with YAML::Load.
  const std::string yaml(text);
  YamlDocumentStarts stream;
  YAML::Node first;
  try {
    std::istringstream in(yaml);
    YAML::Parser parser(in);
    // Three documents tell a second document from a token the parser is stuck at.
    while (stream.documents.size() < 3 && parser.HandleNextDocument(stream)) {
      const auto& d = stream.documents;
      if (d.size() < 2 || d[d.size() - 1].start.pos != d[d.size() - 2].start.pos) continue;
      const YAML::Mark at = d.back().start;
      const auto index = static_cast<std::size_t>(at.pos);
      const std::string token = index < yaml.size() ? yaml.substr(index, 1) : "";
      report(at, "YAML syntax", "'" + token + "' where no value can start", "well-formed YAML");
      return std::nullopt;
    }
    first = YAML::Load(yaml);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's depth guard stops the parser's recursion but says only "bad file".
    const std::string limit = std::to_string(e.depth() - 1);
    report(e.mark, "YAML syntax", "sequences and maps nested more than " + limit + " deep",
           "at most " + limit + " levels of nesting");
    return std::nullopt;
  } catch (const YAML::Exception& e) {
    report(e.mark, "YAML syntax", "\"" + e.msg + "\"", "well-formed YAML");
    return std::nullopt;
  }
  if (stream.documents.size() > 1) {
    report(stream.documents[1].root, "document 2", "a second YAML document",
           "one document per file");
  }
  return first;
}

// ---- YamlMap --------------------------------------------------------------------------

YamlMap::YamlMap(YamlReader& reader, const YAML::Node& node, std::string path, YAML::Mark mark)
    : reader_(reader), node_(node), path_(std::move(path)), mark_(mark) {
  reader_.remember(path_, mark_);
}

void YamlMap::number(std::string_view key, std::string_view unit, double& out, Need need,
                     double scale) {
  read(key, need, numberRule(unit),
       [&](const YAML::Node&, const YAML::Node& v, const std::string& f) {
         if (auto x = toNumber(v, f, unit)) out = *x * scale;
       });
}

void YamlMap::number(std::string_view key, std::string_view unit, std::optional<double>& out) {
  read(key, Need::Optional, numberRule(unit),
       [&](const YAML::Node&, const YAML::Node& v, const std::string& f) {
         if (auto x = toNumber(v, f, unit)) out = *x;
       });
}

void YamlMap::numbers(std::string_view key, std::string_view unit, std::vector<double>& out,
                      std::size_t min_count, double scale) {
  const std::string rule = "a list of at least " + std::to_string(min_count) + " numbers";
  read(key, Need::Required, rule,
       [&](const YAML::Node&, const YAML::Node& v, const std::string& f) {
         if (!v.IsSequence() || v.size() < min_count) {
           reader_.fail(v.Mark(), f, describeYaml(v), rule);
           return;
         }
         std::vector<double> values;
         for (std::size_t i = 0; i < v.size(); ++i) {
           const auto x = toNumber(v[i], f + "[" + std::to_string(i) + "]", unit);
           if (x) values.push_back(*x * scale);
         }
         if (values.size() == v.size()) out = std::move(values);
       });
}

void YamlMap::boolean(std::string_view key, bool& out, Need need) {
  constexpr std::string_view rule = "true or false";
  read(key, need, rule, [&](const YAML::Node&, const YAML::Node& v, const std::string& f) {
    bool value = false;
    if (plainScalar(v) && YAML::convert<bool>::decode(v, value)) {
      out = value;
    } else {
      reader_.fail(v.Mark(), f, describeYaml(v), rule);
    }
  });
}

void YamlMap::text(std::string_view key, std::string& out, Need need) {
  read(key, need, "a string", [&](const YAML::Node&, const YAML::Node& v, const std::string& f) {
    if (v.IsScalar() && !v.Scalar().empty()) {
      out = v.Scalar();
    } else {
      reader_.fail(v.Mark(), f, describeYaml(v), "a non-empty string");
    }
  });
}

std::optional<std::string> YamlMap::choice(std::string_view key,
                                           std::initializer_list<std::string_view> options) {
  std::vector<std::string> names(options.begin(), options.end());
  const std::string rule = orList(names);
  std::optional<std::string> chosen;
  read(key, Need::Required, rule,
       [&](const YAML::Node&, const YAML::Node& v, const std::string& f) {
         const bool valid =
             v.IsScalar() && std::find(names.begin(), names.end(), v.Scalar()) != names.end();
         if (valid) {
           chosen = v.Scalar();
         } else {
           reader_.fail(v.Mark(), f, describeYaml(v), rule);
         }
       });
  return chosen;
}

bool YamlMap::has(std::string_view key) {
  const auto entry = find(key);
  return entry && !entry->value.IsNull();
}

std::optional<double> YamlMap::toNumber(const YAML::Node& v, const std::string& name,
                                        std::string_view unit, const std::string& label) {
  const std::string got = label + describeYaml(v);
  const auto x = plainScalar(v) ? parseNumber(v.Scalar()) : std::nullopt;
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

void YamlMap::fail(std::string_view key, std::string_view rule, std::optional<std::size_t> index) {
  const auto entry = find(key);
  if (!entry) {
    reader_.fail(mark_, field(key), describeYaml(YAML::Node()), rule);
    return;
  }
  const bool element = index && entry->value.IsSequence() && *index < entry->value.size();
  const YAML::Node v = element ? entry->value[*index] : entry->value;
  const std::string name = field(key) + (element ? "[" + std::to_string(*index) + "]" : "");
  reader_.fail(v.Mark(), name, describeYaml(v), rule);
}

void YamlMap::rejectUnknownKeys() const {
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const std::string key =
        entry.first.IsScalar() ? entry.first.Scalar() : describeYaml(entry.first);
    const YAML::Mark mark = entry.first.Mark();
    if (!seen.insert(key).second) {
      reader_.report(mark, field(key), "a duplicate key", kDuplicateKeyRule);
    } else if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      reader_.report(mark, field(key), "an unknown key", unknownKeyRule(key, known_, where()));
    }
  }
}

std::string YamlMap::field(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::optional<YamlMap::Entry> YamlMap::find(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  for (const auto& entry : node_) {
    if (entry.first.IsScalar() && entry.first.Scalar() == key) {
      return Entry{entry.first, entry.second};
    }
  }
  return std::nullopt;
}

}  // namespace steercal
