// WorkerPool: a fixed set of threads running submitted tasks in order (private to the server).
// The queue itself is unbounded; the service bounds it by admitting at most workers + queue
// requests at once. A task not yet started can be taken back (a cancelled queued call).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace amesh::server {

class WorkerPool {
 public:
  struct Ticket {
    std::uint64_t id = 0;
    bool waits = false;  // no worker was free when it was submitted
  };

  explicit WorkerPool(int threads) {
    for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { run(); });
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lk(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  Ticket submit(std::function<void()> task) {
    Ticket t;
    {
      std::lock_guard<std::mutex> lk(mu_);
      t.id = ++next_id_;
      t.waits = idle_ <= static_cast<int>(tasks_.size());
      tasks_.emplace_back(t.id, std::move(task));
    }
    cv_.notify_one();
    return t;
  }

  // Removes a task that no worker has started; returns it (empty when already started) so that
  // the caller destroys it outside its own locks.
  std::function<void()> take_back(std::uint64_t id) {
    std::lock_guard<std::mutex> lk(mu_);
    for (auto it = tasks_.begin(); it != tasks_.end(); ++it) {
      if (it->first != id) continue;
      std::function<void()> task = std::move(it->second);
      tasks_.erase(it);
      return task;
    }
    return {};
  }

  int size() const { return static_cast<int>(threads_.size()); }

 private:
  void run() {
    for (;;) {
      std::function<void()> task;
      {
        std::unique_lock<std::mutex> lk(mu_);
        ++idle_;
        cv_.wait(lk, [this] { return stop_ || !tasks_.empty(); });
        --idle_;
        if (tasks_.empty()) return;  // stopping, and nothing left
        task = std::move(tasks_.front().second);
        tasks_.pop_front();
      }
      task();  // tasks catch their own exceptions
    }
  }

  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::pair<std::uint64_t, std::function<void()>>> tasks_;
  std::uint64_t next_id_ = 0;
  int idle_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace amesh::server
