// An 8-bit RGB image and its PNG file (OpenImageIO underneath).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace voxscene {

using Rgb8 = glm::u8vec3;

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // [height * width * 3], row 0 at the top, x fastest

  Image() = default;
  Image(int w, int h, Rgb8 fill = Rgb8(0));
  Rgb8 at(int x, int y) const;
  void set(int x, int y, Rgb8 c);
  // Pixels exactly equal to `c`.
  std::size_t count(Rgb8 c) const;
  bool operator==(const Image& o) const { return width == o.width && height == o.height && rgb == o.rgb; }
};

// Writes an 8-bit RGB PNG atomically (temporary file + rename). The bytes depend only
// on the pixels (no time stamp). Throws IoError naming the file.
void writePng(const std::filesystem::path& path, const Image& img);
// Reads any image OpenImageIO knows as 8-bit RGB (alpha dropped, grey replicated).
// Throws IoError naming the file.
Image readImage(const std::filesystem::path& path);

// "#RRGGBB" or "RRGGBB" -> colour; nullopt-free: throws FormatError naming `where`.
Rgb8 parseHexColour(const std::string& hex, const std::string& where);
std::string toHex(Rgb8 c);  // "#RRGGBB"

// sRGB transfer (8-bit sRGB <-> linear [0,1]).
glm::vec3 srgbToLinear(Rgb8 c);
Rgb8 linearToSrgb(const glm::vec3& c);

}  // namespace voxscene
