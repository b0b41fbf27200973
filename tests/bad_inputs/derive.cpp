#include "derive.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace steercal::bad_inputs {

namespace {

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

// A listening-less Unix socket: a file the kernel will not let steercal open or replace.
void makeSocket(const std::filesystem::path& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.string().size() >= sizeof address.sun_path)
    throw std::runtime_error("socket path too long: " + path.string());
  std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  const int rc = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address);
  const int bind_errno = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("bind " + path.string() + ": " + std::strerror(bind_errno));
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++count;
  return count;
}

// Each edited value becomes a unique string token in the dump, then the token becomes the raw
// text, so the raw text may be anything, valid JSON or not.
std::string editedJson(const std::string& text, const std::vector<JsonEdit>& edits,
                       const std::string& generated_text) {
  nlohmann::ordered_json doc = nlohmann::ordered_json::parse(text);
  std::vector<std::pair<std::string, std::string>> tokens;
  for (const JsonEdit& e : edits) {
    const nlohmann::ordered_json::json_pointer pointer(e.pointer);
    if (e.remove) {
      if (!doc.contains(pointer)) throw std::runtime_error("json: no " + e.pointer + " to remove");
      auto& parent = doc[pointer.parent_pointer()];
      if (parent.is_array())
        parent.erase(std::stoul(pointer.back()));
      else
        parent.erase(pointer.back());
      continue;
    }
    const std::string token = "@@RAW" + std::to_string(tokens.size()) + "@@";
    doc[pointer] = token;
    std::string raw = e.raw;
    if (const std::size_t at = raw.find("@GENERATED@"); at != std::string::npos)
      raw.replace(at, 11, generated_text);
    tokens.emplace_back("\"" + token + "\"", raw);
  }
  std::string out = doc.dump(2) + "\n";
  for (const auto& [token, raw] : tokens) out.replace(out.find(token), token.size(), raw);
  return out;
}

std::string withoutLines(const std::string& text, const std::vector<int>& lines,
                         const std::string& to) {
  std::string out;
  int line = 1;
  std::size_t found = 0;
  for (std::size_t start = 0; start < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', start), text.size() - 1) + 1;
    if (std::find(lines.begin(), lines.end(), line) == lines.end())
      out.append(text, start, end - start);
    else
      ++found;
    start = end;
  }
  if (found != lines.size())
    throw std::runtime_error("derive " + to + ": delete_lines beyond the file");
  return out;
}

}  // namespace

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string expand(std::string text, const Placeholders& placeholders) {
  for (const auto& [key, value] : placeholders)
    for (std::size_t at = text.find(key); at != std::string::npos;
         at = text.find(key, at + value.size()))
      text.replace(at, key.size(), value);
  return text;
}

std::string generated(const std::string& kind, long long size) {
  if (size <= 0 || size > (1LL << 30)) throw std::runtime_error("generate: size out of range");
  const auto n = static_cast<std::size_t>(size);
  if (kind == "nested_arrays") return std::string(n, '[') + std::string(n, ']');
  if (kind == "spaces") return std::string(n, ' ') + "\n";
  if (kind == "alias_bomb") {
    // Each level a list of nine aliases of the one below: level N-1 stands for 9^N scalars.
    std::string text = "x_aliases:\n  bomb_0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
    for (std::size_t level = 1; level < n; ++level) {
      const std::string below = "*l" + std::to_string(level - 1);
      text += "  bomb_" + std::to_string(level) + ": &l" + std::to_string(level) + " [" + below;
      for (int k = 1; k < 9; ++k) text += ", " + below;
      text += "]\n";
    }
    return text;
  }
  throw std::runtime_error("generate: unknown generator '" + kind +
                           "' (nested_arrays, spaces or alias_bomb)");
}

void derive(const Derivation& d, const Placeholders& placeholders,
            const std::filesystem::path& source_dir) {
  const std::filesystem::path to = expand(d.to, placeholders);
  if (!d.make.empty()) {
    if (d.make != "socket") throw std::runtime_error("make: only 'socket' is known");
    std::filesystem::create_directories(to.parent_path());
    makeSocket(to);
    return;
  }
  std::filesystem::path from = expand(d.from, placeholders);
  if (!d.from.empty() && from.is_relative()) from = source_dir / from;
  if (d.set) {
    for (const char* file :
         {"_delta_left.json", "_delta_right.json", "_gamma_left.json", "_gamma_right.json"})
      writeText(to.string() + file, readText(from.string() + file));
    return;
  }
  const std::string gen = d.generate.empty() ? std::string() : generated(d.generate, d.size);
  std::string text = d.has_text       ? expand(d.text, placeholders)
                     : d.from.empty() ? gen
                                      : readText(from);
  for (const Replacement& r : d.replace) {
    const std::size_t count = occurrences(text, r.old_text);
    if (count != 1)
      throw std::runtime_error(
          "derive " + d.to + ": '" + r.old_text + "' occurs " + std::to_string(count) +
          " times in " + (d.from.empty() ? std::string("the text") : from.string()) + ", not once");
    std::string replacement = expand(r.new_text, placeholders);
    if (const std::size_t at = replacement.find("@GENERATED@"); at != std::string::npos)
      replacement.replace(at, 11, gen);
    text.replace(text.find(r.old_text), r.old_text.size(), replacement);
  }
  if (!d.json.empty()) text = editedJson(text, d.json, gen);
  if (!d.delete_lines.empty()) text = withoutLines(text, d.delete_lines, d.to);
  if (d.drop_tail < 0 || static_cast<std::size_t>(d.drop_tail) > text.size())
    throw std::runtime_error("derive " + d.to + ": drop_tail beyond the file's size");
  text.resize(text.size() - static_cast<std::size_t>(d.drop_tail));
  writeText(to, text);
}

}  // namespace steercal::bad_inputs
