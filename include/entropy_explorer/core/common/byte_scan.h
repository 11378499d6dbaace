#pragma once

#include <cstdint>
#include <cstring>

namespace entropy_explorer {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "FirstZero/FirstNonZero read the byte at the lowest address as the lowest");

/// The first index in [x, w) of `bytes` whose byte is zero (FirstZero) or not zero
/// (FirstNonZero); w when none is. Eight bytes at a time: the lowest set bit of
/// (v - ones) & ~v & highs marks v's first zero byte (a borrow only spreads upward from a
/// zero byte, so bits above it may be false, that one is not). For masks (a row of a planning
/// grid, a frontier mask) that are mostly one value.
inline int FirstZero(const std::uint8_t* bytes, int x, int w) {
  constexpr std::uint64_t kOnes = 0x0101010101010101ULL;
  constexpr std::uint64_t kHighs = 0x8080808080808080ULL;
  for (; x + 8 <= w; x += 8) {
    std::uint64_t v;
    std::memcpy(&v, bytes + x, sizeof(v));
    const std::uint64_t zeros = (v - kOnes) & ~v & kHighs;
    if (zeros != 0) return x + (__builtin_ctzll(zeros) >> 3);
  }
  while (x < w && bytes[x] != 0) ++x;
  return x;
}

inline int FirstNonZero(const std::uint8_t* bytes, int x, int w) {
  for (; x + 8 <= w; x += 8) {
    std::uint64_t v;
    std::memcpy(&v, bytes + x, sizeof(v));
    if (v != 0) return x + (__builtin_ctzll(v) >> 3);
  }
  while (x < w && bytes[x] == 0) ++x;
  return x;
}

}  // namespace entropy_explorer
