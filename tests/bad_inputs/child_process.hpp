#pragma once
// Runs a program as a child process, without a shell: stdin from /dev/null, stdout and
// stderr captured through pipes, killed after a timeout. The bad-input suite runs the real
// steercal binary this way, so a crash is a signal, not a failed test process.

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace steercal::bad_inputs {

struct ChildResult {
  bool exited = false;     // ended by exit(), not by a signal
  int exit_code = -1;      // when exited
  int signal = 0;          // when killed by a signal
  bool timed_out = false;  // killed by us after the timeout
  double seconds = 0;
  std::string out, err;
};

// argv[0] is the program's path. The child runs in `directory`, so any file it writes to a
// relative path lands there.
ChildResult runChild(const std::vector<std::string>& argv, const std::filesystem::path& directory,
                     std::chrono::seconds timeout);

}  // namespace steercal::bad_inputs
