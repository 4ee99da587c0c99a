#include "adrcert/io/printable.h"

#include <cstdio>

namespace adrcert {

namespace {
// A cut point moved back off UTF-8 continuation bytes (10xxxxxx).
std::size_t CharBoundary(std::string_view s, std::size_t at) {
  while (at > 0 && at < s.size() && (static_cast<unsigned char>(s[at]) & 0xC0) == 0x80) --at;
  return at;
}

void AppendEscaped(std::string_view s, std::string& out) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c != 0x7f) {
      out += ch;
      continue;
    }
    switch (c) {
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case 0x1b:
        out += "\\e";
        break;
      default: {
        char buf[5];
        std::snprintf(buf, sizeof buf, "\\x%02x", c);
        out += buf;
      }
    }
  }
}
}  // namespace

std::string Printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  if (text.size() <= max_bytes) {
    AppendEscaped(text, out);
    return out;
  }
  const std::size_t head = CharBoundary(text, max_bytes * 3 / 4);
  const std::size_t tail = CharBoundary(text, text.size() - max_bytes / 4);
  AppendEscaped(text.substr(0, head), out);
  out += " [... " + std::to_string(tail - head) + " bytes cut ...] ";
  AppendEscaped(text.substr(tail), out);
  return out;
}

}  // namespace adrcert
