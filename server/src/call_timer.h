// CallTimer: one thread that runs short callbacks at given times (the per-call idle timeout and
// maximum duration), so that no call holds a thread to wait for its timers. Callbacks run on
// the timer's thread, one at a time, outside its lock; they must not block.
//
//   CallTimer timer;
//   auto h = timer.schedule(Clock::now() + 30s, [weak] { if (auto c = weak.lock()) ...; });
//   timer.cancel(h);   // no-op once it ran
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <utility>

namespace amesh::server {

class CallTimer {
 public:
  using Clock = std::chrono::steady_clock;
  struct Handle {
    Clock::time_point at{};
    std::uint64_t id = 0;  // 0: nothing scheduled
  };

  CallTimer();
  ~CallTimer();  // pending callbacks are dropped, not run
  CallTimer(const CallTimer&) = delete;
  CallTimer& operator=(const CallTimer&) = delete;

  Handle schedule(Clock::time_point at, std::function<void()> fn);
  void cancel(const Handle& h);
  std::size_t pending() const;

 private:
  void run();

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::pair<Clock::time_point, std::uint64_t>, std::function<void()>> due_;
  std::uint64_t next_id_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace amesh::server
