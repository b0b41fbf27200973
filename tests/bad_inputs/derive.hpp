#pragma once
// The inputs a bad-input case makes before it runs: placeholders expanded, bundled files
// edited by exact text replacement, generated contents (deep nesting, alias bombs, huge
// files) and sockets.

#include <filesystem>
#include <map>
#include <string>

#include "bad_input_case.hpp"

namespace steercal::bad_inputs {

// @DATA@, @FILES@, @WORK@, @OUT@, @FIXTURE@ and their directories.
using Placeholders = std::map<std::string, std::string>;

std::string expand(std::string text, const Placeholders& placeholders);

// Makes the file; throws std::runtime_error naming the derivation's problem (a `from` text
// not found exactly once, a missing source, an unknown generator). Relative `from` paths are
// relative to `source_dir`.
void derive(const Derivation& d, const Placeholders& placeholders,
            const std::filesystem::path& source_dir);

// The generator's text: nested_arrays (N deep), alias_bomb (N levels of nine aliases,
// anchored at &l0..&l{N-1} under a top-level key x_aliases), spaces (N bytes).
std::string generated(const std::string& kind, long long size);

std::string readText(const std::filesystem::path& path);

}  // namespace steercal::bad_inputs
