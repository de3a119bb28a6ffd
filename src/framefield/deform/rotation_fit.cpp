#include "framefield/deform/detail/rotation_fit.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "framefield/deform/detail/deform_checks.h"

namespace framefield {
namespace detail {

using Mat32 = Eigen::Matrix<double, 3, 2>;

Mat2 best_rotation(const Mat2& M) {
  const double c = M(0, 0) + M(1, 1), s = M(1, 0) - M(0, 1);
  const double r = std::hypot(c, s);
  if (!(r > 0.0)) return Mat2::Identity();
  Mat2 R;
  R << c / r, -s / r, s / r, c / r;
  return R;
}

Mat32 polar_factor(const Mat32& M) {
  const Mat2 S = M.transpose() * M;
  const double tr = S.trace(), det = S.determinant();
  if (tr > 0.0 && det > 1e-12 * tr * tr) {
    // S^(-1/2) = t (S + sqrt(det) I)^-1, t = sqrt(tr + 2 sqrt(det)).
    const double sd = std::sqrt(det);
    const double t = std::sqrt(tr + 2.0 * sd);
    const double a = S(0, 0) + sd, b = S(0, 1), d = S(1, 1) + sd;
    const double k = t / (a * d - b * b);
    Mat2 inv;
    inv << k * d, -k * b, -k * b, k * a;
    return M * inv;
  }
  Eigen::JacobiSVD<Mat32> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU().leftCols<2>() * svd.matrixV().transpose();
}

void place_rigidly(MatXd& P, const MatXd& P0, const VecXd& weight, bool planar) {
  const double total = weight.sum();
  if (!(total > 0.0)) return;
  const Vec3 c = (P.transpose() * weight) / total, c0 = (P0.transpose() * weight) / total;
  Mat3 H = Mat3::Zero();  // sum weight (p0 - c0)(p - c)^T
  for (int v = 0; v < P.rows(); ++v) {
    if (weight(v) == 0.0) continue;
    H += weight(v) * (P0.row(v).transpose() - c0) * (P.row(v).transpose() - c).transpose();
  }
  Mat3 R = Mat3::Identity();
  if (planar) {
    R.topLeftCorner<2, 2>() = best_rotation(H.topLeftCorner<2, 2>());
  } else {
    Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 D = Mat3::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    R = svd.matrixU() * D * svd.matrixV().transpose();
  }
  for (int v = 0; v < P.rows(); ++v) P.row(v) = (R * (P.row(v).transpose() - c) + c0).transpose();
  if (planar) P.col(2).setZero();
}

FaceNeighbourhood face_neighbourhood(const TriMesh& rest, int f) {
  FaceNeighbourhood nb;
  for (int i = 0; i < 3; ++i) nb.ids[nb.count++] = rest.F(f, i);
  for (int i = 0; i < 3; ++i) {
    const int g = rest.TT(f, i);
    if (g < 0) continue;
    for (int j = 0; j < 3; ++j) {
      const int v = rest.F(g, j);
      if (v != rest.F(f, i) && v != rest.F(f, (i + 1) % 3)) nb.ids[nb.count++] = v;
    }
  }
  Vec3 c0 = Vec3::Zero();
  for (int i = 0; i < nb.count; ++i) c0 += rest.V.row(nb.ids[i]).transpose();
  c0 /= nb.count;
  for (int i = 0; i < nb.count; ++i) nb.rest[i] = rest.V.row(nb.ids[i]).transpose() - c0;
  nb.normal = rest.N.row(f).transpose();
  return nb;
}

Vec3 carried_normal(const FaceNeighbourhood& nb, const MatXd& V) {
  // sum (q - c)(r - c0)^T = sum q (r - c0)^T: the rest points are centred.
  Mat3 H = Mat3::Zero();  // rest -> deformed
  for (int i = 0; i < nb.count; ++i) H += vertex_of(V, nb.ids[i]) * nb.rest[i].transpose();
  return nearest_rotation(H) * nb.normal;
}

Vec3 carried_rest_normal(const TriMesh& rest, const MatXd& V, int f) {
  return carried_normal(face_neighbourhood(rest, f), V);
}

Mat3 nearest_rotation(const Mat3& H) {
  // R = U diag(1, 1, det U V^T) V^T from H = U S V^T, with the two larger singular
  // directions taken from the closed-form eigenvectors of H^T H (much cheaper than an
  // iterative SVD): u_i = H v_i / s_i, and the third columns are the cross products,
  // which turns the sign of the smallest singular value where det H < 0. Where the
  // two larger singular values are not well defined, by SVD.
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(H.transpose() * H);  // ascending eigenvalues
  Vec3 v1 = eig.eigenvectors().col(2), v2 = eig.eigenvectors().col(1);
  Vec3 u1 = H * v1;
  const double n1 = u1.norm();
  if (n1 > 0.0 && std::isfinite(n1)) {
    u1 /= n1;
    Vec3 u2 = H * v2;
    u2 -= u2.dot(u1) * u1;
    v2 -= v2.dot(v1) * v1;
    const double n2 = u2.norm(), m2 = v2.norm();
    if (n2 > 1e-6 * n1 && m2 > 0.5) {
      u2 /= n2;
      v2 /= m2;
      Mat3 U, V;
      U << u1, u2, u1.cross(u2);
      V << v1, v2, v1.cross(v2);
      return U * V.transpose();
    }
  }
  Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace detail
}  // namespace framefield
