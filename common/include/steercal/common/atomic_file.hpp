#pragma once
// Outputs are written atomically: to a temporary file beside the target, then renamed over
// it. An interrupted run leaves either the old file or the new one, never half of one.

#include <filesystem>
#include <fstream>
#include <string_view>

#include "steercal/common/file_bytes.hpp"  // readFileBytes, the reading side

namespace steercal {

class AtomicOutputFile {
 public:
  /// Opens a temporary file in the target's directory. Throws std::runtime_error naming
  /// the path if it cannot be created.
  explicit AtomicOutputFile(std::filesystem::path target);
  ~AtomicOutputFile();  // removes the temporary file unless commit() succeeded
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return stream_; }
  /// Flushes and syncs the temporary file to disk. Throws on any I/O failure. Sync every
  /// file of a set before committing any, so that the set changes together.
  void sync();
  /// Syncs (if not done yet) and renames onto the target. Throws on any I/O failure.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream stream_;
  bool synced_ = false;
  bool committed_ = false;
};

/// Convenience for small files.
void writeFileAtomically(const std::filesystem::path& target, std::string_view contents);

}  // namespace steercal
