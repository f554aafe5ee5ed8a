// CallTimer: an ordered map of due callbacks and one thread sleeping until the earliest.
#include "call_timer.h"

namespace amesh::server {

CallTimer::CallTimer() : thread_([this] { run(); }) {}

CallTimer::~CallTimer() {
  decltype(due_) dropped;
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
    dropped.swap(due_);
  }
  cv_.notify_all();
  thread_.join();
}

CallTimer::Handle CallTimer::schedule(Clock::time_point at, std::function<void()> fn) {
  Handle h;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (stop_) return h;
    h.at = at;
    h.id = ++next_id_;
    const bool earliest = due_.empty() || at < due_.begin()->first.first;
    due_.emplace(std::pair{at, h.id}, std::move(fn));
    if (!earliest) return h;
  }
  cv_.notify_one();
  return h;
}

void CallTimer::cancel(const Handle& h) {
  if (h.id == 0) return;
  std::function<void()> fn;  // destroyed outside the lock (it may own the last reference)
  std::lock_guard<std::mutex> lk(mu_);
  const auto it = due_.find({h.at, h.id});
  if (it == due_.end()) return;
  fn = std::move(it->second);
  due_.erase(it);
}

std::size_t CallTimer::pending() const {
  std::lock_guard<std::mutex> lk(mu_);
  return due_.size();
}

void CallTimer::run() {
  std::unique_lock<std::mutex> lk(mu_);
  while (!stop_) {
    if (due_.empty()) {
      cv_.wait(lk);
      continue;
    }
    const auto at = due_.begin()->first.first;
    if (Clock::now() < at) {
      cv_.wait_until(lk, at);
      continue;
    }
    std::function<void()> fn = std::move(due_.begin()->second);
    due_.erase(due_.begin());
    lk.unlock();
    try {
      fn();
    } catch (...) {  // callbacks catch their own errors; this only keeps the thread alive
    }
    fn = nullptr;
    lk.lock();
  }
}

}  // namespace amesh::server
