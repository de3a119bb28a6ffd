#include "framefield/core/image.h"

#include "framefield/core/storage.h"

namespace framefield {

Image::Image(std::int64_t w, std::int64_t h, int c, PixelType t)
    : width(w), height(h), channels(c), type(t) {
  const std::size_t bytes = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) *
                            static_cast<std::size_t>(c) * bytes_per_channel(t);
  reserve_storage(data, bytes);
  data.resize(bytes);
}

}  // namespace framefield
