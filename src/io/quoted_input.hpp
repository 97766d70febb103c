#pragma once
// A piece of an input file quoted in a one-line message ("expected `t x y p`, got \"...\""), safe
// to print whatever the file holds: control bytes and bytes that are not UTF-8 are escaped, so a
// carriage return or a terminal escape sequence cannot break or rewrite the message, and a long
// piece is cut.

#include <cstddef>
#include <string>
#include <string_view>

namespace imd {

// `bytes` in double quotes: printable ASCII and well-formed UTF-8 as they are; \ and " escaped
// with a backslash; \n, \r, \t as those two characters; every other control byte, DEL and each
// byte of malformed UTF-8 as \xHH. Longer than `max_bytes` input bytes, the rest is cut and
// counted: "abc..." (1234 more bytes).
std::string quote_input(std::string_view bytes, std::size_t max_bytes = 80);

}  // namespace imd
