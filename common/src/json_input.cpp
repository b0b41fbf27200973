#include "steercal/common/json_input.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace steercal {
namespace {

/// Walks the text for nlohmann's lexer and leaves behind how far it has read, so the SAX
/// handler knows where each token ends.
class CountingIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* at, const char** read_to) : at_(at), read_to_(read_to) {}
  reference operator*() const { return *at_; }
  CountingIterator& operator++() {
    *read_to_ = ++at_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const CountingIterator& other) const { return at_ == other.at_; }

 private:
  const char* at_;
  const char** read_to_;
};

enum class Token { String, Number, Literal, Bracket };

constexpr std::size_t kMaxJsonDepth = 64;

bool numberChar(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

/// Builds the document as nlohmann's DOM parser would, and records where each key and
/// array element starts.
class PositionedBuilder final : public nlohmann::json_sax<InputJson> {
 public:
  PositionedBuilder(std::string_view text, const char* const& read_to, InputJson& root,
                    std::map<std::string, InputPosition>& positions, InputProblems& problems)
      : text_(text), read_to_(read_to), root_(root), positions_(positions), problems_(problems) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') line_starts_.push_back(i + 1);
  }

  bool null() override { return add(nullptr, Token::Literal, 4) != nullptr; }
  bool boolean(bool v) override { return add(v, Token::Literal, v ? 4 : 5) != nullptr; }
  bool number_integer(number_integer_t v) override { return add(v, Token::Number) != nullptr; }
  bool number_unsigned(number_unsigned_t v) override { return add(v, Token::Number) != nullptr; }
  bool number_float(number_float_t v, const string_t&) override {
    return add(v, Token::Number) != nullptr;
  }
  bool string(string_t& v) override { return add(v, Token::String) != nullptr; }
  bool binary(binary_t&) override { return false; }  // JSON text has none
  bool start_object(std::size_t) override { return open(InputJson::object()); }
  bool start_array(std::size_t) override { return open(InputJson::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& key) override {
    Frame& top = frames_.back();
    const std::string field = join(top.path, key);
    const InputPosition at = position(tokenStart(Token::String, 0));
    if (top.node->contains(key)) {
      problems_.add(at, field, "a duplicate key", kDuplicateKeyRule);
    } else {
      positions_.emplace(field, at);
    }
    top.key = key;
    return true;
  }

  bool parse_error(std::size_t read, const std::string&,
                   const nlohmann::detail::exception& error) override {
    problems_.add(position(read > 0 ? read - 1 : 0), "JSON syntax",
                  "not valid JSON (" + std::string(error.what()) + ")", "well-formed JSON");
    return false;
  }

 private:
  struct Frame {
    InputJson* node;
    std::string path;
    std::string key;        // objects: the key of the value that comes next
    std::size_t index = 0;  // arrays: the index of the element that comes next
  };

  static std::string join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }

  std::size_t readTo() const { return static_cast<std::size_t>(read_to_ - text_.data()); }

  /// Where the token just read began, from where the lexer stopped: after a number it has
  /// read one character more; a string ends at its unescaped closing quote.
  std::size_t tokenStart(Token token, std::size_t length) const {
    std::size_t end = readTo();
    switch (token) {
      case Token::Literal:
        return end - length;
      case Token::Bracket:
        return end - 1;
      case Token::Number:
        if (end > 0 && !numberChar(text_[end - 1])) --end;
        while (end > 0 && numberChar(text_[end - 1])) --end;
        return end;
      case Token::String:
        for (std::size_t i = end - 1; i-- > 0;) {
          std::size_t backslashes = 0;
          while (backslashes < i && text_[i - 1 - backslashes] == '\\') ++backslashes;
          if (text_[i] == '"' && backslashes % 2 == 0) return i;
        }
        return 0;
    }
    return end;
  }

  InputPosition position(std::size_t offset) const {
    const auto line = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
    const std::size_t start = *(line - 1);
    return {static_cast<int>(line - line_starts_.begin()), static_cast<int>(offset - start + 1)};
  }

  /// Places a value in its parent; returns it where it now lives.
  InputJson* add(InputJson value, Token token, std::size_t length = 0) {
    if (frames_.empty()) {
      root_ = std::move(value);
      positions_.emplace("", position(tokenStart(token, length)));
      return &root_;
    }
    Frame& top = frames_.back();
    if (top.node->is_object()) {
      InputJson& slot = (*top.node)[top.key];
      slot = std::move(value);
      last_field_ = join(top.path, top.key);
      return &slot;
    }
    last_field_ = top.path + "[" + std::to_string(top.index++) + "]";
    positions_.emplace(last_field_, position(tokenStart(token, length)));
    top.node->push_back(std::move(value));
    return &top.node->back();
  }

  bool open(InputJson container) {
    // Bounded work: steercal's files nest a few levels, and a deeper one is not one of
    // them (each level also lengthens every field path below it).
    if (frames_.size() >= kMaxJsonDepth) {
      problems_.add(
          position(tokenStart(Token::Bracket, 1)), shownValue(last_field_),
          "arrays and objects nested more than " + std::to_string(kMaxJsonDepth) + " deep",
          "at most " + std::to_string(kMaxJsonDepth) + " levels of nesting");
      return false;  // stops the parser here
    }
    InputJson* node = add(std::move(container), Token::Bracket);
    frames_.push_back({node, frames_.empty() ? std::string() : last_field_, {}, 0});
    return true;
  }

  bool close() {
    frames_.pop_back();
    return true;
  }

  std::string_view text_;
  const char* const& read_to_;
  InputJson& root_;
  std::map<std::string, InputPosition>& positions_;
  InputProblems& problems_;
  std::vector<std::size_t> line_starts_{0};
  std::vector<Frame> frames_;
  std::string last_field_;
};

}  // namespace

