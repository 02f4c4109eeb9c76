// PNG writing through stb_image_write.
#include "render/image.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include <algorithm>

#include "geometry/error.h"

namespace ofs {

ImageRGBA half_size(const ImageRGBA& image) {
  ImageRGBA out(image.width / 2, image.height / 2);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 4; ++c) {
        int sum = image.at(2 * x, 2 * y)[c] + image.at(2 * x + 1, 2 * y)[c] + image.at(2 * x, 2 * y + 1)[c] +
                  image.at(2 * x + 1, 2 * y + 1)[c];
        out.at(x, y)[c] = static_cast<std::uint8_t>((sum + 2) / 4);
      }
  return out;
}

ImageRGBA side_by_side(const std::vector<ImageRGBA>& images, int gap, std::uint8_t background) {
  int w = 0, h = 0;
  for (const auto& im : images) w += im.width, h = std::max(h, im.height);
  if (!images.empty()) w += gap * int(images.size() - 1);
  ImageRGBA out(w, h);
  std::fill(out.pixels.begin(), out.pixels.end(), background);
  int x0 = 0;
  for (const auto& im : images) {
    for (int y = 0; y < im.height; ++y) std::copy(im.at(0, y), im.at(0, y) + std::size_t(im.width) * 4, out.at(x0, y));
    x0 += im.width + gap;
  }
  return out;
}

void write_png(const std::string& path, const ImageRGBA& image) {
  if (image.width <= 0 || image.height <= 0) throw Error(path + ": cannot write an empty image");
  if (!stbi_write_png(path.c_str(), image.width, image.height, 4, image.pixels.data(), image.width * 4))
    throw Error(path + ": cannot write PNG (folder missing or not writable?)");
}

}  // namespace ofs
