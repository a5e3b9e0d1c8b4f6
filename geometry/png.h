// PNG encoding and decoding with libpng, in memory (so that files can be written atomically).
// 8-bit grayscale (what the rasterizer produces) and RGB (plots, screenshots). Decoding errors throw core::InputError.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dvr::geometry {

// Encodes a width x height row-major 8-bit grayscale image.
std::string encode_png_gray8(int width, int height, const std::vector<std::uint8_t>& pixels);
// Encodes a width x height row-major 8-bit RGB image (3 bytes per pixel: r, g, b), e.g. plots.
std::string encode_png_rgb8(int width, int height, const std::vector<std::uint8_t>& pixels);
// Decodes an 8-bit grayscale PNG (as written by encode_png_gray8); `source` names it in errors.
std::vector<std::uint8_t> decode_png_gray8(const std::string& bytes, int* width, int* height,
                                           const std::string& source = "png");
// Decodes any PNG as width x height row-major 8-bit RGB (3 bytes per pixel; an alpha channel is
// composited over black), e.g. a browser's screenshot.
std::vector<std::uint8_t> decode_png_rgb8(const std::string& bytes, int* width, int* height,
                                          const std::string& source = "png");

}  // namespace dvr::geometry
