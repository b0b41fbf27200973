#pragma once
// What no steercal message may contain, whatever the input (docs/reliability.md): a NaN or
// an infinity printed as a value, a C++ library's internal error text, or a number printed
// with every digit of DBL_MAX.

#include <string>
#include <vector>

namespace steercal::bad_inputs {

// One line per fault found in `text`, empty when it is clean. The spellings `.nan` and
// `.inf` are allowed: they are YAML's, quoted from the input file itself.
std::vector<std::string> messageFaults(const std::string& text);

}  // namespace steercal::bad_inputs
