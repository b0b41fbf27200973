#include "report/report_files.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "report/gnuplot.hpp"
#include "steercal/common/file_bytes.hpp"

namespace steercal::report {
namespace {

/// A fresh directory under the system's temporary directory, removed with its contents when
/// this goes out of scope (a signal leaves it in /tmp, never beside the outputs).
class ScratchDirectory {
 public:
  ScratchDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "steercal-report-XXXXXX");
    if (::mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error("cannot make a scratch directory for gnuplot in " +
                               std::filesystem::temp_directory_path().string() + ": " +
                               std::strerror(errno));
    path_ = pattern;
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace

void ReportFiles::render(const std::string& script) {
  const ScratchDirectory scratch;
  for (const auto& [name, bytes] : files_) {
    std::ofstream out(scratch.path() / name, std::ios::binary);
    out << bytes;
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + (scratch.path() / name).string() + "'");
  }
  runGnuplot(scratch.path() / script);
  for (const auto& entry : std::filesystem::directory_iterator(scratch.path())) {
    const std::string name = entry.path().filename().string();
    if (!files_.contains(name)) files_[name] = readFileBytes(entry.path());
  }
}

void ReportFiles::addTo(OutputFileSet& outputs) const {
  for (const auto& [name, bytes] : files_) outputs.add(directory_ / name) << bytes;
}

}  // namespace steercal::report
