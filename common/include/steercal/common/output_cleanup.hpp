#pragma once
// What an interrupted run leaves behind (docs/reliability.md): every output is written to
// a temporary file and renamed into place (atomic_file.hpp), and a SIGINT, SIGTERM or
// SIGHUP must not leave those temporaries on disk. The live temporaries are kept in one
// process-wide table that the signal handler can read: fixed slots of fixed size, so the
// handler only calls unlink(), which is async-signal-safe, before the signal's default
// action ends the process with the usual status.

#include <filesystem>

namespace steercal {

/// Installs the handlers for SIGINT, SIGTERM and SIGHUP (idempotent). The program's main()
/// calls it once.
void removeTemporariesOnSignals();

/// Enters a temporary file in the table; returns its slot, or -1 if the table is full (the
/// file is then not cleaned up on a signal, only by its owner).
int registerTemporary(const std::filesystem::path& path);
/// Takes a slot out of the table (its file was renamed or removed); -1 is ignored.
void unregisterTemporary(int slot);

}  // namespace steercal
