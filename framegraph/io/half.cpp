#include "framegraph/io/half.hpp"

#include <bit>

namespace fg::io {

namespace {

constexpr std::uint32_t kFloatExpMask = 0x7f800000u;
constexpr std::uint32_t kHalfExpMask = 0x7c00u;
// Rebias from half (15) to float (127) exponent.
constexpr std::uint32_t kExpRebias = 127 - 15;
// 65520 is halfway between the largest half (65504) and 65536; ties go to even, which is infinity.
constexpr std::uint32_t kHalfOverflow = 0x477ff000u;
// 2^-14, the smallest normal half.
constexpr std::uint32_t kHalfMinNormal = 0x38800000u;
// 2^-25, half of the smallest subnormal: it and anything smaller round to zero.
constexpr std::uint32_t kHalfRoundsToZero = 0x33000000u;

// Rounds `value >> shift` to nearest, ties to even.
std::uint32_t shift_right_rounded(std::uint32_t value, std::uint32_t shift) {
  const std::uint32_t kept = value >> shift;
  const std::uint32_t rest = value & ((1u << shift) - 1u);
  const std::uint32_t halfway = 1u << (shift - 1u);
  return kept + ((rest > halfway || (rest == halfway && (kept & 1u))) ? 1u : 0u);
}

}  // namespace

float half_to_float(std::uint16_t h) {
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
  std::uint32_t exp = (h >> 10) & 0x1fu;
  std::uint32_t mant = h & 0x3ffu;
  if (exp == 0x1fu) return std::bit_cast<float>(sign | kFloatExpMask | (mant << 13));
  if (exp == 0) {
    if (mant == 0) return std::bit_cast<float>(sign);
    // Subnormal half: every one is a normal float, so shift the leading one into the hidden bit.
    exp = 1;
    while ((mant & 0x400u) == 0) {
      mant <<= 1;
      --exp;
    }
    mant &= 0x3ffu;
  }
  return std::bit_cast<float>(sign | ((exp + kExpRebias) << 23) | (mant << 13));
}

std::uint16_t float_to_half(float f) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(f);
  const std::uint32_t sign = (bits >> 16) & 0x8000u;
  const std::uint32_t abs = bits & 0x7fffffffu;
  std::uint32_t magnitude = 0;
  if (abs > kFloatExpMask) {
    // Keep the top payload bits (and so the quiet bit); a payload only in the low bits would
    // truncate to zero and turn the NaN into infinity, so force a quiet bit then.
    const std::uint32_t payload = (abs >> 13) & 0x3ffu;
    magnitude = kHalfExpMask | (payload != 0 ? payload : 0x200u);
  } else if (abs >= kHalfOverflow) {
    magnitude = kHalfExpMask;  // infinity, or finite but past the rounding midpoint to it
  } else if (abs >= kHalfMinNormal) {
    // A carry out of the mantissa correctly bumps the exponent; it cannot reach infinity because
    // everything that would was caught by kHalfOverflow.
    magnitude = shift_right_rounded(abs - (kExpRebias << 23), 13);
  } else if (abs > kHalfRoundsToZero) {
    // Count in units of 2^-24 (the smallest subnormal). A carry out of the mantissa lands on
    // 0x400, which is exactly the bit pattern of the smallest normal.
    const std::uint32_t exp = abs >> 23;
    const std::uint32_t mant = (abs & 0x7fffffu) | 0x800000u;
    magnitude = shift_right_rounded(mant, 126u - exp);
  }
  return static_cast<std::uint16_t>(sign | magnitude);
}

}  // namespace fg::io
