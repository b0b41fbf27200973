#pragma once
// printf-style formatting into a std::string of any length, for messages and reports.

#include <cstdio>
#include <string>

namespace steercal {

template <typename... Args>
std::string formatted(const char* pattern, Args... args) {
  const int length = std::snprintf(nullptr, 0, pattern, args...);
  if (length <= 0) return {};
  std::string text(static_cast<std::size_t>(length) + 1, '\0');
  std::snprintf(text.data(), text.size(), pattern, args...);
  text.pop_back();
  return text;
}

}  // namespace steercal
