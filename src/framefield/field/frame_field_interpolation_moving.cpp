#include "framefield/field/frame_field_interpolation_moving.h"

#include <algorithm>
#include <complex>
#include <future>
#include <string>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/laplacian.h"
#include "framefield/core/topology.h"
#include "framefield/field/detail/face_systems.h"
#include "framefield/field/detail/interpolation_values.h"

namespace framefield {
namespace {

using Complex = std::complex<double>;
using SpMatC = Eigen::SparseMatrix<Complex>;
using VecXc = Eigen::VectorXcd;

// An interior edge with weight > 0 between the unknowns i0 (face EF(e, 0)) and i1.
struct Edge {
  int f0, f1;     // faces
  int i0, i1;     // unknown ids
  double weight;  // w_e
  double angle;   // transport k_e
  int entry;      // position of the lower-triangle entry (max(i0,i1), min(i0,i1)) in the values
};

// Position of entry (row, col) in a compressed column-major lower triangle.
int entry_of(const SpMat& A, int row, int col) {
  const int* inner = A.innerIndexPtr();
  const int* begin = inner + A.outerIndexPtr()[col];
  const int* end = inner + A.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  return static_cast<int>(it - inner);
}

// A gauge angle g per unknown with k_e = g_i0 - g_i1 (mod 2 pi) on every edge, by a
// breadth-first walk of the face graph; false if an edge closes a loop with holonomy
// (a curved surface).
bool flat_gauge(int n, const std::vector<Edge>& edges, VecXd& g) {
  std::vector<std::vector<std::pair<int, double>>> next(n);  // neighbour, g_nb - g_this
  for (const Edge& e : edges) {
    next[e.i0].push_back({e.i1, -e.angle});
    next[e.i1].push_back({e.i0, e.angle});
  }
  g = VecXd::Zero(n);
  std::vector<char> seen(n, 0);
  std::vector<int> queue;
  for (int root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    queue.assign(1, root);
    for (size_t q = 0; q < queue.size(); ++q)
      for (const auto& [j, step] : next[queue[q]])
        if (!seen[j]) {
          seen[j] = 1;
          g(j) = g(queue[q]) + step;
          queue.push_back(j);
        }
  }
  for (const Edge& e : edges)
    if (std::abs(wrap_centered(e.angle - (g(e.i0) - g(e.i1)), 2.0 * kPi)) > 1e-9) return false;
  return true;
}

Complex cross_rotation(double k) { return std::polar(1.0, 4.0 * k); }
Complex tensor_rotation(double k) { return std::polar(1.0, 2.0 * k); }

}  // namespace

struct MovingFrameFieldInterpolator::Impl {
  std::shared_ptr<const TriMesh> mesh;
  InterpolationOptions options;
  detail::FreeFaces all;  // every face an unknown, in AMD order of the whole face graph
  std::vector<int> comp;  // #F component label
  int num_comps = 0;
  std::vector<Edge> edges;
  std::vector<int> diag_entry;  // per unknown: position of its diagonal entry
  VecXd degree;                 // per unknown: sum of the weights of its edges
  SpMat scalar_A;               // the fixed pattern (lower triangle), values per set
  SpMatC cross_A, connection_A;
  // The pattern is in elimination order already (AMD of the whole face graph), so one
  // symbolic analysis serves every set; each set is a numeric factorisation.
  detail::PreorderedCholesky<Complex> cross, connection;
  detail::PreorderedCholesky<double> scalar;
  // A flat connection (a planar mesh): transport k_e = g_f0 - g_f1 (mod 2 pi) for a gauge
  // angle g per face, so the rotations exp(i n k_e) are d_f0 conj(d_f1) with
  // d_f = exp(i n g_f): both complex systems are D L D^* with L the scalar one, and one
  // real factorisation serves the three.
  bool flat = false;
  VecXd gauge;              // per unknown: g
  std::vector<char> fixed;  // per unknown, for the current factorisation
  bool factored = false;
  int refactorisations = 0;
  std::unique_ptr<FrameFieldInterpolator> fallback;  // a set missing a component

