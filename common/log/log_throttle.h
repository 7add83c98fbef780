#pragma once
// How often a receiver logs input that a sender can repeat at will (a
// refused writer, a sample from the wrong partition): the first one, then
// every 1000th. Each one is counted anyway; the count is in the line.
// Header-only and without the logger, so that the DDS layer shares it.

#include <cstdint>

namespace suspension::log {

inline bool worth_logging(std::uint64_t count) {
  return count == 1 || count % 1000 == 0;
}

}  // namespace suspension::log
