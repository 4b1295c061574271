#include "voxscene/render/image.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"

namespace voxscene {

Image::Image(int w, int h, Rgb8 fill) : width(w), height(h) {
  VOX_CHECK(w >= 0 && h >= 0);
  rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

Rgb8 Image::at(int x, int y) const {
  const std::size_t o = (static_cast<std::size_t>(y) * width + x) * 3;
  return {rgb[o], rgb[o + 1], rgb[o + 2]};
}

void Image::set(int x, int y, Rgb8 c) {
  const std::size_t o = (static_cast<std::size_t>(y) * width + x) * 3;
  rgb[o] = c.r;
  rgb[o + 1] = c.g;
  rgb[o + 2] = c.b;
}

std::size_t Image::count(Rgb8 c) const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < rgb.size(); i += 3) n += rgb[i] == c.r && rgb[i + 1] == c.g && rgb[i + 2] == c.b;
  return n;
}

void writePng(const std::filesystem::path& path, const Image& img) {
  if (img.width <= 0 || img.height <= 0) throw IoError(path.string() + ": cannot write an empty image");
  // Encoded in memory (OpenImageIO's file writer does not report a full disk), then
  // written by writeFileAtomic, which does.
  std::vector<unsigned char> png;
  OIIO::Filesystem::IOVecOutput memory(png);
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw IoError(path.string() + ": OpenImageIO has no PNG writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
  if (!out->set_ioproxy(&memory) || !out->open(path.filename().string(), spec))
    throw IoError(path.string() + ": cannot encode the PNG: " + out->geterror());
  const bool ok = out->write_image(OIIO::TypeDesc::UINT8, img.rgb.data());
  const bool closed = out->close();
  if (!ok || !closed || png.empty()) throw IoError(path.string() + ": cannot encode the PNG: " + out->geterror());
  writeFileAtomic(path, std::string(png.begin(), png.end()));
}

Image readImage(const std::filesystem::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw IoError(path.string() + ": cannot read the image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int nc = spec.nchannels;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(spec.width) * spec.height * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, px.data())) {
    const std::string err = in->geterror();
    in->close();
    throw IoError(path.string() + ": cannot read the pixels: " + err);
  }
  in->close();
  Image img(spec.width, spec.height);
  for (std::size_t i = 0, n = static_cast<std::size_t>(spec.width) * spec.height; i < n; ++i)
    for (int c = 0; c < 3; ++c) img.rgb[i * 3 + c] = px[i * nc + (nc >= 3 ? c : 0)];
  return img;
}

Rgb8 parseHexColour(const std::string& hex, const std::string& where) {
  std::string h = hex;
  if (!h.empty() && h[0] == '#') h = h.substr(1);
  if (h.size() != 6 || h.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    throw FormatError(where + ": expected a colour \"#RRGGBB\", got \"" + hex + "\"");
  const unsigned v = static_cast<unsigned>(std::stoul(h, nullptr, 16));
  return Rgb8((v >> 16) & 0xff, (v >> 8) & 0xff, v & 0xff);
}

std::string toHex(Rgb8 c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02X%02X%02X", c.r, c.g, c.b);
  return buf;
}

glm::vec3 srgbToLinear(Rgb8 c) {
  glm::vec3 r;
  for (int i = 0; i < 3; ++i) {
    const float s = c[i] / 255.f;
    r[i] = s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
  }
  return r;
}

Rgb8 linearToSrgb(const glm::vec3& c) {
  Rgb8 r;
  for (int i = 0; i < 3; ++i) {
    const float l = std::min(std::max(c[i], 0.f), 1.f);
    const float s = l <= 0.0031308f ? 12.92f * l : 1.055f * std::pow(l, 1.f / 2.4f) - 0.055f;
    r[i] = static_cast<std::uint8_t>(std::lround(s * 255.f));
  }
  return r;
}

}  // namespace voxscene
