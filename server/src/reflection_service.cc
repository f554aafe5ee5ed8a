// ReflectionService: the token check, then one answer per request from the generated pool.
#include "reflection_service.h"

#include <new>
#include <unordered_set>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include "auth.h"

namespace amesh::server {
namespace {

namespace refl = grpc::reflection::v1alpha;
namespace pb = google::protobuf;

class ReflectionReactor final : public grpc::ServerBidiReactor<refl::ServerReflectionRequest,
                                                               refl::ServerReflectionResponse> {
 public:
  ReflectionReactor(const ReflectionService& service, grpc::CallbackServerContext* context)
      : service_(service) {
    grpc::Status st;
    try {
      st = check_bearer(context->client_metadata(), service_.auth_token());
    } catch (...) {
      st = grpc::Status(grpc::StatusCode::INTERNAL, "internal error while checking the token");
    }
    if (!st.ok()) {
      Finish(st);
      return;
    }
    StartRead(&request_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {  // the client half-closed (or went away): the stream is over
      Finish(grpc::Status::OK);
      return;
    }
    grpc::Status st;
    try {
      response_.Clear();
      answer(request_, &response_);
    } catch (const std::bad_alloc&) {
      st = grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, "out of memory");
    } catch (...) {
      st = grpc::Status(grpc::StatusCode::INTERNAL, "internal error in server reflection");
    }
    if (!st.ok()) {
      Finish(st);
      return;
    }
    StartWrite(&response_);
  }

  void OnWriteDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
      return;
    }
    StartRead(&request_);
  }

  void OnDone() override { delete this; }

 private:
  static void error(refl::ServerReflectionResponse* out, grpc::StatusCode code,
                    const std::string& message) {
    auto* e = out->mutable_error_response();
    e->set_error_code(static_cast<int>(code));
    e->set_error_message(message);
  }

  // The file and, before this stream sent them, its transitive dependencies.
  void add_file(const pb::FileDescriptor* file, refl::FileDescriptorResponse* out) {
    if (!sent_.insert(file->name()).second) return;
    pb::FileDescriptorProto proto;
    file->CopyTo(&proto);
    out->add_file_descriptor_proto(proto.SerializeAsString());
    for (int i = 0; i < file->dependency_count(); ++i) add_file(file->dependency(i), out);
  }

  void answer(const refl::ServerReflectionRequest& req, refl::ServerReflectionResponse* out) {
    const pb::DescriptorPool* pool = pb::DescriptorPool::generated_pool();
    out->set_valid_host(req.host());
    *out->mutable_original_request() = req;
    using R = refl::ServerReflectionRequest;
    switch (req.message_request_case()) {
      case R::kListServices:
        for (const std::string& name : service_.services())
          out->mutable_list_services_response()->add_service()->set_name(name);
        return;
      case R::kFileByFilename: {
        const pb::FileDescriptor* f = pool->FindFileByName(req.file_by_filename());
        if (f == nullptr) return error(out, grpc::StatusCode::NOT_FOUND, "File not found.");
        return add_file(f, out->mutable_file_descriptor_response());
      }
      case R::kFileContainingSymbol: {
        const pb::FileDescriptor* f = pool->FindFileContainingSymbol(req.file_containing_symbol());
        if (f == nullptr) return error(out, grpc::StatusCode::NOT_FOUND, "Symbol not found.");
        return add_file(f, out->mutable_file_descriptor_response());
      }
      case R::kFileContainingExtension: {
        const auto& x = req.file_containing_extension();
        const pb::Descriptor* type = pool->FindMessageTypeByName(x.containing_type());
        if (type == nullptr) return error(out, grpc::StatusCode::NOT_FOUND, "Type not found.");
        const pb::FieldDescriptor* ext = pool->FindExtensionByNumber(type, x.extension_number());
        if (ext == nullptr) return error(out, grpc::StatusCode::NOT_FOUND, "Extension not found.");
        return add_file(ext->file(), out->mutable_file_descriptor_response());
      }
      case R::kAllExtensionNumbersOfType: {
        const pb::Descriptor* type =
            pool->FindMessageTypeByName(req.all_extension_numbers_of_type());
        if (type == nullptr) return error(out, grpc::StatusCode::NOT_FOUND, "Type not found.");
        std::vector<const pb::FieldDescriptor*> exts;
        pool->FindAllExtensions(type, &exts);
        auto* r = out->mutable_all_extension_numbers_response();
        r->set_base_type_name(type->full_name());
        for (const pb::FieldDescriptor* e : exts) r->add_extension_number(e->number());
        return;
      }
      default:
        return error(out, grpc::StatusCode::UNIMPLEMENTED, "The request is not supported.");
    }
  }

  const ReflectionService& service_;
  refl::ServerReflectionRequest request_;
  refl::ServerReflectionResponse response_;
  std::unordered_set<std::string> sent_;
};

}  // namespace

ReflectionService::ReflectionService(std::string auth_token, std::vector<std::string> services)
    : token_(std::move(auth_token)), services_(std::move(services)) {
  services_.push_back("grpc.reflection.v1alpha.ServerReflection");
}

grpc::ServerBidiReactor<refl::ServerReflectionRequest, refl::ServerReflectionResponse>*
ReflectionService::ServerReflectionInfo(grpc::CallbackServerContext* context) {
  return new ReflectionReactor(*this, context);
}

}  // namespace amesh::server
