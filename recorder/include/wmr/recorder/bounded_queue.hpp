#pragma once
// A bounded multi-producer queue between the DDS listener threads and the recorder's writer
// thread. A push onto a full queue is refused and counted (never silent, never blocking the
// listener); Close() lets the consumer drain what is left and then stop.
//
// Batching: a push wakes the consumer only when the queue reaches its wake threshold (a quarter
// of the capacity) or is closed; a consumer that calls PopBatch with a short wait takes whatever
// accumulated in one lock. At thousands of samples a second this turns one futex wake and one
// context switch per sample into one per batch (recorder/README.md, "CPU").
#include <vector>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>

namespace wmr::recorder {

template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity)
      : capacity_(capacity), wake_threshold_(std::max<std::size_t>(1, capacity / 4)) {
    if (capacity == 0) throw std::invalid_argument("BoundedQueue: capacity 0");
  }
  BoundedQueue(const BoundedQueue&) = delete;
  BoundedQueue& operator=(const BoundedQueue&) = delete;

  // False (and counted in overflows()) when the queue is full or closed. Never blocks for long.
  bool TryPush(T item) {
    {
      std::lock_guard lock(mutex_);
      if (closed_ || items_.size() >= capacity_) {
        ++overflows_;
        return false;
      }
      items_.push_back(std::move(item));
      if (items_.size() > high_water_) high_water_ = items_.size();
      if (items_.size() != wake_threshold_) return true;
    }
    cv_.notify_one();
    return true;
  }

  // Queues `item` even when the queue is full (never when closed): for the rare items that must
  // not be lost (the recorder's control requests). False only when closed.
  bool ForcePush(T item) {
    {
      std::lock_guard lock(mutex_);
      if (closed_) return false;
      items_.push_back(std::move(item));
      if (items_.size() > high_water_) high_water_ = items_.size();
    }
    cv_.notify_one();
    return true;
  }

  // Moves every queued item (oldest first) into `out` (cleared first), waiting up to `wait` for
  // the wake threshold or Close(). Returns the number of items; 0 when none came.
  // The items leave the queue in one swap: the producers never wait for the batch to be moved.
  std::size_t PopBatch(std::vector<T>& out, std::chrono::nanoseconds wait) {
    out.clear();
    std::deque<T> taken;
    {
      std::unique_lock lock(mutex_);
      cv_.wait_for(lock, wait, [this] { return closed_ || items_.size() >= wake_threshold_; });
      taken.swap(items_);
    }
    out.reserve(taken.size());
    for (T& item : taken) out.push_back(std::move(item));
    return out.size();
  }

  // The oldest item, waiting up to `timeout`; empty on timeout, or when closed and drained.
  std::optional<T> Pop(std::chrono::nanoseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [this] { return closed_ || !items_.empty(); });
    if (items_.empty()) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    return item;
  }

  // Refuses further pushes and wakes the consumer.
  void Close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }

  bool closed_and_empty() const {
    std::lock_guard lock(mutex_);
    return closed_ && items_.empty();
  }
  std::uint64_t overflows() const {
    std::lock_guard lock(mutex_);
    return overflows_;
  }
  std::size_t high_water() const {
    std::lock_guard lock(mutex_);
    return high_water_;
  }
  std::size_t capacity() const noexcept { return capacity_; }

 private:
  const std::size_t capacity_;
  const std::size_t wake_threshold_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> items_;
  bool closed_ = false;
  std::uint64_t overflows_ = 0;
  std::size_t high_water_ = 0;
};

}  // namespace wmr::recorder
