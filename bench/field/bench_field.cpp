// Frame-field interpolation timings in the style of the paper's Table 1:
//
//   bench_field [mesh_dir]
//
// For every mesh of mesh_dir (default meshes/): faces, constrained faces and the best
// of 3 wall times of interpolate_frame_field. Constraints come from
// <name>_frame_constraints.txt next to the mesh, else from curvature_constraints.
// On bumpy_cube the old formulation (real 2n x 2n cross system and the 3n x 3n L^B
// tensor system, kept below as a private copy) is timed in the same process, with the
// old solver backend (CHOLMOD supernodal) and with the current SpdSolver, and the
// results are compared. Then the re-solve of FrameFieldInterpolator with new values on the
// same faces against a fresh interpolate_frame_field (issue 7 §5). Last, the deformation-type system (cotan + small diagonal,
// #V x #V) is factored with SpdSolver.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/SparseCholesky>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/laplacian.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/sparse_solver.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/frame_field_interpolation.h"

#ifdef FRAMEFIELD_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

using namespace framefield;
using Clock = std::chrono::steady_clock;

namespace {

double best_of(int runs, const std::function<void()>& fn) {
  double best = 1e300;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    fn();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

// ---- Baseline: the direct formulation (one real D n x D n system per part). ----

enum class Backend { old_supernodal, spd_solver };

MatXd factor_and_solve(const SpMat& A, const VecXd& b, Backend backend) {
  if (backend == Backend::spd_solver) {
    SpdSolver s;
    s.factor(A, "baseline");
    return s.solve(b);
  }
#ifdef FRAMEFIELD_HAVE_CHOLMOD
  Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> s(A);
#else
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> s(A);
#endif
  if (s.info() != Eigen::Success) throw SolverError("baseline: factorisation failed");
  return s.solve(b);
}

// min sum_e w_e ||x_f0 - R(k_e) x_f1||^2 over free faces (index >= 0), others fixed.
template <int D, class BlockFn>
VecXd direct_solve(const TriMesh& mesh, const VecXd& w, const std::vector<int>& index, int n,
                   const MatXd& fixed, BlockFn block, Backend backend) {
  std::vector<Triplet> t;
  VecXd rhs = VecXd::Zero(D * n);
  for (int e = 0; e < mesh.num_edges(); ++e) {
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    if (f1 < 0 || !(w(e) > 0.0)) continue;
    const int i0 = index[f0], i1 = index[f1];
    if (i0 < 0 && i1 < 0) continue;
    const Eigen::Matrix<double, D, D> R = block(mesh.transport(e));
    for (int d = 0; d < D; ++d) {
      if (i0 >= 0) t.emplace_back(D * i0 + d, D * i0 + d, w(e));
      if (i1 >= 0) t.emplace_back(D * i1 + d, D * i1 + d, w(e));
    }
    if (i0 >= 0 && i1 >= 0) {
      for (int r = 0; r < D; ++r)
        for (int c = 0; c < D; ++c) {
          if (i0 > i1)
            t.emplace_back(D * i0 + r, D * i1 + c, -w(e) * R(r, c));
          else
            t.emplace_back(D * i1 + c, D * i0 + r, -w(e) * R(r, c));
        }
    } else if (i0 >= 0) {
      rhs.segment<D>(D * i0) += w(e) * (R * fixed.row(f1).transpose());
    } else {
      rhs.segment<D>(D * i1) += w(e) * (R.transpose() * fixed.row(f0).transpose());
    }
  }
  SpMat A(D * n, D * n);
  A.setFromTriplets(t.begin(), t.end());
  return factor_and_solve(A, rhs, backend);
}

// The old interpolate_frame_field for a mesh whose components all hold a constraint.
FrameField direct_interpolation(const TriMesh& mesh, const FrameConstraints& c, Backend backend) {
  const int nf = mesh.num_faces();
  const VecXd w = face_edge_weights(mesh, FaceWeights::geometric);
  std::vector<int> index(nf, 0);
  MatXd U = MatXd::Zero(nf, 2), X = MatXd::Zero(nf, 3);
  const double r2 = std::sqrt(2.0);
  std::vector<double> theta(c.faces.size());
  for (size_t i = 0; i < c.faces.size(); ++i) {
    const CrossTensor ct = decompose_frame(c.frames[i]);
    theta[i] = ct.theta;
    index[c.faces[i]] = -1;
    U.row(c.faces[i]) << std::cos(4.0 * ct.theta), std::sin(4.0 * ct.theta);
    X.row(c.faces[i]) << ct.W(0, 0), r2 * ct.W(0, 1), ct.W(1, 1);
  }
  int n = 0;
  for (int f = 0; f < nf; ++f)
    if (index[f] == 0) index[f] = n++;
  const VecXd u = direct_solve<2>(
      mesh, w, index, n, U, [](double k) { return rotation(4.0 * k); }, backend);
  const VecXd x = direct_solve<3>(mesh, w, index, n, X, tensor_transport, backend);
  FrameField field;
  field.theta.resize(nf);
  field.W.resize(nf, 3);
  for (int f = 0; f < nf; ++f) {
    if (index[f] >= 0) {
      U.row(f) = u.segment<2>(2 * index[f]).transpose();
      X.row(f) = x.segment<3>(3 * index[f]).transpose();
    }
    field.theta(f) = wrap_positive(0.25 * std::atan2(U(f, 1), U(f, 0)), 0.5 * kPi);
    field.W.row(f) << X(f, 0), X(f, 1) / r2, X(f, 2);
  }
  for (size_t i = 0; i < c.faces.size(); ++i)
    field.theta(c.faces[i]) = wrap_positive(theta[i], 0.5 * kPi);
  return field;
}

void compare(const char* label, const FrameField& a, const FrameField& b) {
  double cross = 0.0;
  for (int f = 0; f < a.size(); ++f)
    cross = std::max(cross, std::abs(wrap_centered(a.theta(f) - b.theta(f), 0.5 * kPi)));
  std::printf("  %s: max |dtheta| %.2e, max |dW| %.2e\n", label, cross,
              (a.W - b.W).cwiseAbs().maxCoeff());
}

}  // namespace

int main(int argc, char** argv) {
  try {
    namespace fs = std::filesystem;
    const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::path(FRAMEFIELD_SOURCE_DIR) / "meshes";
    std::vector<fs::path> meshes;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".off" || ext == ".obj" || ext == ".ply") meshes.push_back(entry.path());
    }
    std::sort(meshes.begin(), meshes.end());
    std::printf("SpdSolver backend: %s; interpolation: best of 3 runs\n\n", SpdSolver::backend());
    std::printf("%-20s %8s %10s %10s %s\n", "mesh", "faces", "constr.", "interp s", "constraints");
    for (const fs::path& path : meshes) {
      const std::string stem = path.stem().string();
      try {
        MeshReadOptions options;
        options.components = ComponentMode::keep_all;
        const TriMesh mesh = read_mesh(path.string(), options);
        const fs::path cons_file = path.parent_path() / (stem + "_frame_constraints.txt");
        const bool from_file = fs::exists(cons_file);
        const FrameConstraints c = from_file ? read_face_constraints_text(cons_file.string(), mesh)
                                             : curvature_constraints(mesh);
        FrameField field;
        const double t = best_of(3, [&] { field = interpolate_frame_field(mesh, c); });
        std::printf("%-20s %8d %10zu %10.4f %s\n", stem.c_str(), mesh.num_faces(), c.faces.size(),
                    t, from_file ? "file" : "curvature");
        if (stem != "bumpy_cube") continue;

        FrameField old_field, old_spd;
        const double t_old =
            best_of(3, [&] { old_field = direct_interpolation(mesh, c, Backend::old_supernodal); });
        const double t_spd =
            best_of(3, [&] { old_spd = direct_interpolation(mesh, c, Backend::spd_solver); });
        std::printf("  old 2n + 3n real systems, CHOLMOD supernodal: %.4f s (%.1fx slower)\n",
                    t_old, t_old / t);
        std::printf("  old 2n + 3n real systems, current SpdSolver:  %.4f s (%.1fx slower)\n",
                    t_spd, t_spd / t);
        compare("new vs old", field, old_field);
        compare("new vs old with SpdSolver", field, old_spd);

        // Re-solving with new constraint values on the same faces (issue 7 §5): the
        // factorisations of FrameFieldInterpolator against a fresh interpolate_frame_field.
        FrameConstraints moved = c;
        for (Mat2& fr : moved.frames) fr = rotation(0.3) * fr * 1.5;
        const double t_setup =
            best_of(3, [&] { FrameFieldInterpolator interpolator(mesh, c.faces); });
        const FrameFieldInterpolator interpolator(mesh, c.faces);
        FrameField resolved;
        const double t_resolve = best_of(3, [&] { resolved = interpolator.interpolate(moved.frames); });
        FrameField fresh;
        const double t_fresh = best_of(3, [&] { fresh = interpolate_frame_field(mesh, moved); });
        std::printf("  new values on the same faces: fresh interpolate_frame_field %.4f s, "
                    "FrameFieldInterpolator setup %.4f s, re-solve %.4f s (%.1fx faster)\n",
                    t_fresh, t_setup, t_resolve, t_fresh / t_resolve);
        compare("re-solve vs fresh", resolved, fresh);

        // Deformation-type system: cotan stiffness plus a small mass term, #V x #V.
        SpMat K = cotan_laplacian(mesh);
        const VecXd M = vertex_areas(mesh);
        for (int i = 0; i < K.rows(); ++i) K.coeffRef(i, i) += 1e-3 * M(i);
        const SpMat lower = K.triangularView<Eigen::Lower>();
        const double t_k = best_of(3, [&] {
          SpdSolver s;
          s.factor(lower, "cotan");
        });
        std::printf("  cotan + mass (%d x %d) factor, SpdSolver %s: %.4f s\n",
                    static_cast<int>(K.rows()), static_cast<int>(K.rows()), SpdSolver::backend(),
                    t_k);
#ifdef FRAMEFIELD_HAVE_CHOLMOD
        const double t_ks =
            best_of(3, [&] { Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> s(lower); });
        std::printf("  cotan + mass factor, CHOLMOD supernodal: %.4f s\n", t_ks);
#endif
      } catch (const std::exception& e) {
        std::printf("%-20s skipped: %s\n", stem.c_str(), e.what());
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_field: %s\n", e.what());
    return 1;
  }
}
