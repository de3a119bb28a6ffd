#include "framefield/deform/detail/rotation_fit.h"

#include <cmath>

#include <Eigen/SVD>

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

}  // namespace detail
}  // namespace framefield
