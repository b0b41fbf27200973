#pragma once
// An advisory lock on an output directory, so that two runs never write into the same one
// at once (docs/reliability.md). The lock is a POSIX record lock on DIR/.steercal.lock,
// held while the object lives; the kernel drops it when the process ends, however it ends,
// so a stale lock file never blocks a later run.

#include <filesystem>
#include <stdexcept>

namespace steercal {

/// Another process holds the directory's lock.
class DirectoryLockedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DirectoryLock {
 public:
  /// Takes the lock on `directory` (which must exist), or throws DirectoryLockedError naming
  /// the process that holds it, or std::runtime_error if the lock file cannot be opened.
  explicit DirectoryLock(const std::filesystem::path& directory);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace steercal
