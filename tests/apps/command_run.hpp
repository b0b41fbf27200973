#pragma once
// Runs a steercal command line in the test's own process through runCommandLine, capturing
// what the command writes to std::cout and std::cerr (C stdio output goes to the real
// stdout).

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "steercal/commands.hpp"

namespace steercal::cli::testing {

struct CommandRun {
  int code;
  std::string out, err;
};

inline CommandRun run(std::vector<std::string> args) {
  args.insert(args.begin(), "steercal");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  auto* old_out = std::cout.rdbuf(out.rdbuf());
  auto* old_err = std::cerr.rdbuf(err.rdbuf());
  const int code = runCommandLine(static_cast<int>(argv.size()), argv.data());
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  return {code, out.str(), err.str()};
}

}  // namespace steercal::cli::testing
