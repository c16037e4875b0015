#include "fleet_monitor/live_board.hpp"

#include <algorithm>

namespace eco::fleet_monitor {

FramePtr LiveBoard::Stream::next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [&] { return !queue_.empty() || dropped_ || closed_; });
  if (queue_.empty() || dropped_ || closed_) return nullptr;
  FramePtr f = std::move(queue_.front());
  queue_.pop_front();
  return f;
}

bool LiveBoard::Stream::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

bool LiveBoard::Stream::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

LiveBoard::LiveBoard(std::size_t max_streams, std::size_t depth)
    : max_streams_(max_streams), depth_(std::max<std::size_t>(depth, 1)) {}

LiveBoard::~LiveBoard() { close(); }

void LiveBoard::publish(LiveFrame frame) {
  std::lock_guard lock(mutex_);
  frame.sequence = ++sequence_;
  latest_ = std::make_shared<const LiveFrame>(std::move(frame));
  for (const auto& s : streams_) {
    {
      std::lock_guard stream_lock(s->mutex_);
      if (s->dropped_) continue;
      if (s->queue_.size() >= s->depth_) {
        // Its reader fell behind by `depth` frames: it gets no more rather than a backlog.
        s->dropped_ = true;
        s->queue_.clear();
        ++dropped_;
      } else {
        s->queue_.push_back(latest_);
      }
    }
    s->ready_.notify_one();
  }
}

FramePtr LiveBoard::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

std::shared_ptr<LiveBoard::Stream> LiveBoard::open_stream() {
  std::lock_guard lock(mutex_);
  if (closed_ || streams_.size() >= max_streams_) return nullptr;
  auto s = std::shared_ptr<Stream>(new Stream(depth_));
  if (latest_) s->queue_.push_back(latest_);
  streams_.push_back(s);
  return s;
}

void LiveBoard::close_stream(const std::shared_ptr<Stream>& stream) {
  std::lock_guard lock(mutex_);
  std::erase(streams_, stream);
}

void LiveBoard::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  for (const auto& s : streams_) {
    {
      std::lock_guard stream_lock(s->mutex_);
      s->closed_ = true;
    }
    s->ready_.notify_all();
  }
  streams_.clear();
}

std::size_t LiveBoard::streams() const {
  std::lock_guard lock(mutex_);
  return streams_.size();
}

std::uint64_t LiveBoard::streams_dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace eco::fleet_monitor
