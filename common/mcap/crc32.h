#pragma once
// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320): the checksum MCAP
// uses for chunks, the data section and the summary.

#include <cstddef>
#include <cstdint>

namespace suspension::mcap {

// Continues a CRC over `size` more bytes; start with crc = 0.
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size);

}  // namespace suspension::mcap
