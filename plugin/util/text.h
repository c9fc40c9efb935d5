#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace accattack {

// Offset of the first byte of `text` that does not start a well-formed UTF-8 sequence (RFC
// 3629: no overlong forms, no surrogates U+D800-U+DFFF, nothing above U+10FFFF), or npos when
// all of `text` is UTF-8. nlohmann::json refuses to write anything else (type_error.316).
size_t FirstInvalidUtf8(std::string_view text);

// "0xE9": a byte as it appears in messages about text that is not UTF-8.
std::string HexByte(unsigned char byte);

}  // namespace accattack