  // Fills the values of the three systems for the constrained unknowns `fixed` and
  // factors them (the tensor's two on a second thread).
  void refactor() {
    const int n = all.count;
    double* s = scalar_A.valuePtr();
    Complex* c = cross_A.valuePtr();
    Complex* z = connection_A.valuePtr();
    for (int i = 0; i < n; ++i) {
      const double d = fixed[i] ? 1.0 : degree(i);
      s[diag_entry[i]] = d;
      c[diag_entry[i]] = d;
      z[diag_entry[i]] = d;
    }
    for (const Edge& e : edges) {
      const int p = e.entry;
      if (fixed[e.i0] || fixed[e.i1]) {
        s[p] = 0.0;
        c[p] = 0.0;
        z[p] = 0.0;
        continue;
      }
      // As detail::assemble: A(i0, i1) = -w r, A(i1, i0) = -w conj(r); the lower one is kept.
      const bool lower = e.i0 > e.i1;
      const Complex rc = cross_rotation(e.angle), rz = tensor_rotation(e.angle);
      s[p] = -e.weight;
      c[p] = -e.weight * (lower ? rc : std::conj(rc));
      z[p] = -e.weight * (lower ? rz : std::conj(rz));
    }
    if (flat) {
      scalar.factor(scalar_A, "smooth_cross_field system");
      factored = true;
      ++refactorisations;
      return;
    }
    std::future<void> tensor = std::async(std::launch::async, [&] {
      connection.factor(connection_A, "harmonic_tensor_field system");
      scalar.factor(scalar_A, "harmonic_tensor_field system");
    });
    try {
      cross.factor(cross_A, "smooth_cross_field system");
    } catch (...) {
      tensor.wait();
      factored = false;
      throw;
    }
    try {
      tensor.get();
    } catch (...) {
      factored = false;
      throw;
    }
    factored = true;
    ++refactorisations;
  }

  // Right-hand side: b(free) += w r x_fixed over the edges from a free to a fixed face
  // (as detail::assemble); zero on the fixed unknowns, whose rows are the identity.
  template <class Scalar, class R>
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> rhs(const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& x,
                                               const std::vector<int>& slot, R r) const {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> b =
        Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(all.count);
    for (const Edge& e : edges) {
      const bool fixed0 = fixed[e.i0], fixed1 = fixed[e.i1];
      if (fixed0 == fixed1) continue;
      if (fixed1)
        b(e.i0) += e.weight * r(e.angle) * x(slot[e.f1]);
      else
        b(e.i1) += e.weight * Eigen::numext::conj(r(e.angle)) * x(slot[e.f0]);
    }
    return b;
  }
};

MovingFrameFieldInterpolator::MovingFrameFieldInterpolator(std::shared_ptr<const TriMesh> mesh,
                                                           const InterpolationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!mesh) throw InvalidInput("MovingFrameFieldInterpolator: no mesh");
  options.validate();
  Impl& m = *impl_;
  m.mesh = std::move(mesh);
  m.options = options;
  const TriMesh& M = *m.mesh;
  const int nf = M.num_faces();
  FaceComponents components = face_components(M);
  m.comp = std::move(components.label);
  m.num_comps = components.count();
  m.all = detail::order_free_faces(M, std::vector<char>(nf, 1),
                                   face_edge_weights(M, options.weights));
  const int n = m.all.count;
  m.degree = VecXd::Zero(n);
  std::vector<Triplet> t;
  t.reserve(static_cast<size_t>(n) + static_cast<size_t>(M.num_edges()));
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, 1.0);
  for (int e = 0; e < M.num_edges(); ++e) {
    if (!detail::couples(M, m.all.w, e)) continue;
    const int f0 = M.EF(e, 0), f1 = M.EF(e, 1);
    const int i0 = m.all.index[f0], i1 = m.all.index[f1];
    m.edges.push_back({f0, f1, i0, i1, m.all.w(e), M.transport(e), -1});
    m.degree(i0) += m.all.w(e);
    m.degree(i1) += m.all.w(e);
    t.emplace_back(std::max(i0, i1), std::min(i0, i1), 1.0);
  }
  m.flat = flat_gauge(n, m.edges, m.gauge);
  m.scalar_A.resize(n, n);
  m.scalar_A.setFromTriplets(t.begin(), t.end());
  m.scalar_A.makeCompressed();
  m.diag_entry.resize(n);
  for (int i = 0; i < n; ++i) m.diag_entry[i] = entry_of(m.scalar_A, i, i);
  for (Edge& e : m.edges) e.entry = entry_of(m.scalar_A, std::max(e.i0, e.i1), std::min(e.i0, e.i1));
  m.cross_A = m.scalar_A.cast<Complex>();
  m.connection_A = m.cross_A;
  m.fixed.assign(n, 0);
}

