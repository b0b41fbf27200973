#include "report/gnuplot.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace steercal::report {

void runGnuplot(const std::filesystem::path& script) {
  const std::filesystem::path directory = script.parent_path().empty() ? "." : script.parent_path();
  const std::filesystem::path log = directory / (script.filename().string() + ".log");
  const std::string command = "cd '" + directory.string() + "' && gnuplot '" +
                              script.filename().string() + "' > '" + log.filename().string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream messages;
  messages << in.rdbuf();
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const bool missing = WIFEXITED(status) && WEXITSTATUS(status) == 127;
    throw std::runtime_error(missing ? "gnuplot is not installed (Debian package gnuplot-nox); "
                                       "it is needed to render the report's plots"
                                     : "gnuplot failed on '" + script.string() + "':\n" + messages.str());
  }
  std::error_code ignored;
  std::filesystem::remove(log, ignored);
}

std::string gnuplotNumber(double value) {
  if (!std::isfinite(value)) return "?";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

}  // namespace steercal::report
