#pragma once
// The YAML side of the input-file layer (input_error.hpp has the format). A YamlReader
// collects a file's problems and remembers where each field was written; a YamlMap reads
// one map of it. Every accessor names a key it knows, so after the map has been read the
// keys nobody asked for are reported as unknown (with the near key), and a key written twice
// as a duplicate. An explicit null counts as absent. A quoted scalar is a string, never a
// number or a bool.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "steercal/common/enum_names.hpp"
#include "steercal/common/input_error.hpp"

namespace steercal {

enum class Need { Required, Optional };

InputPosition positionOf(const YAML::Mark& mark);

/// A node as the user wrote it, short enough for a one-line message.
std::string describeYaml(const YAML::Node& node);

/// Collects problems and remembers where in the file each field was written.
class YamlReader {
 public:
  /// The part of the file a failure at a field makes unreliable for later checks (default:
  /// its top-level section); and a field's twin whose mark stands in for it (a value
  /// mirrored from another key; default: none).
  struct Conventions {
    std::function<std::string(const std::string&)> failure_scope;
    std::function<std::string(const std::string&)> twin;
  };

  explicit YamlReader(InputProblems& problems, Conventions conventions = {});

  /// A value that cannot be used; also marks its part of the file as unreliable.
  void fail(const YAML::Mark& mark, const std::string& field, std::string_view got,
            std::string_view rule);
  /// A problem that leaves the values read intact (unknown or duplicate keys).
  void report(const YAML::Mark& mark, std::string_view field, std::string_view got,
              std::string_view rule);
  /// A check made after reading (validation): placed at the field's mark, and dropped if
  /// the field's part of the file already failed, where it would only echo that failure.
  void check(const std::string& field, std::string_view got, std::string_view rule);

  void remember(const std::string& field, const YAML::Mark& mark) { marks_.emplace(field, mark); }
  /// The field's own mark, else its twin's, else the nearest parent's.
  YAML::Mark markOf(const std::string& field) const;

  /// The file's one document. A second document is a problem (the first is returned); a
  /// syntax error is one too, and then there is nothing to read.
  std::optional<YAML::Node> loadDocument(std::string_view text);

  InputProblems& problems() { return problems_; }

 private:
  std::string scopeOf(const std::string& field) const;

  InputProblems& problems_;
  Conventions conventions_;
  std::map<std::string, YAML::Mark> marks_;
  std::set<std::string> failed_;
};

/// One YAML map at a dotted path.
class YamlMap {
 public:
  YamlMap(YamlReader& reader, const YAML::Node& node, std::string path, YAML::Mark mark);

  /// A finite number, times `scale` (a unit conversion: degrees to radians, km/h to m/s).
  void number(std::string_view key, std::string_view unit, double& out, Need need = Need::Required,
              double scale = 1.0);
  /// Optional value, set only when present (so it can override an inherited one).
  void number(std::string_view key, std::string_view unit, std::optional<double>& out);
  /// A list of at least `min_count` finite numbers, each times `scale`.
  void numbers(std::string_view key, std::string_view unit, std::vector<double>& out,
               std::size_t min_count, double scale = 1.0);
  void boolean(std::string_view key, bool& out, Need need = Need::Optional);
  void text(std::string_view key, std::string& out, Need need = Need::Required);
  /// A required string that must be one of `options`; returns it when it is.
  std::optional<std::string> choice(std::string_view key,
                                    std::initializer_list<std::string_view> options);
  /// A name from an enum's table.
  template <typename Enum, std::size_t N>
  std::optional<Enum> choice(std::string_view key, const EnumNames<Enum, N>& table) {
    std::optional<Enum> chosen;
    const std::string rule = enumChoices(table);
    read(key, Need::Required, rule,
         [&](const YAML::Node&, const YAML::Node& v, const std::string& field) {
           chosen = v.IsScalar() && v.Tag() != "!" ? enumValue(table, v.Scalar()) : std::nullopt;
           if (!chosen) reader_.fail(v.Mark(), field, describeYaml(v), rule);
         });
    return chosen;
  }

  /// Runs `read_map(YamlMap&)` on the nested map `key`; returns whether it was there.
  template <typename ReadFn>
  bool map(std::string_view key, ReadFn&& read_map, Need need = Need::Required) {
    bool present = false;
    read(key, need, "a map",
         [&](const YAML::Node& k, const YAML::Node& v, const std::string& field) {
           if (!v.IsMap()) {
             reader_.fail(v.Mark(), field, describeYaml(v), "a map");
             return;
           }
           // Problems about the map as a whole point at its key, where it is introduced.
           YamlMap child(reader_, v, field, k.Mark());
           read_map(child);
           child.rejectUnknownKeys();
           present = true;
         });
    return present;
  }

  /// Finds `key`, reports it if required and absent, else hands (key node, value node,
  /// field) to `convert`.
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
    convert(entry->key, entry->value, name);
  }

  /// Whether `key` is present and not null; registers it as known.
  bool has(std::string_view key);
  /// A finite number, or a problem at the node.
  std::optional<double> toNumber(const YAML::Node& v, const std::string& field,
                                 std::string_view unit, const std::string& label = "");
  /// A problem with the value of `key` as written (or of its element `index`), or at this
  /// map if the key is absent.
  void fail(std::string_view key, std::string_view rule,
            std::optional<std::size_t> index = std::nullopt);

  void rejectUnknownKeys() const;
  std::string field(std::string_view key) const;
  YamlReader& reader() { return reader_; }

 private:
  struct Entry {
    YAML::Node key;
    YAML::Node value;
  };
  std::string where() const { return path_.empty() ? "the top level" : path_; }
  /// The first entry with this key; also registers the key as known.
  std::optional<Entry> find(std::string_view key);

  YamlReader& reader_;
  YAML::Node node_;
  std::string path_;
  YAML::Mark mark_;
  std::vector<std::string> known_;
};

}  // namespace steercal
