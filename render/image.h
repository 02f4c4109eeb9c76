// Images on the CPU: RGBA8 pixel arrays (row 0 = top) and PNG writing through stb.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace ofs {

struct ImageRGBA {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 4, row 0 is the top row
  ImageRGBA() = default;
  ImageRGBA(int w, int h) : width(w), height(h), pixels(std::size_t(w) * h * 4, 0) {}
  std::uint8_t* at(int x, int y) { return &pixels[(std::size_t(y) * width + x) * 4]; }
  const std::uint8_t* at(int x, int y) const { return &pixels[(std::size_t(y) * width + x) * 4]; }
};

// Halves width and height by averaging 2x2 blocks (odd last rows/columns are dropped).
ImageRGBA half_size(const ImageRGBA& image);
// Places images side by side, top-aligned, with `gap` pixels of `background` between them.
ImageRGBA side_by_side(const std::vector<ImageRGBA>& images, int gap = 4, std::uint8_t background = 255);

// Writes a PNG; throws ofs::Error naming the path if it cannot be written.
void write_png(const std::string& path, const ImageRGBA& image);

}  // namespace ofs
