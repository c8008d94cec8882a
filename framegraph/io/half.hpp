#pragma once
// IEEE 754 binary16 <-> binary32 conversion in software, so readbacks of rgba16f targets and EXR
// half output give the same bits on every machine, with or without F16C.

#include <cstdint>

namespace fg::io {

/// Widens a half (binary16 bit pattern) to float exactly; NaN payloads are kept, so
/// float_to_half(half_to_float(h)) == h for every one of the 65536 patterns.
float half_to_float(std::uint16_t h);

/// Narrows a float to the nearest half, ties to even. Overflow gives infinity, tiny values give
/// subnormals or signed zero, and a NaN stays a NaN (its top payload bits kept, made non-zero).
std::uint16_t float_to_half(float f);

}  // namespace fg::io
