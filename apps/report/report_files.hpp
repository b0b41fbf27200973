#pragma once
// A report's files (data, gnuplot scripts, figures, the Markdown page), kept in memory until
// the command commits them with its other outputs as one OutputFileSet: a full disk or a
// failing gnuplot leaves no partial report, and no report without the outputs it describes.

#include <filesystem>
#include <map>
#include <string>

#include "steercal/common/atomic_file.hpp"

namespace steercal::report {

class ReportFiles {
 public:
  explicit ReportFiles(std::filesystem::path directory) : directory_(std::move(directory)) {}

  /// A file of the report, by its name in the report's directory.
  void add(const std::string& name, std::string bytes) { files_[name] = std::move(bytes); }
  /// Runs gnuplot on the script `name` in a private scratch directory holding the files so
  /// far, and keeps every file it makes there (the figures). Throws std::runtime_error with
  /// gnuplot's messages if it fails.
  void render(const std::string& script);
  /// Opens every file in `outputs`, under the report's directory.
  void addTo(OutputFileSet& outputs) const;

  const std::filesystem::path& directory() const { return directory_; }

 private:
  std::filesystem::path directory_;
  std::map<std::string, std::string> files_;
};

}  // namespace steercal::report
