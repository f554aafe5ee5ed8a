// A child process with captured stderr (for the spawned amesh-server test).
#pragma once

#include <sys/types.h>

#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace amesh::testing {

class Process {
 public:
  // Starts `argv[0]` with `argv`, the current environment plus `env`; stderr is captured.
  Process(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env = {});
  ~Process();  // kills (SIGKILL) a child still running
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool started() const { return pid_ > 0; }
  int pid() const { return static_cast<int>(pid_); }
  void signal(int sig) const;
  // Waits up to timeout_ms for the exit; its exit code, or -1 on timeout / signal death.
  int wait(int timeout_ms);
  // Waits until stderr contains `needle` (or the timeout); the stderr text so far.
  bool wait_for_output(const std::string& needle, int timeout_ms);
  std::string output() const;

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::thread reader_;
  mutable std::mutex mu_;
  std::string out_;
  bool exited_ = false;
  int code_ = -1;
};

}  // namespace amesh::testing
