#include "report/gnuplot.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace steercal::report {

void runGnuplot(const std::filesystem::path& script) {
  const std::filesystem::path directory = script.parent_path().empty() ? "." : script.parent_path();
  const std::string name = script.filename().string();
  const std::string log_name = name + ".log";
  // fork and exec rather than a shell, so that no path needs quoting.
  const pid_t child = ::fork();
  if (child < 0)
    throw std::runtime_error(std::string("cannot start gnuplot: ") + std::strerror(errno));
  if (child == 0) {
    if (::chdir(directory.c_str()) != 0) ::_exit(126);
    const int log = ::open(log_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log < 0) ::_exit(126);
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    ::execlp("gnuplot", "gnuplot", name.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  const std::filesystem::path log = directory / log_name;
  std::ifstream in(log);
  std::stringstream messages;
  messages << in.rdbuf();
  in.close();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      throw std::runtime_error(
          "gnuplot is not installed (Debian package gnuplot-nox); it is needed to render the "
          "report's plots");
    throw std::runtime_error("gnuplot failed on '" + script.string() + "':\n" + messages.str());
  }
  std::error_code ignored;
  std::filesystem::remove(log, ignored);
}

std::string gnuplotNumber(double value) {
  if (!std::isfinite(value)) return "?";
  return fmt::format("{:.9g}", value);
}

}  // namespace steercal::report
