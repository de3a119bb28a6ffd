#include "framefield/field/deformed_cross_field.h"

#include <cmath>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"

namespace framefield {

DeformedCrossField deformed_cross_field(const TriMesh& deformed, const FrameField& deformed_field,
                                        const std::vector<int>& constrained_faces,
                                        const DeformedCrossOptions& options) {
  options.validate();
  const std::string fn = "deformed_cross_field";
  const int nf = deformed.num_faces();
  if (deformed_field.theta.size() != nf || deformed_field.W.rows() != nf ||
      deformed_field.W.cols() != 3)
    throw InvalidInput(fn + ": deformed_field must have #F = " + std::to_string(nf) +
                       " angles and #F x 3 tensors, got " +
                       std::to_string(deformed_field.theta.size()) + " and " +
                       std::to_string(deformed_field.W.rows()) + " x " +
                       std::to_string(deformed_field.W.cols()));
  DeformedCrossField out;
  out.nearest.resize(nf);
  for (int f = 0; f < nf; ++f) {
    if (!std::isfinite(deformed_field.theta(f)) || !deformed_field.W.row(f).allFinite())
      throw InvalidInput(fn + ": deformed_field of face " + std::to_string(f) + " is not finite");
    if (!is_spd(deformed_field.tensor(f)))
      throw InvalidInput(fn + ": deformed_field.W of face " + std::to_string(f) +
                         " is not positive definite");
    // Polar rotation of W R(theta), computed from the frame itself: the proper rotation
    // closest to A is atan2(A10 - A01, A00 + A11).
    const Mat2 A = deformed_field.frame(f);
    out.nearest(f) = wrap_positive(std::atan2(A(1, 0) - A(0, 1), A(0, 0) + A(1, 1)), 0.5 * kPi);
  }
  std::vector<double> kept;
  kept.reserve(constrained_faces.size());
  for (size_t i = 0; i < constrained_faces.size(); ++i) {
    const int f = constrained_faces[i];
    if (f < 0 || f >= nf)
      throw InvalidInput(fn + ": constrained_faces[" + std::to_string(i) + "] = " +
                         std::to_string(f) + " is out of range [0, " + std::to_string(nf) + ")");
    kept.push_back(out.nearest(f));
  }
  InterpolationOptions io;
  io.weights = options.weights;
  out.theta = smooth_cross_field(deformed, constrained_faces, kept, io);
  out.direction.resize(nf, 3);
  for (int f = 0; f < nf; ++f)
    out.direction.row(f) =
        deformed.to_world(f, Vec2(std::cos(out.theta(f)), std::sin(out.theta(f)))).normalized();
  out.singularities = cross_field_singularities(deformed, out.theta);
  return out;
}

}  // namespace framefield
