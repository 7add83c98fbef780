#pragma once
// A protobuf message as a small state file (estimator and supervisor
// snapshots): replaced atomically (atomic_file.h), read back bounded, and a
// file that does not parse as the message, or lacks its format_version, is
// reported as not being one. Never throws.

#include "files/atomic_file.h"

#include <cstdint>
#include <string>

namespace suspension::files {

template <typename Message>
bool save_message(const Message& message, const std::string& path, std::string& why) {
  std::string bytes;
  if (!message.SerializeToString(&bytes)) {
    why = "cannot serialise what is to go to '" + path + "'";
    return false;
  }
  return replace_file(path, bytes, why);
}

// `what` names the kind in messages ("estimator snapshot"); `missing`
// (if given) says there was no file, a first start rather than a problem.
template <typename Message>
bool load_message(const std::string& path, const char* what, Message& message, std::string& why,
                  bool* missing = nullptr) {
  message.Clear();
  // A snapshot is a few kB; a FIFO or device here would hang the start.
  constexpr std::uintmax_t kMaxBytes = 16u << 20;
  bool absent = false;
  std::string bytes;
  if (!read_small_file(path, kMaxBytes, bytes, why, &absent)) {
    if (absent) why = std::string("no ") + what + " at '" + path + "'";
    if (missing != nullptr) *missing = absent;
    return false;
  }
  if (!message.ParseFromString(bytes) || !message.has_format_version()) {
    message.Clear();
    const bool vowel = std::string("aeiou").find(what[0]) != std::string::npos;
    why = "'" + path + "' is not " + (vowel ? "an " : "a ") + what;
    return false;
  }
  return true;
}

}  // namespace suspension::files
