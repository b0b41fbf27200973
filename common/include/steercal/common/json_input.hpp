#pragma once
// The JSON side of the input-file layer (input_error.hpp has the format). nlohmann::json
// alone keeps no line numbers and merges a key written twice, so JsonReader parses through
// its SAX interface: it records the line and column of every key and array element, and
// reports duplicate keys. A JsonObject then reads one object, like YamlMap: every accessor
// names a key it knows, unknown keys are reported with the near key, and a missing or
// malformed value is reported and read as nothing, so the reader goes on to the end.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "steercal/common/enum_names.hpp"
#include "steercal/common/input_error.hpp"

namespace steercal {

using InputJson = nlohmann::ordered_json;

/// A value as the file wrote it, short enough for a one-line message; nullptr is a key
/// that is missing.
std::string describeJson(const InputJson* value);

class JsonObject;

class JsonReader {
 public:
  explicit JsonReader(InputProblems& problems) : problems_(problems) {}

  /// The document; a syntax error is a problem, and then there is nothing to read.
  std::optional<InputJson> parse(std::string_view text);
  /// The document's top-level object, which the reader keeps, with its "schema" checked
  /// against `schema` (`rule` is the rule a wrong one breaks). A syntax error throws Error
  /// at once, since there is nothing more to read. Defined below JsonObject.
  template <typename Error>
  JsonObject document(std::string_view text, std::string_view schema, const std::string& rule);

  /// Where the field was written: its key (or array element), else its nearest parent's.
  InputPosition positionOf(const std::string& field) const;
  void fail(const std::string& field, std::string_view got, std::string_view rule);
  InputProblems& problems() { return problems_; }

 private:
  InputProblems& problems_;
  std::map<std::string, InputPosition> positions_;
  std::optional<InputJson> root_;
};

/// One JSON object at a dotted path. An absent object (its problem already reported) reads
/// nothing and reports nothing more.
class JsonObject {
 public:
  JsonObject(JsonReader& reader, const InputJson* node, std::string path);

  bool present() const { return node_ != nullptr; }
  std::optional<double> number(std::string_view key);  // finite
  std::optional<int> integer(std::string_view key, int min, int max);
  std::optional<std::string> text(std::string_view key);
  std::optional<bool> boolean(std::string_view key);
  template <typename Enum, std::size_t N>
  std::optional<Enum> choice(std::string_view key, const EnumNames<Enum, N>& table) {
    std::string rule;
    for (const auto& entry : table)
      rule += (rule.empty() ? "one of '" : ", '") + std::string(entry.name) + "'";
    const InputJson* v = find(key, rule);
    if (v == nullptr) return std::nullopt;
    const auto chosen =
        v->is_string() ? enumValue(table, v->get_ref<const std::string&>()) : std::nullopt;
    if (!chosen) fail(key, rule);
    return chosen;
  }
  /// The nested object `key` (absent, after a problem, if it is not an object).
  JsonObject object(std::string_view key, bool required = true);
  /// A list of objects; element i reads as `key[i]`.
  std::vector<JsonObject> objects(std::string_view key, bool required = true);
  /// A list of finite numbers, of exactly `count` if given; `rule` names what it is.
  std::optional<std::vector<double>> numbers(std::string_view key, std::optional<std::size_t> count,
                                             std::string_view rule);
  std::optional<std::vector<std::string>> texts(std::string_view key);
  /// An object of named values whose names are free (no unknown keys).
  std::optional<std::vector<std::pair<std::string, double>>> namedNumbers(std::string_view key);
  std::optional<std::map<std::string, std::string>> namedTexts(std::string_view key);

  /// The value of `key` (registering it as known), or nullptr.
  const InputJson* value(std::string_view key);
  /// A problem with the value of `key`, shown as written.
  void fail(std::string_view key, std::string_view rule);
  /// A problem with this object as a whole, or with a part of it (`field` relative to it).
  void failHere(std::string_view part, std::string_view got, std::string_view rule);

  void rejectUnknownKeys() const;
  std::string field(std::string_view key) const;
  JsonReader& reader() { return reader_; }

 private:
  /// The value of `key`, registered as known; a missing key is a problem.
  const InputJson* find(std::string_view key, std::string_view rule, bool required = true);
  std::string where() const { return path_.empty() ? "the top level" : path_; }

  JsonReader& reader_;
  const InputJson* node_;
  std::string path_;
  std::vector<std::string> known_;
};

template <typename Error>
JsonObject JsonReader::document(std::string_view text, std::string_view schema,
                                const std::string& rule) {
  root_ = parse(text);
  if (!root_) problems_.throwIfAny<Error>();
  JsonObject doc(*this, &*root_, "");
  if (const auto written = doc.text("schema"); written && *written != schema)
    doc.fail("schema", rule);
  return doc;
}

}  // namespace steercal
