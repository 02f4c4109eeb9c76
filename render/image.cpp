// PNG writing through stb_image_write.
#include "render/image.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include "geometry/error.h"

namespace ofs {

void write_png(const std::string& path, const ImageRGBA& image) {
  if (image.width <= 0 || image.height <= 0) throw Error(path + ": cannot write an empty image");
  if (!stbi_write_png(path.c_str(), image.width, image.height, 4, image.pixels.data(), image.width * 4))
    throw Error(path + ": cannot write PNG (folder missing or not writable?)");
}

}  // namespace ofs
