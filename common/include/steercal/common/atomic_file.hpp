#pragma once
// Outputs (docs/reliability.md). A regular file is written atomically: to a temporary file
// beside it, then renamed over it, so an interrupted run leaves the old file or the new
// one, never half of one, and a signal removes the temporary (output_cleanup.hpp). A
// symbolic link is followed, and its final target is replaced that way. A character
// device or a FIFO (/dev/null, /dev/stdout, a named pipe) is written through: opened and
// written in place, never replaced. Anything else (a directory, a socket, a block device)
// is refused: nothing that is not a regular file is ever renamed over.

#include <filesystem>
#include <memory>
#include <ostream>
#include <string_view>
#include <vector>

#include "steercal/common/file_bytes.hpp"  // readFileBytes, the reading side

namespace steercal {

/// The stream buffer of an output: writes to a file descriptor and keeps the first error's
/// errno, so that a full disk is reported as such (std::ofstream forgets why it failed).
class DescriptorBuffer;

class AtomicOutputFile {
 public:
  /// Opens the temporary file in the (resolved) target's directory, or the device or FIFO
  /// itself. Throws std::runtime_error naming the path and the reason if it cannot.
  explicit AtomicOutputFile(std::filesystem::path target);
  ~AtomicOutputFile();  // removes the temporary file unless commit() succeeded
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return stream_; }
  /// Flushes and syncs the temporary file to disk (a device or FIFO: flushes). Throws on
  /// any I/O failure, a full disk included. Sync every file of a set before committing any,
  /// so that the set changes together (OutputFileSet does).
  void sync();
  /// Syncs (if not done yet) and renames onto the target. Throws on any I/O failure.
  void commit();

  /// The file the output lands in: the target with its symbolic links followed.
  const std::filesystem::path& destination() const { return destination_; }

 private:
  std::filesystem::path destination_;
  std::filesystem::path temporary_;  // empty when written through
  std::unique_ptr<DescriptorBuffer> buffer_;
  std::ostream stream_;
  int cleanup_slot_ = -1;
  bool synced_ = false;
  bool committed_ = false;
};

/// A command's outputs, all written or none: every file is synced before any is renamed,
/// so a full disk or an error in any of them leaves every target as it was.
class OutputFileSet {
 public:
  /// Opens one more output of the set (see AtomicOutputFile).
  std::ostream& add(const std::filesystem::path& target);
  /// Syncs every file, then renames each onto its target.
  void commit();

 private:
  std::vector<std::unique_ptr<AtomicOutputFile>> files_;
};

/// True when `target` is a character device or a FIFO (links followed), which an output
/// writes through rather than replaces; such a target has no directory to put files beside.
bool isWrittenThrough(const std::filesystem::path& target);

/// Convenience for small files.
void writeFileAtomically(const std::filesystem::path& target, std::string_view contents);

}  // namespace steercal
