// ImageReadOptions::validate(): the image readers' limits, checked in one place.
#include <limits>

#include "framefield/core/detail/option_checks.h"
#include "framefield/imageio/image_io.h"

namespace framefield {

void ImageReadOptions::validate() const {
  detail::require_int_in("ImageReadOptions", "max_pixels", max_pixels, 1,
                         std::numeric_limits<long long>::max());
}

}  // namespace framefield
