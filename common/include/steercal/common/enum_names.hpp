#pragma once
// One name table per enum, beside the enum: readers, writers and the command line's
// option checks (CLI::CheckedTransformer(enumNameMap(table)), CLI::IsMember(enumNameList(
// table))) all read the same table, so a name is spelt in exactly one place.

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace steercal {

template <typename Enum>
struct EnumName {
  std::string_view name;  // a string literal, so name.data() is NUL-terminated
  Enum value;
};

template <typename Enum, std::size_t N>
using EnumNames = std::array<EnumName<Enum>, N>;

/// The value's name; empty if the table lacks it.
template <typename Enum, std::size_t N>
constexpr std::string_view enumName(const EnumNames<Enum, N>& table, Enum value) {
  for (const auto& entry : table)
    if (entry.value == value) return entry.name;
  return {};
}

/// The value named `name` exactly, if any.
template <typename Enum, std::size_t N>
constexpr std::optional<Enum> enumValue(const EnumNames<Enum, N>& table, std::string_view name) {
  for (const auto& entry : table)
    if (entry.name == name) return entry.value;
  return std::nullopt;
}

template <typename Enum, std::size_t N>
std::vector<std::string> enumNameList(const EnumNames<Enum, N>& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.name);
  return names;
}

template <typename Enum, std::size_t N>
std::map<std::string, Enum> enumNameMap(const EnumNames<Enum, N>& table) {
  std::map<std::string, Enum> map;
  for (const auto& entry : table) map.emplace(entry.name, entry.value);
  return map;
}

/// "a, b or c": the names as a rule in an error message.
std::string orList(const std::vector<std::string>& names);

template <typename Enum, std::size_t N>
std::string enumChoices(const EnumNames<Enum, N>& table) {
  return orList(enumNameList(table));
}

}  // namespace steercal
