#include "framefield/render/deformed_hatch.h"

#include <string>

#include "framefield/core/error.h"
#include "framefield/deform/frame_deformer.h"

namespace framefield {

MovedFrameField move_frame_field(const TriMesh& rest, const MatXd& V_deformed,
                                 const FrameField& field, const Vec3& shift) {
  if (V_deformed.rows() != rest.num_vertices() || V_deformed.cols() != 3)
    throw InvalidInput("move_frame_field: V_deformed must be #V x 3 = " +
                       std::to_string(rest.num_vertices()) + " x 3, got " +
                       std::to_string(V_deformed.rows()) + " x " +
                       std::to_string(V_deformed.cols()));
  if (!V_deformed.allFinite() || !shift.allFinite())
    throw InvalidInput("move_frame_field: V_deformed and shift must be finite");
  MovedFrameField out;
  out.mesh = rest;
  out.mesh.V = V_deformed;
  for (int k = 0; k < 3; ++k) out.mesh.V.col(k).array() -= shift(k);
  update_geometry(out.mesh, "deformed mesh");
  out.frames = deformed_frame_field(rest, out.mesh, field).frames;
  return out;
}

Image render_hatched_deformation(const TriMesh& rest, const MatXd& V_deformed,
                                 const FrameField& field, const HatchRenderOptions& options) {
  const MovedFrameField moved = move_frame_field(rest, V_deformed, field);
  return render_hatched_mesh(moved.mesh, moved.frames, options);
}

Image hatch_deformed_image(const Image& warped, const TriMesh& rest, const MatXd& V_deformed,
                           const FrameField& field, const Vec2& origin,
                           const HatchOptions& options) {
  const MovedFrameField moved =
      move_frame_field(rest, V_deformed, field, Vec3(origin(0), origin(1), 0.0));
  return hatch_image(warped, moved.mesh, moved.frames, options);
}

}  // namespace framefield
