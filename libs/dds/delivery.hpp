#pragma once
// How samples reach a service without waiting in the DDS history, for the readers on the control
// loop's critical path (a tick's perception frame, its command batches, its signal states).
//
// Waiting on Fast DDS's own notification (DataReader::wait_for_unread_message) costs two wake-ups
// per sample: the receive thread signals the waiter while it still holds the reader's mutex, so
// the woken thread blocks at once on that mutex until the receive thread lets go of it. Both
// listeners here run on the receive thread instead: ArrivalQueue takes the samples, queues them
// under a mutex of its own, releases it and then wakes the waiter (one wake-up, and the waiter
// never touches the reader's mutex); SampleHandler hands each sample to a function there and
// then (no wake-up at all).
//
// A waiter that expects its answer within microseconds (the simulator, a tick's commands) may
// poll before it blocks: the wake-up of a blocked thread is a large share of a loopback round
// trip on a busy host, and a thread that yields while it polls leaves the core to whoever needs it.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace eco::dds {

// Takes every sample the reader holds, handing each valid one to `use`.
template <typename T, typename Use>
void take_each(eprosima::fastdds::dds::DataReader* reader, Use use) {
  T sample;
  eprosima::fastdds::dds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) use(sample);
  }
}

template <typename T>
class ArrivalQueue final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  // At most `capacity` samples wait here (the reader's max_samples): beyond it the oldest go, as
  // they would from a full keep-last history, so a reader whose thread stalls cannot grow without
  // bound.
  void set_capacity(std::size_t capacity) {
    std::lock_guard lock(mutex_);
    capacity_ = capacity;
  }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    std::vector<T> arrived;
    take_each<T>(reader, [&](const T& sample) { arrived.push_back(sample); });
    push(std::move(arrived));
  }

  // Queues samples and wakes the waiter (what the receive thread does with those it took).
  void push(std::vector<T> arrived) {
    if (arrived.empty()) return;
    {
      std::lock_guard lock(mutex_);
      for (auto& s : arrived) queue_.push_back(std::move(s));
      while (capacity_ > 0 && queue_.size() > capacity_) queue_.pop_front();
      queued_.store(true, std::memory_order_release);
    }
    arrival_.notify_all();
  }

  std::vector<T> take() {
    std::lock_guard lock(mutex_);
    std::vector<T> out(std::make_move_iterator(queue_.begin()),
                       std::make_move_iterator(queue_.end()));
    queue_.clear();
    queued_.store(false, std::memory_order_release);
    return out;
  }

  // Polls for up to `spin` (yielding the core between looks), then blocks for the rest of
  // `timeout`; true when a sample is queued.
  bool wait(std::chrono::nanoseconds timeout,
            std::chrono::nanoseconds spin = std::chrono::nanoseconds::zero()) {
    const auto start = std::chrono::steady_clock::now();
    const auto spin_until = start + std::min(spin, timeout);
    while (std::chrono::steady_clock::now() < spin_until) {
      if (queued_.load(std::memory_order_acquire)) return true;
      std::this_thread::yield();
    }
    timeout -= std::chrono::steady_clock::now() - start;
    std::unique_lock lock(mutex_);
    return arrival_.wait_for(lock, timeout, [&] { return !queue_.empty(); });
  }

 private:
  std::mutex mutex_;
  std::condition_variable arrival_;
  std::deque<T> queue_;
  std::atomic<bool> queued_{false};  // !queue_.empty(), for a waiter that polls without the mutex
  std::size_t capacity_ = 0;         // 0: unbounded, until set_capacity
};

// Each sample to `handle` on the receive thread, for work per sample that is short and never
// waits (eco-spat turning a signal state into SPaT). It must not block: the same thread delivers
// the participant's other samples.
template <typename T>
class SampleHandler final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit SampleHandler(std::function<void(const T&)> handle) : handle_(std::move(handle)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    take_each<T>(reader, handle_);
  }

 private:
  std::function<void(const T&)> handle_;
};

}  // namespace eco::dds
