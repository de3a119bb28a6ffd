#pragma once
/// \file face_systems.h
/// Internal (namespace detail): the sparse systems of face-based energies shared by the
/// field solvers (interpolation, curvature fields, cross fields on deformed meshes).
///
/// Every energy here is, over a set of free faces,
///   sum_e w_e |x_f0 - r(k_e) x_f1|^2 + sum_f d_f |x_f - y_f|^2,   |r| = 1,
/// the other faces fixed: a Hermitian positive (semi-)definite system on the free-face
/// graph. The free faces are numbered once in a fill-reducing (AMD) order, and systems
/// are assembled already permuted, so one symbolic analysis serves every system on them.

#include <string>
#include <vector>

#include <Eigen/SparseCholesky>

#include "framefield/core/error.h"
#include "framefield/core/tri_mesh.h"

namespace framefield::detail {

/// The unknowns of a face system and their elimination order.
struct FreeFaces {
  VecXd w;                  ///< #E edge weights (0 on boundary edges)
  std::vector<int> index;   ///< #F unknown id (elimination order) or -1 for a fixed face
  int count = 0;            ///< number of unknowns
};

/// True when edge e couples its two faces (interior edge, weight > 0).
inline bool couples(const TriMesh& mesh, const VecXd& w, int e) {
  return mesh.EF(e, 1) >= 0 && w(e) > 0.0;
}

/// Numbers the faces with free[f] != 0 in AMD order of their face graph.
/// \param w #E edge weights.
FreeFaces order_free_faces(const TriMesh& mesh, const std::vector<char>& free, const VecXd& w);

/// Ids in range and unique; returns a per-face map: position in `faces` or -1.
/// \throw InvalidInput naming `fn`, `arg` and the first bad entry.
std::vector<int> constraint_slots(const char* fn, const TriMesh& mesh,
                                  const std::vector<int>& faces, const char* arg);

/// Lower triangle A and right-hand side b of the system of
///   sum_e w_e |x_f0 - r(k_e) x_f1|^2 + sum_f diag_f |x_f - target_f|^2
/// over the free faces of `ff`, the other faces fixed at `fixed` (#F values). `diag` and
/// `target` (#F each) may be null (no data term). Every free face gets a diagonal entry,
/// so all systems on one FreeFaces share one sparsity pattern.
template <class Scalar, class RotationFn>
void assemble(const TriMesh& mesh, const FreeFaces& ff,
              const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& fixed, RotationFn r,
              Eigen::SparseMatrix<Scalar>& A, Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b,
              const VecXd* diag = nullptr,
              const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>* target = nullptr) {
  using Eigen::numext::conj;
  std::vector<Eigen::Triplet<Scalar>> t;
  t.reserve(static_cast<size_t>(ff.count) + 3 * static_cast<size_t>(mesh.num_edges()));
  b.setZero(ff.count);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int i = ff.index[f];
    if (i < 0) continue;
    const double d = diag ? (*diag)(f) : 0.0;
    t.emplace_back(i, i, Scalar(d));
    if (target && d != 0.0) b(i) += d * (*target)(f);
  }
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (!couples(mesh, ff.w, e)) continue;
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    const int i0 = ff.index[f0], i1 = ff.index[f1];
    if (i0 < 0 && i1 < 0) continue;
    const double we = ff.w(e);
    const Scalar re = r(mesh.transport(e));
    if (i0 >= 0) t.emplace_back(i0, i0, Scalar(we));
    if (i1 >= 0) t.emplace_back(i1, i1, Scalar(we));
    if (i0 >= 0 && i1 >= 0) {
      // A(i0, i1) = -w r and A(i1, i0) = -w conj(r); keep the one below the diagonal.
      if (i0 > i1)
        t.emplace_back(i0, i1, -we * re);
      else
        t.emplace_back(i1, i0, -we * conj(re));
    } else if (i0 >= 0) {
      b(i0) += we * re * fixed(f1);
    } else {
      b(i1) += we * conj(re) * fixed(f0);
    }
  }
  A.resize(ff.count, ff.count);
  A.setFromTriplets(t.begin(), t.end());
}

/// Sparse Cholesky of systems assembled by `assemble` (already in elimination order).
/// factor() analyses the pattern the first time and reuses it afterwards (same
/// FreeFaces, hence the same pattern); solve() can be called many times per factor().
template <class Scalar>
class PreorderedCholesky {
 public:
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Mat = Eigen::SparseMatrix<Scalar>;

  void factor(const Mat& A, const std::string& what) {
    what_ = what;
    if (!analysed_) {
      llt_.analyzePattern(A);
      analysed_ = true;
    }
    llt_.factorize(A);
    if (llt_.info() != Eigen::Success)
      throw SolverError(what + ": Cholesky factorisation failed (matrix not positive definite)");
  }

  Vec solve(const Vec& b) const {
    Vec x = llt_.solve(b);
    if (llt_.info() != Eigen::Success || !x.allFinite())
      throw SolverError(what_ + ": triangular solve failed");
    return x;
  }

  Vec solve(const Mat& A, const Vec& b, const std::string& what) {
    factor(A, what);
    return solve(b);
  }

 private:
  Eigen::SimplicialLLT<Mat, Eigen::Lower, Eigen::NaturalOrdering<int>> llt_;
  bool analysed_ = false;
  std::string what_;
};

}  // namespace framefield::detail
