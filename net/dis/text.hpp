// Wire text made safe to print: DIS markings (and any other bytes a remote sender chose)
// go into the JSON summary, DDS JSON lines, logs and terminals only through these. Not for
// the run phase (they allocate); the kernel keeps the raw bytes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "net/dis/pdu.hpp"

namespace keel::net::dis {

// The bytes up to the first NUL: printable ASCII (0x20..0x7e) kept, a backslash doubled,
// every other byte (controls, 0x7f, anything >= 0x80, i.e. invalid UTF-8 too) written as
// \xNN. The result is plain ASCII, hence valid UTF-8 and safe for any JSON writer.
[[nodiscard]] std::string printable_text(std::span<const uint8_t> bytes);
[[nodiscard]] std::string printable_marking(const Marking& m);
// SISO-REF-010 Entity Marking character set: "unused" (0), "ASCII" (1), "army marking"
// (2, CCTT), "digit chevron" (3), else "other".
[[nodiscard]] std::string_view marking_charset_name(uint8_t charset) noexcept;

}  // namespace keel::net::dis
