#include "steercal/common/file_bytes.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace steercal {
namespace {

[[noreturn]] void cannotRead(const std::filesystem::path& path, int error) {
  throw FileReadError(path.string() +
                      ": cannot read the file: " + std::generic_category().message(error));
}

}  // namespace

std::string readFileBytes(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) cannotRead(path, EISDIR);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) cannotRead(path, errno != 0 ? errno : ENOENT);
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes) {
    throw FileReadError(path.string() + ": " + std::to_string(size) + " bytes, more than the " +
                        std::to_string(max_bytes) + " an input file may have");
  }
  std::string bytes;
  if (!ec) bytes.reserve(static_cast<std::size_t>(size));
  // Read to the end, but never past the limit: a file may grow while it is read.
  char chunk[1 << 16];
  while (in && bytes.size() <= max_bytes) {
    in.read(chunk, sizeof chunk);
    bytes.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) cannotRead(path, errno != 0 ? errno : EIO);
  if (bytes.size() > max_bytes) {
    throw FileReadError(path.string() + ": more than the " + std::to_string(max_bytes) +
                        " bytes an input file may have");
  }
  return bytes;
}

}  // namespace steercal
