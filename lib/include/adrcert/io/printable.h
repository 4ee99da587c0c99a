#pragma once
/// @file printable.h
/// Text that echoes user input (a key, a value, a flag, a file name) made safe for a
/// terminal: control bytes escaped, long text cut with its length named.

#include <cstddef>
#include <string>
#include <string_view>

namespace adrcert {

/// `text` with every control byte (< 0x20, 0x7f) escaped — \n, \r, \t, \e or \xNN — so a
/// message stays one line and cannot drive the terminal (ESC[2J), and, where longer than
/// max_bytes, cut to its first and last parts with "[… N bytes cut …]" between (never
/// inside a UTF-8 sequence). Other bytes pass unchanged.
std::string Printable(std::string_view text, std::size_t max_bytes = 4096);

}  // namespace adrcert
