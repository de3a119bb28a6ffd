#include "framefield/core/image.h"

#include <string>

#include "framefield/core/error.h"
#include "framefield/core/storage.h"

namespace framefield {

std::optional<std::size_t> image_bytes(std::int64_t width, std::int64_t height, int channels,
                                       PixelType type) {
  return checked_product({width, height, channels, bytes_per_channel(type)});
}

Image::Image(std::int64_t w, std::int64_t h, int c, PixelType t)
    : width(w), height(h), channels(c), type(t) {
  const std::optional<std::size_t> bytes = image_bytes(w, h, c, t);
  if (!bytes) {
    throw InvalidInput("Image: " + std::to_string(w) + " x " + std::to_string(h) + " pixels with " +
                       std::to_string(c) + " channels is too large (its size overflows)");
  }
  reserve_storage(data, *bytes);
  data.resize(*bytes);
}

}  // namespace framefield
