#include "can_to_ros/core/queue_source.h"

#include <chrono>

namespace can_to_ros {

QueueFrameSource::QueueFrameSource(size_t capacity, std::string name)
    : capacity_(capacity > 0 ? capacity : 1), name_(std::move(name)) {}

void QueueFrameSource::push(const Frame& frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(frame);
  }
  cv_.notify_one();
}

void QueueFrameSource::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  cv_.notify_all();
}

ReadStatus QueueFrameSource::read(Frame* frame, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  // The timeout bounds a blocking wait only; no logic depends on the clock.
  const auto timeout = std::chrono::duration<double>(timeout_s > 0 ? timeout_s : 0.0);
  cv_.wait_for(lock, timeout, [this] { return !queue_.empty() || closed_; });
  if (!queue_.empty()) {
    *frame = queue_.front();
    queue_.pop_front();
    return ReadStatus::kFrame;
  }
  return closed_ ? ReadStatus::kEnd : ReadStatus::kTimeout;
}

std::string QueueFrameSource::describe() const { return name_; }

uint64_t QueueFrameSource::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

}  // namespace can_to_ros
