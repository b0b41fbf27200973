#pragma once
// std::optional fields of the typed JSON records (comparison, tuning, bench files), read the
// two ways those files write them: a key left out, or a value written as null.

#include <nlohmann/json.hpp>
#include <optional>

namespace steercal {

/// json[key] as T, or nothing when the key is absent.
template <typename T>
std::optional<T> optionalMember(const nlohmann::json& json, const char* key) {
  return json.contains(key) ? std::optional<T>(json.at(key).get<T>()) : std::nullopt;
}

/// `value` as T, or nothing when it is null.
template <typename T>
std::optional<T> optionalValue(const nlohmann::json& value) {
  return value.is_null() ? std::nullopt : std::optional<T>(value.get<T>());
}

}  // namespace steercal