std::string describeJson(const InputJson* value) {
  if (value == nullptr) return "nothing (key missing)";
  return shownValue(value->dump());
}

// ---- JsonReader -----------------------------------------------------------------------

std::optional<InputJson> JsonReader::parse(std::string_view text) {
  InputJson root;
  const char* read_to = text.data();
  PositionedBuilder builder(text, read_to, root, positions_, problems_);
  const CountingIterator first(text.data(), &read_to), last(text.data() + text.size(), &read_to);
  if (!InputJson::sax_parse(first, last, &builder)) return std::nullopt;
  return root;
}

InputPosition JsonReader::positionOf(const std::string& field) const {
  for (std::string path = field;;) {
    if (auto it = positions_.find(path); it != positions_.end()) return it->second;
    if (path.empty()) return {};
    const std::size_t cut = path.find_last_of(".[");
    path = cut == std::string::npos ? "" : path.substr(0, cut);
  }
}

void JsonReader::fail(const std::string& field, std::string_view got, std::string_view rule) {
  problems_.add(positionOf(field), field, got, rule);
}

// ---- JsonObject -----------------------------------------------------------------------

JsonObject::JsonObject(JsonReader& reader, const InputJson* node, std::string path)
    : reader_(reader), node_(node), path_(std::move(path)) {
  if (node_ != nullptr && !node_->is_object()) {
    reader_.fail(path_.empty() ? "document" : path_, describeJson(node_), "an object");
    node_ = nullptr;
  }
}

