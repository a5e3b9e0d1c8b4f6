// PNG through libpng's simplified API (png_image), entirely in memory.
#include "geometry/png.h"

#include <png.h>

#include <cstring>

#include "core/error.h"

namespace dvr::geometry {

namespace {

std::string encode(int width, int height, const std::vector<std::uint8_t>& pixels, int channels) {
  DVR_DEMAND(width > 0 && height > 0 && pixels.size() == static_cast<std::size_t>(width) * height * channels,
             "png: " << width << " x " << height << " x " << channels << " image with " << pixels.size() << " bytes");
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = channels == 3 ? PNG_FORMAT_RGB : PNG_FORMAT_GRAY;
  const int stride = width * channels;
  png_alloc_size_t size = 0;
  // First call measures, second call writes.
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, pixels.data(), stride, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw core::Error("png encoding failed: " + message);
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&image, out.data(), &size, 0, pixels.data(), stride, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw core::Error("png encoding failed: " + message);
  }
  out.resize(size);
  return out;
}

// Decodes any PNG into `format` (libpng converts: gray to RGB, alpha composited away, ...).
std::vector<std::uint8_t> decode(const std::string& bytes, png_uint_32 format, int* width, int* height,
                                 const std::string& source) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    throw core::InputError({source, 0, 0, ""}, std::string("not a readable PNG: ") + image.message);
  }
  image.format = format;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw core::InputError({source, 0, 0, ""}, "PNG decoding failed: " + message);
  }
  *width = static_cast<int>(image.width);
  *height = static_cast<int>(image.height);
  return pixels;
}

}  // namespace

std::string encode_png_gray8(int width, int height, const std::vector<std::uint8_t>& pixels) {
  return encode(width, height, pixels, 1);
}

std::string encode_png_rgb8(int width, int height, const std::vector<std::uint8_t>& pixels) {
  return encode(width, height, pixels, 3);
}

std::vector<std::uint8_t> decode_png_gray8(const std::string& bytes, int* width, int* height, const std::string& source) {
  return decode(bytes, PNG_FORMAT_GRAY, width, height, source);
}

std::vector<std::uint8_t> decode_png_rgb8(const std::string& bytes, int* width, int* height, const std::string& source) {
  return decode(bytes, PNG_FORMAT_RGB, width, height, source);
}

}  // namespace dvr::geometry
