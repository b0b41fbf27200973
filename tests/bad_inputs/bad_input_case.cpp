#include "bad_input_case.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <stdexcept>

namespace steercal::bad_inputs {

namespace {

// A mistake in a manifest; the loader turns it into a failing case.
struct ManifestError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string markOf(const std::string& file, const YAML::Node& node) {
  return file + ":" + std::to_string(node.Mark().line + 1);
}

void requireKeys(const YAML::Node& map, const std::set<std::string>& known, const std::string& at) {
  if (!map.IsMap()) throw ManifestError(at + ": expected a map");
  for (const auto& entry : map) {
    const std::string key = entry.first.as<std::string>();
    if (!known.count(key)) throw ManifestError(at + ": unknown key '" + key + "'");
  }
}

std::vector<std::string> strings(const YAML::Node& node, const std::string& at) {
  if (!node.IsSequence()) throw ManifestError(at + ": expected a list of strings");
  std::vector<std::string> out;
  for (const auto& item : node) out.push_back(item.as<std::string>());
  return out;
}

// `replace: [OLD, NEW]` or `replace: [[OLD, NEW], [OLD, NEW], ...]`.
std::vector<Replacement> replacements(const YAML::Node& node, const std::string& at) {
  if (!node.IsSequence() || node.size() == 0)
    throw ManifestError(at + ": replace: expected a list");
  std::vector<Replacement> out;
  if (node[0].IsScalar()) {
    const auto pair = strings(node, at);
    if (pair.size() != 2) throw ManifestError(at + ": replace: expected [OLD, NEW]");
    out.push_back({pair[0], pair[1]});
    return out;
  }
  for (const auto& item : node) {
    const auto pair = strings(item, at);
    if (pair.size() != 2) throw ManifestError(at + ": replace: expected [OLD, NEW] pairs");
    out.push_back({pair[0], pair[1]});
  }
  return out;
}

// `json: [[POINTER, RAW], [POINTER, null], ...]`: set the value, or remove the key (null).
std::vector<JsonEdit> jsonEdits(const YAML::Node& node, const std::string& at) {
  if (!node.IsSequence()) throw ManifestError(at + ": json: expected a list of [POINTER, RAW]");
  std::vector<JsonEdit> out;
  for (const auto& item : node) {
    if (!item.IsSequence() || item.size() != 2)
      throw ManifestError(at + ": json: expected [POINTER, RAW] pairs");
    JsonEdit e{item[0].as<std::string>(), {}, item[1].IsNull()};
    if (!e.remove) e.raw = item[1].as<std::string>();
    out.push_back(e);
  }
  return out;
}

Derivation derivation(const YAML::Node& node, const std::string& at) {
  requireKeys(node,
              {"to", "from", "set", "text", "generate", "make", "replace", "json", "delete_lines",
               "drop_tail", "unchanged"},
              at);
  Derivation d;
  if (!node["to"]) throw ManifestError(at + ": derive: 'to' is required");
  d.to = node["to"].as<std::string>();
  int sources = 0;
  if (node["from"]) d.from = node["from"].as<std::string>(), ++sources;
  if (node["text"]) d.text = node["text"].as<std::string>(), d.has_text = true, ++sources;
  if (node["make"]) d.make = node["make"].as<std::string>(), ++sources;
  if (const YAML::Node g = node["generate"]) {
    // {KEYWORD: SIZE}: one generator with its size (a depth, a level count, bytes).
    if (!g.IsMap() || g.size() != 1) throw ManifestError(at + ": generate: expected {KIND: SIZE}");
    d.generate = g.begin()->first.as<std::string>();
    d.size = g.begin()->second.as<long long>();
    ++sources;
  }
  // A generator may feed a `from` file through @GENERATED@ in a replacement.
  if (sources != 1 && !(sources == 2 && !d.from.empty() && !d.generate.empty()))
    throw ManifestError(at + ": derive: give one of from, text, generate or make");
  if (node["set"]) d.set = node["set"].as<bool>();
  if (node["unchanged"]) d.unchanged = node["unchanged"].as<bool>();
  if (node["replace"]) d.replace = replacements(node["replace"], at);
  if (node["json"]) d.json = jsonEdits(node["json"], at);
  if (node["delete_lines"]) d.delete_lines = node["delete_lines"].as<std::vector<int>>();
  if (node["drop_tail"]) d.drop_tail = node["drop_tail"].as<long long>();
  if (d.set && (d.from.empty() || !d.replace.empty() || !d.json.empty()))
    throw ManifestError(at + ": derive: a set is copied from a prefix, without replace");
  return d;
}

BadInputCase oneCase(const YAML::Node& node, const std::string& file, const std::string& kind) {
  const std::string at = markOf(file, node);
  requireKeys(node, {"name", "args", "derive", "exit", "stderr", "timeout", "defect"}, at);
  BadInputCase c;
  c.kind = kind;
  c.where = at;
  if (!node["name"] || !node["args"] || !node["exit"] || !node["stderr"])
    throw ManifestError(at + ": a case needs name, args, exit and stderr");
  c.name = node["name"].as<std::string>();
  // The name becomes the ctest name: letters, digits and underscores only.
  const bool plain = !c.name.empty() && std::all_of(c.name.begin(), c.name.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_';
  });
  if (!plain) throw ManifestError(at + ": name '" + c.name + "': use a-z, 0-9 and _ only");
  c.args = strings(node["args"], at);
  c.exit_code = node["exit"].as<int>();
  c.stderr_has = strings(node["stderr"], at);
  if (c.stderr_has.empty()) throw ManifestError(at + ": stderr: name at least one substring");
  if (node["timeout"]) c.timeout_s = node["timeout"].as<int>();
  if (node["defect"]) c.defect = node["defect"].as<std::string>();
  if (const YAML::Node derive = node["derive"]) {
    if (!derive.IsSequence()) throw ManifestError(at + ": derive: expected a list");
    for (const auto& item : derive) c.derive.push_back(derivation(item, markOf(file, item)));
  }
  return c;
}

BadInputCase brokenManifest(const std::string& kind, const std::string& why) {
  BadInputCase c;
  c.name = "manifest_" + kind;
  std::replace_if(
      c.name.begin(), c.name.end(),
      [](char ch) { return !((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9')); }, '_');
  c.kind = kind;
  c.problem = why;
  return c;
}

}  // namespace

std::vector<BadInputCase> loadCases(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> manifests;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec))
    if (entry.path().extension() == ".yaml") manifests.push_back(entry.path());
  if (ec || manifests.empty())
    return {brokenManifest("cases", "no manifest in " + directory.string())};
  std::sort(manifests.begin(), manifests.end());

  std::vector<BadInputCase> cases;
  std::set<std::string> names;
  for (const auto& path : manifests) {
    const std::string kind = path.stem().string();
    try {
      const YAML::Node root = YAML::LoadFile(path.string());
      if (!root.IsSequence()) throw ManifestError(path.string() + ": expected a list of cases");
      for (const auto& node : root) {
        BadInputCase c = oneCase(node, path.string(), kind);
        if (!names.insert(c.name).second)
          throw ManifestError(c.where + ": the name '" + c.name + "' is used twice");
        cases.push_back(std::move(c));
      }
    } catch (const std::exception& e) {
      cases.push_back(brokenManifest(kind, e.what()));
    }
  }
  return cases;
}

}  // namespace steercal::bad_inputs