std::string JsonObject::field(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const InputJson* JsonObject::value(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  if (node_ == nullptr) return nullptr;
  const auto it = node_->find(key);
  return it == node_->end() ? nullptr : &*it;
}

const InputJson* JsonObject::find(std::string_view key, std::string_view rule, bool required) {
  const InputJson* v = value(key);
  if (v == nullptr && required && node_ != nullptr) {
    reader_.fail(field(key), describeJson(nullptr), rule);
  }
  return v;
}

void JsonObject::fail(std::string_view key, std::string_view rule) {
  reader_.fail(field(key), describeJson(value(key)), rule);
}

void JsonObject::failHere(std::string_view part, std::string_view got, std::string_view rule) {
  reader_.fail(part.empty() ? path_ : field(part), got, rule);
}

std::optional<double> JsonObject::number(std::string_view key) {
  constexpr std::string_view rule = "a finite number";
  const InputJson* v = find(key, rule);
  if (v == nullptr) return std::nullopt;
  if (!v->is_number() || !std::isfinite(v->get<double>())) {
    fail(key, rule);
    return std::nullopt;
  }
  return v->get<double>();
}

std::optional<int> JsonObject::integer(std::string_view key, int min, int max) {
  const std::string rule =
      "a whole number from " + std::to_string(min) + " to " + std::to_string(max);
  const InputJson* v = find(key, rule);
  if (v == nullptr) return std::nullopt;
  if (!v->is_number_integer() || v->get<long long>() < min || v->get<long long>() > max) {
    fail(key, rule);
    return std::nullopt;
  }
  return v->get<int>();
}

std::optional<std::string> JsonObject::text(std::string_view key) {
  const InputJson* v = find(key, "a string");
  if (v == nullptr) return std::nullopt;
  if (!v->is_string()) {
    fail(key, "a string");
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::optional<bool> JsonObject::boolean(std::string_view key) {
  const InputJson* v = find(key, "true or false");
  if (v == nullptr) return std::nullopt;
  if (!v->is_boolean()) {
    fail(key, "true or false");
    return std::nullopt;
  }
  return v->get<bool>();
}

JsonObject JsonObject::object(std::string_view key, bool required) {
  const InputJson* v = find(key, "an object", required);
  return {reader_, v, field(key)};
}

std::vector<JsonObject> JsonObject::objects(std::string_view key, bool required) {
  const InputJson* v = find(key, "a list of objects", required);
  std::vector<JsonObject> out;
  if (v == nullptr) return out;
  if (!v->is_array()) {
    fail(key, "a list of objects");
    return out;
  }
  for (std::size_t i = 0; i < v->size(); ++i)
    out.emplace_back(reader_, &(*v)[i], field(key) + "[" + std::to_string(i) + "]");
  return out;
}

std::optional<std::vector<double>> JsonObject::numbers(std::string_view key,
                                                       std::optional<std::size_t> count,
                                                       std::string_view rule) {
  const InputJson* v = find(key, rule);
  if (v == nullptr) return std::nullopt;
  if (!v->is_array() || (count && v->size() != *count)) {
    fail(key, rule);
    return std::nullopt;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const InputJson& x = (*v)[i];
    if (x.is_number() && std::isfinite(x.get<double>())) {
      out.push_back(x.get<double>());
    } else {
      reader_.fail(field(key) + "[" + std::to_string(i) + "]", describeJson(&x), "a finite number");
    }
  }
  if (out.size() != v->size()) return std::nullopt;
  return out;
}

std::optional<std::vector<std::string>> JsonObject::texts(std::string_view key) {
  const InputJson* v = find(key, "a list of strings");
  if (v == nullptr) return std::nullopt;
  if (!v->is_array()) {
    fail(key, "a list of strings");
    return std::nullopt;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const InputJson& x = (*v)[i];
    if (x.is_string()) {
      out.push_back(x.get<std::string>());
    } else {
      reader_.fail(field(key) + "[" + std::to_string(i) + "]", describeJson(&x), "a string");
    }
  }
  if (out.size() != v->size()) return std::nullopt;
  return out;
}

std::optional<std::vector<std::pair<std::string, double>>> JsonObject::namedNumbers(
    std::string_view key) {
  JsonObject named = object(key);
  if (!named.present()) return std::nullopt;
  std::vector<std::pair<std::string, double>> out;
  bool ok = true;
  for (const auto& [name, x] : named.node_->items()) {
    const auto number = named.number(name);
    ok = ok && number.has_value();
    if (number) out.emplace_back(name, *number);
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<std::map<std::string, std::string>> JsonObject::namedTexts(std::string_view key) {
  JsonObject named = object(key);
  if (!named.present()) return std::nullopt;
  std::map<std::string, std::string> out;
  bool ok = true;
  for (const auto& [name, x] : named.node_->items()) {
    const auto text = named.text(name);
    ok = ok && text.has_value();
    if (text) out.emplace(name, *text);
  }
  if (!ok) return std::nullopt;
  return out;
}

void JsonObject::rejectUnknownKeys() const {
  if (node_ == nullptr) return;
  for (const auto& [key, x] : node_->items()) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end())
      reader_.fail(field(key), "an unknown key", unknownKeyRule(key, known_, where()));
  }
}

}  // namespace steercal
