// Raw client streams for the hostile-client tests: many open streams that send what they are
// told (a header, or nothing) and never half-close, on gRPC's callback client API (no thread
// per stream on the client side either), and the process's thread count.
//
//   IdleStreams<v1::AdaptRequest, v1::AdaptEvent> s;
//   for (int i = 0; i < 500; ++i)
//     s.open([&](auto* ctx, auto* r) { stub->async()->Adapt(ctx, r); }, token, first_message);
//   s.wait_done(500, 10s);
#pragma once

#include <dirent.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/client_context.h>
#include <grpcpp/support/client_callback.h>

namespace amesh::testing {

// Entries of /proc/self/task: the threads of this process.
inline int thread_count() {
  DIR* d = opendir("/proc/self/task");
  if (d == nullptr) return -1;
  int n = 0;
  while (dirent* e = readdir(d))
    if (e->d_name[0] != '.') ++n;
  closedir(d);
  return n;
}

template <typename Req, typename Resp>
class IdleStreams {
 public:
  using Clock = std::chrono::steady_clock;
  struct Stream : grpc::ClientBidiReactor<Req, Resp> {
    IdleStreams* owner = nullptr;
    grpc::ClientContext ctx;
    Req first;
    Resp in;
    std::vector<Req> rest;
    grpc::Status status;
    Clock::time_point done_at{};
    std::size_t next = 0;
    bool half_close = false;
    void OnReadDone(bool ok) override {
      if (ok) this->StartRead(&in);
    }
    // Sends `rest` after `first`, then half-closes when asked to.
    void OnWriteDone(bool ok) override {
      if (!ok) return;
      if (next < rest.size())
        this->StartWrite(&rest[next++]);
      else if (half_close)
        this->StartWritesDone();
    }
    void OnDone(const grpc::Status& s) override {
      std::lock_guard<std::mutex> lk(owner->mu_);
      status = s;
      done_at = Clock::now();
      ++owner->done_;
      owner->cv_.notify_all();
    }
  };

  ~IdleStreams() { cancel_all(); }

  // start(ctx, reactor) binds the reactor to a method (stub->async()->Method(ctx, reactor)).
  // read = false: never reads what the server sends (a client that stalls the download).
  void open(const std::function<void(grpc::ClientContext*, Stream*)>& start,
            const std::string& token = {}, const std::optional<Req>& first = std::nullopt,
            bool read = true) {
    auto s = std::make_unique<Stream>();
    s->owner = this;
    if (!token.empty()) s->ctx.AddMetadata("authorization", "Bearer " + token);
    start(&s->ctx, s.get());
    if (read) s->StartRead(&s->in);
    if (first) {
      s->first = *first;
      s->StartWrite(&s->first);
    }
    s->StartCall();
    streams_.push_back(std::move(s));
  }

  // Waits until n streams have ended.
  bool wait_done(int n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lk(mu_);
    return cv_.wait_for(lk, timeout, [&] { return done_ >= n; });
  }
  int done() {
    std::lock_guard<std::mutex> lk(mu_);
    return done_;
  }
  // How many ended with `code` (and a message containing `words`).
  int count(grpc::StatusCode code, const std::string& words = {}) {
    std::lock_guard<std::mutex> lk(mu_);
    int n = 0;
    for (const auto& s : streams_)
      if (s->done_at != Clock::time_point{} && s->status.error_code() == code &&
          s->status.error_message().find(words) != std::string::npos)
        ++n;
    return n;
  }
  // The latest end of a stream ended with `code`.
  Clock::time_point last_done(grpc::StatusCode code) {
    std::lock_guard<std::mutex> lk(mu_);
    Clock::time_point t{};
    for (const auto& s : streams_)
      if (s->done_at != Clock::time_point{} && s->status.error_code() == code)
        t = std::max(t, s->done_at);
    return t;
  }
  std::vector<grpc::Status> statuses() {
    std::lock_guard<std::mutex> lk(mu_);
    std::vector<grpc::Status> out;
    for (const auto& s : streams_)
      if (s->done_at != Clock::time_point{}) out.push_back(s->status);
    return out;
  }
  // Cancels what is still open and waits for every stream to end (they may be destroyed then).
  void cancel_all() {
    for (auto& s : streams_) s->ctx.TryCancel();
    wait_done(static_cast<int>(streams_.size()), std::chrono::seconds(30));
  }
  int size() const { return static_cast<int>(streams_.size()); }

  // A whole upload (then half-closed); read = false: the answer is never read.
  void open_upload(const std::function<void(grpc::ClientContext*, Stream*)>& start,
                   std::vector<Req> messages, bool read) {
    auto s = std::make_unique<Stream>();
    s->owner = this;
    start(&s->ctx, s.get());
    if (read) s->StartRead(&s->in);
    s->half_close = true;
    s->first = messages.at(0);
    s->rest.assign(messages.begin() + 1, messages.end());
    s->StartWrite(&s->first);
    s->StartCall();
    streams_.push_back(std::move(s));
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  int done_ = 0;
  std::vector<std::unique_ptr<Stream>> streams_;
};

}  // namespace amesh::testing
