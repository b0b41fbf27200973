#pragma once
// SHA-256 digests for provenance: outputs record the digest of the input they came from.

#include <filesystem>
#include <string>
#include <string_view>

namespace steercal {

/// Lower-case hex SHA-256 of some bytes.
std::string sha256OfBytes(std::string_view bytes);

/// Lower-case hex SHA-256 of a file's bytes. Throws std::runtime_error if unreadable.
std::string sha256OfFile(const std::filesystem::path& path);

}  // namespace steercal
