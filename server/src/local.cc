// adapt_in_process: the remote pipeline without the transport.
#include "amesh/server/local.h"

#include <chrono>
#include <optional>

#include <fmt/format.h>

namespace amesh::server {

client::Result<client::AdaptOutput> adapt_in_process(
    const client::Job& job, const LocalOptions& options,
    const std::function<void(const v1::Progress&)>& progress, const CancelFn& cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  client::TransferStats stats;
  UploadAssembler assembler(options.limits);
  grpc::Status st;
  client::for_each_request(job, [&](const v1::AdaptRequest& m) {
    ++stats.messages_sent;
    stats.bytes_sent += m.ByteSizeLong();
    st = assembler.add(m);
    return st.ok();
  });
  if (st.ok()) st = assembler.finish();
  if (!st.ok()) return client::Error::from_status(st);

  Upload up = assembler.take();
  if (up.header.request_id().empty()) up.header.set_request_id("local");
  const AdaptFn adapt =
      options.adapt ? options.adapt
                    : AdaptFn([](const AdaptInput& in, const AdaptOptions& o, const ProgressFn& p,
                                 const CancelFn& c) { return amesh::adapt(in, o, p, c); });
  const ProgressFn core_progress = [&](const Progress& p) {
    if (!progress) return;
    v1::Progress ev;
    ev.set_stage(std::string(p.stage));
    ev.set_fraction(p.fraction);
    ev.set_vertices(static_cast<std::uint64_t>(std::max<std::int64_t>(0, p.vertices)));
    ev.set_elapsed_seconds(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    progress(ev);
  };
  JobOutput out;
  st = execute(std::move(up), options.limits, adapt, core_progress, cancel, &out);
  if (!st.ok()) return client::Error::from_status(st);

  client::ResultAssembler result(progress);
  std::optional<client::Error> err;
  emit_events(out, [&](const v1::AdaptEvent& ev) {
    ++stats.messages_received;
    stats.bytes_received += ev.ByteSizeLong();
    auto r = result.add(ev);
    if (!r) err = r.error();
    return r.has_value();
  });
  if (err) return *err;
  auto done = result.finish();
  if (done) {
    done->stats = stats;
    done->stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return done;
}

}  // namespace amesh::server
