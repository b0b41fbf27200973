#pragma once
// One line of a CSV file (RFC 4180's quoting: a quoted cell may hold commas, and "" is a
// quote), for the readers of steercal's tables.

#include <string>
#include <vector>

namespace steercal {

/// The cells of one CSV line, unquoted.
std::vector<std::string> splitCsvLine(const std::string& line);

}  // namespace steercal
