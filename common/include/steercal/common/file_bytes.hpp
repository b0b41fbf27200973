#pragma once
// The one way steercal reads a whole file: bounded, so a wrong path (a device, a huge log)
// fails with a clear message instead of filling the memory.

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace steercal {

/// Above this, a file is not one steercal wrote or would read (the largest sweep tables
/// are tens of MB).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 30;
/// The limit for the files a person writes or steercal writes for itself in YAML or JSON
/// (vehicle, maneuver, coefficient, sweep sidecar, pipeline state): a few kB each, so
/// 16 MiB is far above any real one, and /dev/zero or a log given by mistake is refused
/// after reading that much, not after filling the memory.
inline constexpr std::size_t kMaxTextInputBytes = std::size_t{16} << 20;

/// Why a file could not be read; the message names the path and the reason.
class FileReadError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The whole file as bytes. Throws FileReadError for a missing, unreadable or directory
/// path, and for a file larger than `max_bytes`.
std::string readFileBytes(const std::filesystem::path& path,
                          std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace steercal