MovingFrameFieldInterpolator::~MovingFrameFieldInterpolator() = default;
MovingFrameFieldInterpolator::MovingFrameFieldInterpolator(
    MovingFrameFieldInterpolator&&) noexcept = default;
MovingFrameFieldInterpolator& MovingFrameFieldInterpolator::operator=(
    MovingFrameFieldInterpolator&&) noexcept = default;

int MovingFrameFieldInterpolator::refactorisations() const { return impl_->refactorisations; }
bool MovingFrameFieldInterpolator::flat() const { return impl_->flat; }

FrameField MovingFrameFieldInterpolator::interpolate(const FrameConstraints& constraints) {
  const char* fn = "MovingFrameFieldInterpolator::interpolate";
  Impl& m = *impl_;
  const TriMesh& M = *m.mesh;
  const size_t nc = constraints.faces.size();
  const std::vector<int> slot = detail::check_constraint_faces(fn, M, constraints);

  FrameField field;
  const detail::ConstraintValues v =
      detail::constraint_values(fn, constraints.faces, constraints.frames, M.num_faces(), field);

  std::vector<char> constrained_comp(m.num_comps, 0);
  for (int f : constraints.faces) constrained_comp[m.comp[f]] = 1;
  if (std::find(constrained_comp.begin(), constrained_comp.end(), 0) != constrained_comp.end()) {
    // A component without a constraint needs its smoothest field: the exact interpolator,
    // which takes the frames in the order of its own faces.
    std::vector<int> sorted = constraints.faces, kept;
    std::sort(sorted.begin(), sorted.end());
    if (m.fallback) {
      kept = m.fallback->faces();
      std::sort(kept.begin(), kept.end());
    }
    if (!m.fallback || kept != sorted)
      m.fallback = std::make_unique<FrameFieldInterpolator>(M, constraints.faces, m.options);
    const std::vector<int>& order = m.fallback->faces();
    std::vector<Mat2> frames(nc);
    for (size_t i = 0; i < nc; ++i) frames[i] = constraints.frames[slot[order[i]]];
    return m.fallback->interpolate(frames);
  }

  bool same = m.factored;
  for (int f = 0; f < M.num_faces(); ++f) {
    const char now = slot[f] >= 0;
    char& was = m.fixed[m.all.index[f]];
    if (was != now) same = false;
    was = now;
  }
  if (!same) m.refactor();
  const auto one = [](double) { return 1.0; };
  VecXc x, z;
  VecXd t;
  if (m.flat) {
    // In the gauge y = conj(d) x the complex systems are the real one: five real solves.
    VecXc yu(nc), yz(nc);
    for (size_t i = 0; i < nc; ++i) {
      const double g = m.gauge(m.all.index[constraints.faces[i]]);
      yu(i) = std::polar(1.0, -4.0 * g) * v.u(i);
      yz(i) = std::polar(1.0, -2.0 * g) * v.z(i);
    }
    const VecXc bu = m.rhs(yu, slot, one), bz = m.rhs(yz, slot, one);
    t = m.scalar.solve(m.rhs(v.t, slot, one));
    const VecXd ur = m.scalar.solve(bu.real()), ui = m.scalar.solve(bu.imag());
    const VecXd zr = m.scalar.solve(bz.real()), zi = m.scalar.solve(bz.imag());
    x.resize(m.all.count);
    z.resize(m.all.count);
    for (int i = 0; i < m.all.count; ++i) {
      x(i) = std::polar(1.0, 4.0 * m.gauge(i)) * Complex(ur(i), ui(i));
      z(i) = std::polar(1.0, 2.0 * m.gauge(i)) * Complex(zr(i), zi(i));
    }
  } else {
    x = m.cross.solve(m.rhs(v.u, slot, cross_rotation));
    t = m.scalar.solve(m.rhs(v.t, slot, one));
    z = m.connection.solve(m.rhs(v.z, slot, tensor_rotation));
  }
  std::vector<int> free_index(M.num_faces(), -1);
  for (int f = 0; f < M.num_faces(); ++f)
    if (slot[f] < 0) free_index[f] = m.all.index[f];
  detail::store_solution(free_index, x, t, z, field);
  return field;
}

}  // namespace framefield
