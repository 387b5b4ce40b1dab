// Frames as pixels: read back from GL, written as PNG (libpng), and the small bitmap font
// the overlays are drawn with.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace keel::render {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // top row first, 3 bytes a pixel
  [[nodiscard]] const uint8_t* at(int x, int y) const { return &rgb[(static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3]; }
};

// The bound framebuffer's pixels (flipped so row 0 is the top).
Image read_pixels(int width, int height);
// false and `error` when the file cannot be written.
bool write_png(const Image& img, const std::string& path, std::string& error);

// A grey image as values 0..1 (an 8-bit grey PNG's values as stored; other PNGs are
// converted to 8-bit grey by libpng), top row first. false and `error` (naming the file) when it cannot be read.
bool read_png_grey(const std::string& path, int& width, int& height, std::vector<float>& values, std::string& error);

// 5x7 glyph rows (bit 4 = leftmost column) for the characters the overlays print; unknown
// characters are blank.
const std::array<uint8_t, 7>& glyph(char c);

}  // namespace keel::render
