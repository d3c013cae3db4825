// crc32.hpp: CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320) of the journal's records.
#pragma once

#include <cstdint>
#include <string_view>

namespace gyrorts::service::store {

// The CRC-32 of zlib and PNG: init 0xFFFFFFFF, reflected, final XOR 0xFFFFFFFF.
// crc32("123456789") == 0xCBF43926. `seed` continues a previous value (crc32(b, crc32(a))).
std::uint32_t crc32(std::string_view bytes, std::uint32_t seed = 0);

}  // namespace gyrorts::service::store
