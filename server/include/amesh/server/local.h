// File: amesh/server/local.h
//
// adapt_in_process: a client Job run through the server's own pipeline in this process, with no
// network: the same wire checks (UploadAssembler), conversion, generator call, field transfer
// and chunking (emit_events) as a remote Adapt call, reassembled by the client library. So a
// `--local` result is bit-identical to a remote one. Library amesh_local (service + client).
//
//   auto out = amesh::server::adapt_in_process(job);
//   if (!out) std::cerr << out.error().to_string();
#pragma once

#include "amesh/client/job.h"
#include "amesh/server/pipeline.h"
#include "amesh/server/upload.h"

namespace amesh::server {

struct LocalOptions {
  Limits limits;
  AdaptFn adapt;  // null: amesh::adapt
};

client::Result<client::AdaptOutput> adapt_in_process(
    const client::Job& job, const LocalOptions& options = {},
    const std::function<void(const v1::Progress&)>& progress = {}, const CancelFn& cancel = {});

}  // namespace amesh::server
