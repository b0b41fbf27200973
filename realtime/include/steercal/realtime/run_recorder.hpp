#pragma once
// `drive --record run.csv` (docs/realtime.md, "Recording and replay"): one row per step, the
// inputs the step applied from its start and the outputs at that time, written by a thread of
// its own so that the disk never holds up the loop. The input columns come first, named and
// written as `simulate --record-inputs` writes them (17 significant digits), so that
// `simulate --inputs run.csv` replays the run bit for bit; then every output channel of
// `simulate` whose name is not an input column's, also at 17 digits. A live run's record ends
// with a row of inputs alone: the last sample, a step beyond the run, on whose line the last
// step ended (live_steering.hpp). The file appears, atomically, when the recorder is
// finished.

#include <array>
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "steercal/common/atomic_file.hpp"
#include "steercal/dynamics/vehicle/channels.hpp"
#include "steercal/dynamics/vehicle/driver_inputs.hpp"
#include "steercal/realtime/live_vehicle.hpp"

namespace steercal::realtime {

struct RecordRow {
  AppliedControls applied;
  std::array<double, dynamics::kChannelCount> channels{};
  bool has_outputs = true;  // false: the last row, the sample beyond the run (empty cells)
};

class RunRecorder {
 public:
  /// Opens the output; `capacity` rows may wait to be written (allocated now).
  RunRecorder(const std::filesystem::path& path, const dynamics::RecordedColumns& columns,
              std::size_t capacity = 16384);
  ~RunRecorder();  // stops the writer; without finish(), no file appears
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Queues a row, allocating nothing; waits while the queue is full (counted), unless
  /// `stop` is set: a stalled disk or FIFO must not keep the loop from its signal. Then the
  /// row is dropped (counted), and the record no longer replays the run.
  void push(const RecordRow& row, const std::atomic<bool>& stop);
  /// Writes what is queued, and commits the file. Throws on an I/O failure.
  void finish();
  long rowsWritten() const { return written_.load(); }
  long waits() const { return waits_; }
  long dropped() const { return dropped_; }

 private:
  void write();

  AtomicOutputFile file_;
  dynamics::RecordedColumns columns_;
  std::vector<bool> channel_written_;  // the channels not named as an input column
  std::vector<RecordRow> ring_;
  std::atomic<std::size_t> head_{0}, tail_{0};  // pushed and written, modulo nothing
  std::atomic<bool> done_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
  long waits_ = 0, dropped_ = 0;
  std::atomic<long> written_{0};
  std::string error_;  // the writer's, reported by finish()
  std::thread writer_;
};

}  // namespace steercal::realtime
