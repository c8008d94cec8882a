#pragma once
// Text that came from outside (YAML, glTF, command lines) on its way into messages and writers:
// UTF-8 checks, and values quoted safely and briefly.

#include <cstddef>
#include <string>
#include <string_view>

namespace fg {

/// Whether `s` is well-formed UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF).
/// On failure `bad_offset`, when given, is the offset of the first byte that is not.
bool valid_utf8(std::string_view s, std::size_t* bad_offset = nullptr);

/// `s` made printable and valid UTF-8: bytes that are not well-formed UTF-8 and control
/// characters become `\xNN`; the rest is kept.
std::string printable(std::string_view s);

/// The longest value quoted whole in a message, in bytes; longer values are cut.
inline constexpr std::size_t kMaxQuotedBytes = 64;

/// `'value'` for a message: printable, and cut to a short prefix (at a character boundary) with
/// its length when longer than kMaxQuotedBytes, so a megabyte of input never comes back whole.
std::string quote(std::string_view s);

}  // namespace fg
