#include "steercal/realtime/run_recorder.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

namespace steercal::realtime {
namespace {

std::vector<std::string> inputColumnNames(const dynamics::RecordedColumns& columns) {
  std::vector<std::string> names{"t_s", dynamics::steeringColumn(columns.steering)};
  if (columns.throttle) names.insert(names.end(), {"throttle", "gear"});
  if (columns.brake) names.emplace_back("brake");
  return names;
}

}  // namespace

RunRecorder::RunRecorder(const std::filesystem::path& path,
                         const dynamics::RecordedColumns& columns, std::size_t capacity)
    : file_(path), columns_(columns), ring_(capacity) {
  const std::vector<std::string> inputs = inputColumnNames(columns);
  std::string header = dynamics::driverInputsHeader(columns);
  header.pop_back();  // its newline
  for (const dynamics::Channel& c : dynamics::channelTable()) {
    const bool input = std::find(inputs.begin(), inputs.end(), c.name) != inputs.end();
    channel_written_.push_back(!input);
    if (!input) header += fmt::format(",{}", c.name);
  }
  file_.stream() << header << '\n';
  writer_ = std::thread([this] { write(); });
}

RunRecorder::~RunRecorder() {
  done_.store(true, std::memory_order_release);
  wake_.notify_one();
  if (writer_.joinable()) writer_.join();
}

void RunRecorder::push(const RecordRow& row, const std::atomic<bool>& stop) {
  const std::size_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= ring_.size()) {
    ++waits_;
    while (head - tail_.load(std::memory_order_acquire) >= ring_.size()) {
      if (stop.load(std::memory_order_relaxed)) {
        ++dropped_;
        return;
      }
      wake_.notify_one();
      std::this_thread::yield();
    }
  }
  ring_[head % ring_.size()] = row;
  head_.store(head + 1, std::memory_order_release);
}

void RunRecorder::write() {
  std::string line;
  for (;;) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    // done_ before head_: finish() sets it after the last push, so once it reads true, the
    // head read after it holds every row.
    const bool done = done_.load(std::memory_order_acquire);
    if (tail == head_.load(std::memory_order_acquire)) {
      if (done) return;
      std::unique_lock lock(mutex_);
      // Woken by finish(), or every 2 ms to look for rows: the loop never takes the lock.
      wake_.wait_for(lock, std::chrono::milliseconds(2));
      continue;
    }
    const RecordRow& row = ring_[tail % ring_.size()];
    const AppliedControls& a = row.applied;
    line = dynamics::driverInputsRow(columns_, {a.time_s, a.steering, a.throttle, a.brake, a.gear});
    line.pop_back();
    for (std::size_t c = 0; c < row.channels.size(); ++c)
      if (channel_written_[c]) {
        line += ',';
        if (row.has_outputs) fmt::format_to(std::back_inserter(line), "{:.17g}", row.channels[c]);
      }
    line += '\n';
    tail_.store(tail + 1, std::memory_order_release);
    if (error_.empty() && !(file_.stream() << line)) error_ = "the record could not be written";
    if (error_.empty()) ++written_;
  }
}

void RunRecorder::finish() {
  done_.store(true, std::memory_order_release);
  wake_.notify_one();
  if (writer_.joinable()) writer_.join();
  if (!error_.empty()) file_.sync();  // throws the write's reason (a full disk)
  file_.commit();
}

}  // namespace steercal::realtime
