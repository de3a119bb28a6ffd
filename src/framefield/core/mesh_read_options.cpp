// MeshReadOptions::validate(): the mesh readers' options, checked in one place.
#include "framefield/core/detail/option_checks.h"
#include "framefield/core/mesh_io.h"

namespace framefield {

void MeshReadOptions::validate() const {
  detail::require_enum("MeshReadOptions", "polygons", polygons, 2);
  detail::require_enum("MeshReadOptions", "components", components, 3);
}

}  // namespace framefield
