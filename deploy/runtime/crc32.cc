#include "deploy/runtime/crc32.h"

#include <zlib.h>

#include <algorithm>

namespace gw::deploy {

uint32_t Crc32(const void* data, size_t bytes, uint32_t crc) {
  // zlib's crc32 takes its length as a uInt (32 bits): feed larger buffers in pieces.
  constexpr size_t kMaxPieceBytes = size_t{1} << 30;
  const auto* p = static_cast<const Bytef*>(data);
  uLong state = crc;
  while (bytes > 0) {
    const size_t piece = std::min(bytes, kMaxPieceBytes);
    state = crc32(state, p, static_cast<uInt>(piece));
    p += piece;
    bytes -= piece;
  }
  return static_cast<uint32_t>(state);
}

}  // namespace gw::deploy
