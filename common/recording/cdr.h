#pragma once
// A topic message to and from the bytes a Fast DDS writer sends (the
// RTPS serialized payload: encapsulation header, then CDR), with the
// generated type support of the catalog.

#include "dds/topic_catalog.h"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <string>
#include <string_view>

namespace suspension::recording {

template <typename T>
std::string to_cdr(const T& message) {
  typename dds::Topic<T>::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<T*>(&message))());
  if (!type.serialize(const_cast<T*>(&message), &payload)) return {};
  return {reinterpret_cast<const char*>(payload.data), payload.length};
}

// False (nothing said: the caller names the topic and the message) for
// bytes that are not a T.
template <typename T>
bool from_cdr(std::string_view cdr, T& out) {
  typename dds::Topic<T>::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
  std::memcpy(payload.data, cdr.data(), cdr.size());
  payload.length = static_cast<std::uint32_t>(cdr.size());
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {  // Fast CDR throws on a short buffer
    return false;
  }
}

}  // namespace suspension::recording
