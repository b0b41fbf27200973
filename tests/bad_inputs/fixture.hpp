#pragma once
// The valid files that coefficient and sweep cases derive from (@FIXTURE@): a small sweep of
// the reference car and the eq. 19 and eq. 20 sets fitted to it, made by steercal itself.
// ctest runs each case in its own process, so the set is made once and kept for later
// processes, keyed on the steercal binary, under a lock.

#include <filesystem>

namespace steercal::bad_inputs {

// Holds sweep.csv (and its sidecar sweep.json) and the sets eq20_{delta,gamma}_{left,right}
// and eq19_{...}, so a prefix is `@FIXTURE@/eq20`. Throws std::runtime_error with the
// failing command and its output.
std::filesystem::path fixtureDirectory(const std::filesystem::path& steercal,
                                       const std::filesystem::path& data_dir,
                                       const std::filesystem::path& parent);

}  // namespace steercal::bad_inputs
