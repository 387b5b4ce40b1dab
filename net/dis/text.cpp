// Printable wire text (see text.hpp).
#include "net/dis/text.hpp"

namespace keel::net::dis {

std::string printable_text(std::span<const uint8_t> bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (const uint8_t b : bytes) {
    if (b == 0) break;
    if (b == '\\') {
      s += "\\\\";
    } else if (b >= 0x20 && b <= 0x7e) {
      s.push_back(static_cast<char>(b));
    } else {
      s += "\\x";
      s.push_back(kHex[b >> 4]);
      s.push_back(kHex[b & 0xf]);
    }
  }
  return s;
}

std::string printable_marking(const Marking& m) {
  return printable_text(
      std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(m.chars.data()), m.chars.size()));
}

std::string_view marking_charset_name(uint8_t charset) noexcept {
  switch (charset) {
    case 0: return "unused";
    case 1: return "ASCII";
    case 2: return "army marking";
    case 3: return "digit chevron";
    default: return "other";
  }
}

}  // namespace keel::net::dis
