#include "steercal/common/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace steercal {
namespace {

std::filesystem::path temporaryPathFor(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = target;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return tmp;
}

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path, int err) {
  throw std::runtime_error("cannot " + what + " '" + path.string() + "': " + std::strerror(err));
}

}  // namespace

AtomicOutputFile::AtomicOutputFile(std::filesystem::path target)
    : target_(std::move(target)), temporary_(temporaryPathFor(target_)) {
  stream_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!stream_) fail("create output file", temporary_, errno);
}

AtomicOutputFile::~AtomicOutputFile() {
  if (committed_) return;
  stream_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void AtomicOutputFile::sync() {
  if (synced_) return;
  stream_.flush();
  if (!stream_) fail("write", temporary_, errno);
  stream_.close();
  // Data must reach the disk before the rename makes it visible under the real name.
  const int fd = ::open(temporary_.c_str(), O_RDONLY);
  if (fd < 0) fail("reopen", temporary_, errno);
  const int sync_status = ::fsync(fd);
  const int sync_errno = errno;
  ::close(fd);
  if (sync_status != 0) fail("sync", temporary_, sync_errno);
  synced_ = true;
}

void AtomicOutputFile::commit() {
  sync();
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0) fail("rename onto", target_, errno);
  committed_ = true;
}

void writeFileAtomically(const std::filesystem::path& target, std::string_view contents) {
  AtomicOutputFile file(target);
  file.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  file.commit();
}

}  // namespace steercal
