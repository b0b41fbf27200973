#include "steercal/common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include "steercal/common/output_cleanup.hpp"

namespace steercal {
namespace fs = std::filesystem;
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

/// The target with its symbolic links followed, also a dangling one (whose target is
/// created). At most 40 links, as the kernel allows.
fs::path followLinks(fs::path path) {
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(path, ec))) return path;
    const fs::path next = fs::read_symlink(path, ec);
    if (ec) fail("follow the symbolic link", path, ec.value());
    path = next.is_absolute() ? next : path.parent_path() / next;
  }
  fail("follow the symbolic link", path, ELOOP);
}

enum class Destination { RegularOrNew, WriteThrough };

/// What the path is, its links followed by the kernel (so /dev/stdout, a link into /proc
/// that names a pipe, is the pipe).
Destination classify(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec && status.type() != fs::file_type::not_found) fail("examine the output", path, ec.value());
  switch (status.type()) {
    case fs::file_type::not_found:
    case fs::file_type::regular:
      return Destination::RegularOrNew;
    case fs::file_type::character:
    case fs::file_type::fifo:
      return Destination::WriteThrough;
    case fs::file_type::directory:
      fail("write the output", path, EISDIR);
    default:
      throw std::runtime_error("cannot write the output '" + path.string() +
                               "': it is neither a regular file, nor a character device, nor a "
                               "FIFO, and steercal replaces only regular files");
  }
}

}  // namespace

class DescriptorBuffer final : public std::streambuf {
 public:
  explicit DescriptorBuffer(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof buffer_); }
  ~DescriptorBuffer() override { close(); }

  /// Writes what is buffered; false (with error() set) if any write failed.
  bool drain() {
    for (const char* at = pbase(); at < pptr();) {
      const ssize_t n = ::write(fd_, at, static_cast<std::size_t>(pptr() - at));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        if (error_ == 0) error_ = n < 0 ? errno : EIO;
        break;
      }
      at += n;
    }
    setp(buffer_, buffer_ + sizeof buffer_);
    return error_ == 0;
  }
  int fd() const { return fd_; }
  int error() const { return error_; }
  /// Closes the descriptor (once); a failing close counts as an error.
  void close() {
    if (fd_ < 0) return;
    if (::close(fd_) != 0 && error_ == 0) error_ = errno;
    fd_ = -1;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  int fd_;
  int error_ = 0;
  char buffer_[1 << 16];
};

namespace {

int openOutput(const fs::path& path, int flags) {
  int fd;
  do fd = ::open(path.c_str(), flags | O_WRONLY | O_CLOEXEC, 0644);
  while (fd < 0 && errno == EINTR);
  return fd;
}

}  // namespace

AtomicOutputFile::AtomicOutputFile(std::filesystem::path target) : stream_(nullptr) {
  // A device or FIFO is opened by the path given; only a file to be replaced has its links
  // followed by hand, to find the directory its temporary goes in.
  const Destination kind = classify(target);
  destination_ =
      kind == Destination::WriteThrough ? std::move(target) : followLinks(std::move(target));
  if (kind == Destination::WriteThrough) {
    const int fd = openOutput(destination_, 0);
    if (fd < 0) fail("open the output", destination_, errno);
    buffer_ = std::make_unique<DescriptorBuffer>(fd);
  } else {
    temporary_ = temporaryPathFor(destination_);
    cleanup_slot_ = registerTemporary(temporary_);
    const int fd = openOutput(temporary_, O_CREAT | O_EXCL);
    if (fd < 0) {
      const int error = errno;
      unregisterTemporary(cleanup_slot_);
      fail("create output file", temporary_, error);
    }
    buffer_ = std::make_unique<DescriptorBuffer>(fd);
    // The replacement keeps the replaced file's permissions (and owner, where allowed).
    struct stat existing {};
    if (::stat(destination_.c_str(), &existing) == 0) {
      ::fchmod(fd, existing.st_mode & 07777);
      [[maybe_unused]] const int owner = ::fchown(fd, existing.st_uid, existing.st_gid);
    }
  }
  stream_.rdbuf(buffer_.get());
}

AtomicOutputFile::~AtomicOutputFile() {
  buffer_->close();
  if (committed_ || temporary_.empty()) return;
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
  unregisterTemporary(cleanup_slot_);
}

void AtomicOutputFile::sync() {
  if (synced_) return;
  const fs::path& written = temporary_.empty() ? destination_ : temporary_;
  buffer_->drain();
  if (buffer_->error() != 0) fail("write", written, buffer_->error());
  if (!stream_) fail("write", written, EIO);
  // Data must reach the disk before the rename makes it visible under the real name (a
  // device or FIFO has nothing to sync).
  if (!temporary_.empty() && ::fsync(buffer_->fd()) != 0) fail("sync", temporary_, errno);
  buffer_->close();
  if (buffer_->error() != 0) fail("write", written, buffer_->error());
  synced_ = true;
}

void AtomicOutputFile::commit() {
  sync();
  if (!temporary_.empty()) {
    if (std::rename(temporary_.c_str(), destination_.c_str()) != 0)
      fail("rename onto", destination_, errno);
    unregisterTemporary(cleanup_slot_);
  }
  committed_ = true;
}

std::ostream& OutputFileSet::add(const std::filesystem::path& target) {
  files_.push_back(std::make_unique<AtomicOutputFile>(target));
  return files_.back()->stream();
}

void OutputFileSet::commit() {
  for (auto& file : files_) file->sync();
  for (auto& file : files_) file->commit();
}

bool isWrittenThrough(const std::filesystem::path& target) {
  return classify(target) == Destination::WriteThrough;
}

void writeFileAtomically(const std::filesystem::path& target, std::string_view contents) {
  AtomicOutputFile file(target);
  file.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  file.commit();
}

}  // namespace steercal
