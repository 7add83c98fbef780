#pragma once
// A clear request for fault memories and its answer, plain (the
// FaultClearRequest and FaultClearReply topics, idl/dds/FaultClear.idl, are
// converted by services/messages). Every addressed service answers, with
// what it cleared or why nothing: an unknown code is answered, not ignored.

#include "diagnosis/fault_memory.h"

#include <cstdint>
#include <string>

namespace suspension::diagnosis {

struct ClearRequest {
  std::uint64_t request_id = 0;
  std::string requester;
  std::string target;      // a corner id, "supervisor", or "" for every service
  std::uint32_t code = 0;  // 0: every code
};

struct ClearReply {
  std::uint64_t request_id = 0;
  std::string requester;
  std::string responder;
  ClearResult result;
};

inline bool addressed_to(const ClearRequest& request, const std::string& service) {
  return request.target.empty() || request.target == service;
}

inline ClearReply answer(const ClearRequest& request, const std::string& service, ClearResult result) {
  return {request.request_id, request.requester, service, std::move(result)};
}

}  // namespace suspension::diagnosis
