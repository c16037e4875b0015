#pragma once
// The hand-over between the monitor's DDS loop and its web dashboard: the loop publishes one
// frame per report period; HTTP threads read the latest and stream frames to their clients.
// Publishing never waits on a reader: the latest frame is swapped under a short lock, and each
// stream has a bounded queue that, once full, marks the stream dropped instead of growing (a
// slow or vanished browser loses its stream, never the monitor its pace).
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "fleet_monitor/fleet_monitor.hpp"
#include "fleet_monitor/series.hpp"
#include "fleet_monitor/service_health.hpp"

namespace eco::fleet_monitor {

struct LiveFrame {
  std::uint64_t sequence = 0;  // set by publish: 1, 2, ...
  MonitorSnapshot snapshot;
  SeriesPoint point;
  std::vector<ServiceStatus> services;
  LockstepStatus lockstep;
};

using FramePtr = std::shared_ptr<const LiveFrame>;

class LiveBoard {
 public:
  class Stream {
   public:
    // The next frame, or null after `timeout` without one, once dropped, or once the board is
    // closed (dropped() / closed() tell which).
    FramePtr next(std::chrono::milliseconds timeout);
    bool dropped() const;
    bool closed() const;

   private:
    friend class LiveBoard;
    explicit Stream(std::size_t depth) : depth_(depth) {}
    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<FramePtr> queue_;
    std::size_t depth_;
    bool dropped_ = false;
    bool closed_ = false;
  };

  // At most `max_streams` clients streaming at once; `depth` frames queued per stream.
  LiveBoard(std::size_t max_streams, std::size_t depth);
  ~LiveBoard();
  LiveBoard(const LiveBoard&) = delete;
  LiveBoard& operator=(const LiveBoard&) = delete;

  void publish(LiveFrame frame);
  FramePtr latest() const;  // null before the first frame

  // A new stream, its first frame the latest one; null when max_streams are open.
  std::shared_ptr<Stream> open_stream();
  void close_stream(const std::shared_ptr<Stream>& stream);
  // Wakes every stream as closed and refuses new ones: for shutdown.
  void close();

  std::size_t streams() const;
  std::uint64_t streams_dropped() const;

 private:
  mutable std::mutex mutex_;
  FramePtr latest_;
  std::uint64_t sequence_ = 0;
  std::vector<std::shared_ptr<Stream>> streams_;
  std::size_t max_streams_;
  std::size_t depth_;
  std::uint64_t dropped_ = 0;
  bool closed_ = false;
};

}  // namespace eco::fleet_monitor
