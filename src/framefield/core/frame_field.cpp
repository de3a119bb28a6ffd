#include "framefield/core/frame_field.h"

#include <string>

#include "framefield/core/error.h"

namespace framefield {

Mat2 FrameField::tensor(int f) const {
  Mat2 T;
  T << W(f, 0), W(f, 1), W(f, 1), W(f, 2);
  return T;
}

Mat2 FrameField::frame(int f) const { return compose_frame(theta(f), tensor(f)); }

FrameField frame_field_from_vectors(const TriMesh& mesh, const MatXd& U, const MatXd& V) {
  const int nf = mesh.num_faces();
  if (U.rows() != nf || V.rows() != nf || U.cols() != 3 || V.cols() != 3)
    throw InvalidInput("frame_field_from_vectors: U and V must be #F x 3 (#F = " +
                       std::to_string(nf) + ")");
  FrameField field;
  field.theta.resize(nf);
  field.W.resize(nf, 3);
  for (int f = 0; f < nf; ++f) {
    Mat2 A;
    A.col(0) = mesh.to_local(f, U.row(f).transpose());
    A.col(1) = mesh.to_local(f, V.row(f).transpose());
    CrossTensor ct;
    try {
      ct = decompose_frame(A);
    } catch (const InvalidInput& e) {
      throw InvalidInput("frame_field_from_vectors: face " + std::to_string(f) + ": " + e.what());
    }
    field.theta(f) = ct.theta;
    field.W.row(f) << ct.W(0, 0), ct.W(0, 1), ct.W(1, 1);
  }
  return field;
}

void frame_field_to_vectors(const TriMesh& mesh, const FrameField& field, MatXd& U, MatXd& V) {
  const int nf = mesh.num_faces();
  U.resize(nf, 3);
  V.resize(nf, 3);
  for (int f = 0; f < nf; ++f) {
    const Mat2 A = field.frame(f);
    U.row(f) = mesh.to_world(f, A.col(0)).transpose();
    V.row(f) = mesh.to_world(f, A.col(1)).transpose();
  }
}

FrameField identity_frame_field(int num_faces) {
  FrameField field;
  field.theta.setZero(num_faces);
  field.W.resize(num_faces, 3);
  for (int f = 0; f < num_faces; ++f) field.W.row(f) << 1.0, 0.0, 1.0;
  return field;
}

}  // namespace framefield
