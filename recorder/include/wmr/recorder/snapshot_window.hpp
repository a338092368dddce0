#pragma once
// The recorder's snapshot mode as a pure state machine (no DDS, no files): it keeps the last
// `before_ns` of messages in memory (at most `max_bytes` of payload), and on a trigger at time t
// hands an event sink every buffered message with log time in [t - before_ns, t + after_ns], then
// every message that follows up to log time t + after_ns, then closes the event. A trigger while an
// event is open extends it to the later trigger's t + after_ns. recorder/README.md, "Snapshot
// mode".
//
// Messages are fed in the order the recorder's queue delivers them: log times are monotonic per
// channel but not across channels, so the window is judged by each message's own log time.
// `Item` needs `log_time` (an integer time in ns) and `data.size()` (payload bytes).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <stdexcept>
#include <string>
#include <utility>

namespace wmr::recorder {

struct SnapshotOptions {
  std::uint64_t before_ns = 0;  // kept in memory, and written before a trigger
  std::uint64_t after_ns = 0;   // written after a trigger
  std::size_t max_bytes = 0;    // payload bytes the buffer holds at most (0: no byte bound)
};

// What the window does with an event; the recorder writes a file, the tests keep a list.
template <class Item>
class SnapshotSink {
 public:
  virtual ~SnapshotSink() = default;
  virtual void OpenEvent(std::uint64_t trigger_time, const std::string& reason) = 0;
  virtual void Extend(std::uint64_t trigger_time, const std::string& reason) = 0;
  virtual void Write(const Item& item) = 0;
  // `cut_short`: the recording ended before t + after_ns.
  virtual void CloseEvent(bool cut_short) = 0;
};

struct SnapshotCounts {
  std::uint64_t events = 0;         // events opened
  std::uint64_t triggers = 0;       // triggers (each opens or extends an event)
  std::uint64_t written = 0;        // messages handed to the sink
  std::uint64_t aged_out = 0;       // dropped from the buffer for being older than before_ns
  std::uint64_t evicted_bytes = 0;  // dropped from the buffer to stay within max_bytes
};

template <class Item>
class SnapshotWindow {
 public:
  SnapshotWindow(SnapshotOptions options, SnapshotSink<Item>& sink) : o_(options), sink_(sink) {
    if (o_.before_ns == 0 && o_.after_ns == 0) {
      throw std::invalid_argument("snapshot window: before and after are both 0");
    }
  }

  // One message, in delivery order. It goes into the open event if it is in its window, and into
  // the buffer in any case: every event file holds its full `before` window, even when it
  // overlaps the file of an earlier event.
  void Add(Item item) {
    if (open_) {
      if (item.log_time <= end_) {
        sink_.Write(item);
        ++counts_.written;
      } else {
        Close(false);
      }
    }
    if (item.log_time > newest_) newest_ = item.log_time;
    bytes_ += item.data.size();
    buffer_.push_back(std::move(item));
    Trim();
  }

  // A trigger at `time` (the log-time clock). Opens an event, or extends the open one.
  void Trigger(std::uint64_t time, const std::string& reason) {
    ++counts_.triggers;
    if (open_) {
      if (time + o_.after_ns > end_) end_ = time + o_.after_ns;
      sink_.Extend(time, reason);
      return;
    }
    ++counts_.events;
    open_ = true;
    end_ = time + o_.after_ns;
    sink_.OpenEvent(time, reason);
    // The buffer's messages in [time - before, time + after] go into the event (the trigger's
    // own log time can be older than messages of other channels: later ones wait for Add's
    // successors to close the event, and are not the event's).
    const std::uint64_t from = time > o_.before_ns ? time - o_.before_ns : 0;
    for (const Item& item : buffer_) {
      if (item.log_time < from || item.log_time > end_) continue;
      sink_.Write(item);
      ++counts_.written;
    }
  }

  // The clock has passed `now` (no message may come with an earlier log time that belongs to
  // the event): closes an open event whose end is before it.
  void Tick(std::uint64_t now) {
    if (open_ && now > end_) Close(false);
  }

  // The recording ends: closes an open event, cut short.
  void Finish() {
    if (open_) Close(true);
  }

  bool event_open() const noexcept { return open_; }
  std::uint64_t event_end() const noexcept { return end_; }
  std::size_t buffered() const noexcept { return buffer_.size(); }
  std::size_t buffered_bytes() const noexcept { return bytes_; }
  const SnapshotCounts& counts() const noexcept { return counts_; }

 private:
  void Close(bool cut_short) {
    open_ = false;
    sink_.CloseEvent(cut_short);
  }

  void Trim() {
    const std::uint64_t from = newest_ > o_.before_ns ? newest_ - o_.before_ns : 0;
    while (!buffer_.empty() && buffer_.front().log_time < from) Pop(counts_.aged_out);
    while (o_.max_bytes > 0 && bytes_ > o_.max_bytes && !buffer_.empty()) {
      Pop(counts_.evicted_bytes);
    }
  }

  void Pop(std::uint64_t& counter) {
    bytes_ -= buffer_.front().data.size();
    buffer_.pop_front();
    ++counter;
  }

  SnapshotOptions o_;
  SnapshotSink<Item>& sink_;
  std::deque<Item> buffer_;
  std::size_t bytes_ = 0;
  std::uint64_t newest_ = 0;
  bool open_ = false;
  std::uint64_t end_ = 0;
  SnapshotCounts counts_;
};

}  // namespace wmr::recorder
