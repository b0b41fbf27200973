#include "message_rules.hpp"

#include <cctype>

namespace steercal::bad_inputs {

namespace {

bool isWordChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

std::string context(const std::string& text, std::size_t at) {
  const std::size_t begin = at < 40 ? 0 : at - 40;
  return "'" + text.substr(begin, 80) + "'";
}

}  // namespace

std::vector<std::string> messageFaults(const std::string& text) {
  std::vector<std::string> faults;
  std::string lower = text;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));

  // A word "nan" or "inf" (printf's spellings, also "-nan"), not part of another word.
  for (const std::string word : {"nan", "inf"}) {
    for (std::size_t at = lower.find(word); at != std::string::npos;
         at = lower.find(word, at + 1)) {
      const bool starts = at == 0 || !isWordChar(lower[at - 1]);
      const bool ends = at + word.size() == lower.size() || !isWordChar(lower[at + word.size()]);
      const bool yaml_spelling = at > 0 && lower[at - 1] == '.';
      if (starts && ends && !yaml_spelling)
        faults.push_back("a non-finite value printed as '" + word + "': " + context(text, at));
    }
  }
  for (const std::string internal :
       {"basic_filebuf", "basic_ios", "std::", "what():", "filesystem error:"})
    if (const std::size_t at = text.find(internal); at != std::string::npos)
      faults.push_back("a library's internal message (" + internal + "): " + context(text, at));

  // More than 20 digits in a row is a number printed in full (DBL_MAX has 309).
  std::size_t run = 0;
  for (std::size_t k = 0; k <= text.size(); ++k) {
    if (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) {
      ++run;
      continue;
    }
    if (run > 20)
      faults.push_back("a number of " + std::to_string(run) + " digits: " + context(text, k - run));
    run = 0;
  }
  return faults;
}

}  // namespace steercal::bad_inputs
