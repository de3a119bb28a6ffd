#include "framefield/param/integer_grid_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/sparse_solver.h"
#include "framefield/param/cut_graph.h"
#include "framefield/param/integer_rounding.h"
#include "framefield/param/seamless_system.h"
#include "framefield/param/uv_untangle.h"

namespace framefield {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Continuous unknowns are snapped to multiples of 2^-20 of a cell, so a corner UV (a signed
// permutation of them plus integers) and R^k uv + t are exact while |uv| < 2^30.
constexpr double kQuantum = 1.0 / 1048576.0;
constexpr double kMaxCells = 1073741824.0;

std::string face_list(const std::vector<int>& faces) {
  std::string s;
  for (size_t i = 0; i < faces.size() && i < 10; ++i) s += (i ? ", " : "") + std::to_string(faces[i]);
  if (faces.size() > 10) s += ", ... (" + std::to_string(faces.size()) + " in all)";
  return s;
}

void validate(const TriMesh& mesh, const MatXd& dir, double h, const IntegerGridOptions& o) {
  const std::string fn = "integer_grid_map: ";
  const int nf = mesh.num_faces();
  if (nf == 0) throw InvalidInput(fn + "the mesh has no face");
  if (dir.rows() != nf || dir.cols() != 3)
    throw InvalidInput(fn + "cross_dir must be #F x 3 = " + std::to_string(nf) + " x 3, got " +
                       std::to_string(dir.rows()) + " x " + std::to_string(dir.cols()));
  for (int f = 0; f < nf; ++f) {
    const Vec3 d = dir.row(f).transpose();
    if (!d.allFinite())
      throw InvalidInput(fn + "cross_dir row " + std::to_string(f) + " (face " +
                         std::to_string(f) + ") is not finite");
    if (std::abs(d.norm() - 1.0) > 1e-6)
      throw InvalidInput(fn + "cross_dir row " + std::to_string(f) + " (face " +
                         std::to_string(f) + ") is not a unit vector (length " +
                         std::to_string(d.norm()) + ")");
    if (std::abs(d.dot(mesh.N.row(f).transpose())) > 1e-6)
      throw InvalidInput(fn + "cross_dir row " + std::to_string(f) + " (face " +
                         std::to_string(f) + ") is not tangent to its face");
  }
  if (!std::isfinite(h) || !(h > 0.0))
    throw InvalidInput(fn + "the edge length h must be finite and > 0, got " + std::to_string(h));
  if (mesh.bbox_diagonal() / h > 0.25 * kMaxCells)
    throw InvalidInput(fn + "the edge length h = " + std::to_string(h) +
                       " is too small for the mesh (more than 2^28 cells across it)");
  o.validate();
}

struct Solution {
  VecXd xc, xi;  ///< continuous unknowns (snapped to the quantum) and integer unknowns
};

// The continuous part of the system, factored (first time) or refactored (same pattern).
struct ContinuousPart {
  SpMat AcT;
  SpdSolver solver;
};

void factor_continuous(const SeamlessLayout& layout, const SeamlessSystem& sys, ContinuousPart& c,
                       bool first) {
  c.AcT = sys.Ac.transpose();
  if (layout.num_continuous == 0) return;
  const SpMat Kcc = c.AcT * sys.Ac;
  if (first)
    c.solver.factor(Kcc, "integer_grid_map: seamless system");
  else
    c.solver.refactor(Kcc);
}

// The corners of the fixed vertices (singular or pinned), each UV an integer combination of
// the integer unknowns.
struct FixedCorner {
  int face, corner;
  std::vector<std::pair<int, Eigen::Vector2i>> terms;  ///< (integer column, coefficients)
};

std::vector<FixedCorner> fixed_corners(const TriMesh& mesh, const CombedCut& cut,
                                       const SeamlessLayout& layout) {
  std::vector<FixedCorner> out;
  for (int r = 0; r < 3 * mesh.num_faces(); ++r) {
    const int v = mesh.F(r / 3, r % 3);
    // Both coordinates fixed (a boundary vertex may have one integer, one continuous).
    if (layout.continuous_index(2 * v) >= 0 || layout.continuous_index(2 * v + 1) >= 0) continue;
    FixedCorner c{r / 3, r % 3, {}};
    for (const CopyTerm& t : layout.copy_expr[cut.corner_copy(r)])
      for (int comp = 0; comp < 2; ++comp) {
        const int col = layout.integer_index(2 * t.block + comp);
        if (col >= 0) c.terms.push_back({col, t.M.col(comp)});
      }
    out.push_back(std::move(c));
  }
  return out;
}

// A fixed corner's UV seen in the chart of another face: R^K (its terms) + the translations
// of the cut edges crossed on the way, all integer combinations of the integer unknowns.
using IntTerms = std::vector<std::pair<int, Eigen::Vector2i>>;

struct NearPair {
  int i, j;           ///< fixed corners
  IntTerms expr_diff;  ///< uv_j - (uv_i carried into the chart of j), in integer unknowns
};

// Pairs of fixed corners of different vertices in faces at most `depth` steps apart, with
// the difference of their UVs in one chart (across cut edges through their transitions).
std::vector<NearPair> near_fixed_pairs(const TriMesh& mesh, const CombedCut& cut,
                                       const SeamlessLayout& layout,
                                       const std::vector<FixedCorner>& fixed, int depth) {
  const int nv = mesh.num_vertices();
  std::vector<std::vector<int>> in_face(mesh.num_faces());
  for (size_t i = 0; i < fixed.size(); ++i) in_face[fixed[i].face].push_back(static_cast<int>(i));
  struct Front {
    int face, K;
    IntTerms T;  ///< uv in this chart = R^K uv_i + T
  };
  std::vector<NearPair> pairs;
  std::vector<int> seen(mesh.num_faces(), -1), done_vertex(nv, -1);
  for (size_t i = 0; i < fixed.size(); ++i) {
    const int a = mesh.F(fixed[i].face, fixed[i].corner);
    std::vector<Front> frontier{{fixed[i].face, 0, {}}}, next;
    seen[fixed[i].face] = static_cast<int>(i);
    for (int step = 0; step <= depth && !frontier.empty(); ++step) {
      next.clear();
      for (const Front& fr : frontier) {
        for (int j : in_face[fr.face]) {
          const int b = mesh.F(fixed[j].face, fixed[j].corner);
          if (b <= a || done_vertex[b] == static_cast<int>(i)) continue;
          done_vertex[b] = static_cast<int>(i);
          NearPair p{static_cast<int>(i), j, fixed[j].terms};
          const Eigen::Matrix2i R = quarter_turn(fr.K);
          for (const auto& [col, m] : fixed[i].terms) p.expr_diff.push_back({col, -(R * m)});
          for (const auto& [col, m] : fr.T) p.expr_diff.push_back({col, -m});
          pairs.push_back(std::move(p));
        }
        if (step == depth) continue;
        for (int k = 0; k < 3; ++k) {
          const int g = mesh.TT(fr.face, k);
          if (g < 0 || seen[g] == static_cast<int>(i)) continue;
          seen[g] = static_cast<int>(i);
          const int e = mesh.FE(fr.face, k);
          Front nx{g, fr.K, fr.T};
          if (cut.cut_edge(e)) {
            // EF(e, 0) -> EF(e, 1): uv_1 = R^r uv_0 + t, t = L tau_b.
            const int r = cut.edge_rotation(e), b = cut.edge_branch(e);
            const Eigen::Matrix2i Rr = quarter_turn(r);
            const Eigen::Matrix2i L = cut.edge_branch_reversed(e) ? Eigen::Matrix2i(-Rr)
                                                                  : Eigen::Matrix2i::Identity();
            const bool forward = mesh.EF(e, 0) == fr.face;
            const Eigen::Matrix2i A = forward ? Rr : quarter_turn(-r);  // uv_g = A uv_f + ..
            IntTerms T;
            for (const auto& [col, m] : fr.T) T.push_back({col, A * m});
            for (int comp = 0; comp < 2; ++comp) {
              const int col = layout.integer_index(2 * (nv + b) + comp);
              if (col < 0) continue;
              const Eigen::Vector2i lc = L.col(comp);
              T.push_back({col, forward ? lc : Eigen::Vector2i(-(A * lc))});
            }
            nx.K = fr.K + (forward ? r : -r);
            nx.T = std::move(T);
          }
          next.push_back(std::move(nx));
        }
      }
      frontier.swap(next);
    }
  }
  return pairs;
}

// The reduced dense system of the integer unknowns: the constraints are eliminated
// (x_i = P w) and the response of the continuous unknowns to each free integer unknown is
// one back-substitution (a Schur complement on the factor of the continuous part).
struct ReducedSystem {
  MatXd S;
  VecXd g;
};

ReducedSystem reduced_system(const SeamlessLayout& layout, const SeamlessSystem& sys,
                             const MatXd& P, ContinuousPart& c) {
  const SpMat Ps = P.sparseView();
  const SpMat Aw = sys.Ai * Ps;
  ReducedSystem r;
  r.S = MatXd(SpMat(Aw.transpose() * Aw));
  r.g = Aw.transpose() * sys.b;
  if (layout.num_continuous > 0) {
    const SpMat Kcw = c.AcT * Aw;
    r.g -= Kcw.transpose() * c.solver.solve(c.AcT * sys.b).col(0);
    constexpr int kBlock = 64;  // columns per back-substitution batch (bounds the memory)
    for (int j0 = 0; j0 < Kcw.cols(); j0 += kBlock) {
      const int nb = std::min<int>(kBlock, static_cast<int>(Kcw.cols()) - j0);
      const MatXd X = c.solver.solve(MatXd(Kcw.middleCols(j0, nb)));
      r.S.middleCols(j0, nb) -= Kcw.transpose() * X;
    }
    r.S = 0.5 * (r.S + r.S.transpose()).eval();
  }
  return r;
}

// Greedy rounding on the reduced system, keeping nearby fixed vertices off one integer
// point: two singular vertices a few faces apart rounded to the same point collapse the
// triangles between them, which no relaxation of the continuous unknowns can undo. Each
// such pair gets a condition (their UVs, in one chart, one cell apart along the axis where
// the relaxed map separates them most) and the rounding is redone, up to 4 times.
VecXd round_integers(const SeamlessLayout& layout, const ReducedSystem& red, const MatXd& P,
                     const std::vector<NearPair>& near, int* conditions_used) {
  if (layout.num_integer == 0) return VecXd();
  std::vector<RoundingCondition> conditions;
  VecXd relaxed, xi;
  for (int attempt = 0;; ++attempt) {
    const VecXd w = round_integers_greedily(red.S, red.g, conditions, "integer_grid_map", &relaxed);
    xi = integer_values(P, w, "integer_grid_map");
    if (attempt == 4) break;
    bool added = false;
    for (const NearPair& p : near) {
      Vec2 diff_now = Vec2::Zero();
      for (const auto& [col, m] : p.expr_diff) diff_now += m.cast<double>() * xi(col);
      if (diff_now != Vec2::Zero()) continue;
      // The difference of the two corners as a function of w: (D P) w.
      MatXd DP = MatXd::Zero(2, P.cols());
      for (const auto& [col, m] : p.expr_diff) DP += m.cast<double>() * P.row(col);
      if (DP.isZero()) continue;  // the same point whatever the integers
      const Vec2 diff = DP * relaxed;
      const int axis = std::abs(diff.x()) >= std::abs(diff.y()) ? 0 : 1;
      conditions.push_back({DP.row(axis).transpose(), diff(axis) >= 0.0 ? 1.0 : -1.0});
      added = true;
    }
    if (!added) break;
    if (conditions_used) *conditions_used = static_cast<int>(conditions.size());
  }
  return xi;
}

// The continuous unknowns for fixed integers, snapped to the quantum.
VecXd solve_continuous(const SeamlessLayout& layout, const SeamlessSystem& sys,
                       const ContinuousPart& c, const VecXd& xi) {
  if (layout.num_continuous == 0) return VecXd();
  VecXd rhs = sys.b;
  if (layout.num_integer > 0) rhs -= sys.Ai * xi;
  VecXd xc = c.solver.solve(c.AcT * rhs).col(0);
  for (int i = 0; i < xc.size(); ++i) xc(i) = std::round(xc(i) / kQuantum) * kQuantum;
  return xc;
}

// Exact corner UVs from the snapped solution.
MatXd corner_uvs(const TriMesh& mesh, const CombedCut& cut, const SeamlessLayout& layout,
                 const Solution& s) {
  const int ncopies = static_cast<int>(layout.copy_expr.size());
  MatXd copy_uv(ncopies, 2);
  for (int c = 0; c < ncopies; ++c) {
    double real[2] = {0.0, 0.0};
    long long whole[2] = {0, 0};
    for (const auto& t : layout.copy_expr[c])
      for (int comp = 0; comp < 2; ++comp) {
        const int x = 2 * t.block + comp;
        for (int a = 0; a < 2; ++a) {
          if (t.M(a, comp) == 0) continue;
          if (layout.continuous_index(x) >= 0)
            real[a] += t.M(a, comp) * s.xc(layout.continuous_index(x));
          else if (layout.integer_index(x) >= 0)
            whole[a] += t.M(a, comp) * static_cast<long long>(s.xi(layout.integer_index(x)));
        }
      }
    for (int a = 0; a < 2; ++a) copy_uv(c, a) = real[a] + static_cast<double>(whole[a]);
  }
  MatXd uv(3 * mesh.num_faces(), 2);
  for (int r = 0; r < uv.rows(); ++r) uv.row(r) = copy_uv.row(cut.corner_copy(r));
  return uv;
}

double signed_uv_area(const MatXd& uv, int f) {
  const Vec2 a = uv.row(3 * f + 1) - uv.row(3 * f), b = uv.row(3 * f + 2) - uv.row(3 * f);
  return a.x() * b.y() - a.y() * b.x();
}

// Faces whose UV triangle is flipped or degenerate, and the fans of the interior vertices
// whose UV triangles are all positive but wind around them by the wrong angle: a map is
// locally injective at v only if its corner angles there sum to 2 pi (1 - index(v)). A
// wrong sum (a regular vertex covered twice, a cone of 90 degrees where the field asks for
// 450) folds the map with no negative triangle, and the extraction finds no quad there.
std::vector<int> invalid_faces(const TriMesh& mesh, const CombedCut& cut, const MatXd& uv,
                               const std::vector<int>& vf_start, const std::vector<int>& vf) {
  const int nf = mesh.num_faces(), nv = mesh.num_vertices();
  std::vector<char> bad(nf, 0);
  VecXd angle = VecXd::Zero(nv);
  for (int f = 0; f < nf; ++f) {
    if (!(signed_uv_area(uv, f) > 0.0)) {
      bad[f] = 1;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const Vec2 a = uv.row(3 * f + (k + 1) % 3) - uv.row(3 * f + k);
      const Vec2 b = uv.row(3 * f + (k + 2) % 3) - uv.row(3 * f + k);
      angle(mesh.F(f, k)) += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (mesh.boundary_vertex(v) || vf_start[v] == vf_start[v + 1]) continue;
    bool positive = true;
    for (int j = vf_start[v]; j < vf_start[v + 1]; ++j) positive = positive && !bad[vf[j]];
    // With every triangle of the fan positive, the sum is a whole number of turns off.
    if (!positive || std::abs(angle(v) - 2.0 * kPi * (1.0 - cut.index(v))) < 0.5 * kPi) continue;
    for (int j = vf_start[v]; j < vf_start[v + 1]; ++j) bad[vf[j]] = 2;
  }
  std::vector<int> out;
  for (int f = 0; f < nf; ++f)
    if (bad[f]) out.push_back(f);
  return out;
}

// |h J_f - target|_F per face (J in cells per mesh unit, so h J = [d; N x d] is isometric).
VecXd distortion(const TriMesh& mesh, const CombedCut& cut, const MatXd& uv, double h) {
  VecXd d(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Mat2 D;
    D.col(0) = (uv.row(3 * f + 1) - uv.row(3 * f)).transpose();
    D.col(1) = (uv.row(3 * f + 2) - uv.row(3 * f)).transpose();
    const double c = std::cos(cut.theta(f)), s = std::sin(cut.theta(f));
    Mat2 T;
    T << c, s, -s, c;
    d(f) = (h * D * mesh.local_edges(f).inverse() - T).norm();  // D E^-1 = J
  }
  return d;
}

void fill_transitions(const TriMesh& mesh, const CombedCut& cut, const SeamlessLayout& layout,
                      const Solution& s, IntegerGridMap& out) {
  const int nf = mesh.num_faces(), nv = mesh.num_vertices();
  out.transition_rotation = MatXi::Zero(nf, 3);
  out.transition_translation = MatXi::Zero(nf, 6);
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (!cut.cut_edge(e)) continue;
    const int k = cut.edge_rotation(e), b = cut.edge_branch(e);
    Eigen::Vector2i tau;
    for (int a = 0; a < 2; ++a)
      tau(a) = static_cast<int>(s.xi(layout.integer_index(2 * (nv + b) + a)));
    const Vec2 taud = tau.cast<double>();
    const Vec2 t = cut.edge_branch_reversed(e) ? Vec2(-rotate_quarter(taud, k)) : taud;
    const Vec2 back = -rotate_quarter(t, -k);  // the inverse transition's translation
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    const int i0 = mesh.edge_index_in_face(f0, e), i1 = mesh.edge_index_in_face(f1, e);
    out.transition_rotation(f0, i0) = k;
    out.transition_rotation(f1, i1) = (4 - k) % 4;
    for (int a = 0; a < 2; ++a) {
      out.transition_translation(f0, 2 * i0 + a) = static_cast<int>(t(a));
      out.transition_translation(f1, 2 * i1 + a) = static_cast<int>(back(a));
    }
  }
  // The transitions hold exactly on every interior edge (a check of the whole construction).
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int g = mesh.TT(f, i);
      if (g < 0) continue;
      const Vec2 t(out.transition_translation(f, 2 * i), out.transition_translation(f, 2 * i + 1));
      for (int s2 = 0; s2 < 2; ++s2) {
        const int v = mesh.F(f, (i + s2) % 3);
        int kg = 0;
        while (mesh.F(g, kg) != v) ++kg;
        const Vec2 mine = out.corner_uv.row(3 * f + (i + s2) % 3).transpose();
        const Vec2 theirs = out.corner_uv.row(3 * g + kg).transpose();
        if (theirs != rotate_quarter(mine, out.transition_rotation(f, i)) + t)
          throw SolverError("integer_grid_map: the transition across edge " +
                            std::to_string(mesh.FE(f, i)) + " (faces " + std::to_string(f) +
                            ", " + std::to_string(g) + ") is not exact");
      }
    }
}

}  // namespace

double edge_length_for_quad_count(const TriMesh& mesh, double quads) {
  if (!std::isfinite(quads) || quads < 1.0)
    throw InvalidInput("edge_length_for_quad_count: the quad count must be finite and >= 1, got " +
                       std::to_string(quads));
  return std::sqrt(mesh.total_area() / quads);
}

IntegerGridMap integer_grid_map(const TriMesh& mesh, const MatXd& cross_dir, double h,
                                const IntegerGridOptions& options) {
  const auto t_start = Clock::now();
  validate(mesh, cross_dir, h, options);
  auto progress = [&](double x) {
    if (options.progress) options.progress("parametrize", x, options.progress_user);
  };
  const int nf = mesh.num_faces();
  VecXd theta(nf);
  for (int f = 0; f < nf; ++f) {
    const Vec3 d = cross_dir.row(f).transpose();
    theta(f) = std::atan2(d.dot(mesh.B2.row(f).transpose()), d.dot(mesh.B1.row(f).transpose()));
  }
  IntegerGridMap out;
  const CombedCut cut = comb_and_cut(mesh, theta, options.cancel_adjacent_singularities,
                                     options.cancel_distance * h,
                                     options.merge_distance * h);
  const SeamlessLayout layout = build_seamless_layout(mesh, cut, options.align_boundary);
  out.timings.cut = since(t_start);
  out.num_integer_variables = layout.num_integer;
  out.aligned_boundary_edges = layout.boundary_edges;
  out.boundary_misalignment_max_deg = layout.boundary_misalignment_max * 180.0 / kPi;
  out.boundary_misalignment_mean_deg = layout.boundary_misalignment_mean * 180.0 / kPi;
  out.cancelled_singularity_pairs = cut.cancelled_pairs;
  out.num_continuous_variables = layout.num_continuous;
  progress(0.1);

  // Round 0 factors the continuous part and rounds the integers. Stiffening rounds raise the
  // weights where the distortion is high (most on flipped faces and their neighbours) and
  // re-solve the continuous unknowns after a numeric refactorisation; while faces stay
  // flipped, every second round also rounds the integers again (the repair path).
  VecXd weights = VecXd::Ones(nf);
  std::vector<int> vf_start(mesh.num_vertices() + 1, 0), vf(3 * nf);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++vf_start[mesh.F(f, k) + 1];
  for (int v = 0; v < mesh.num_vertices(); ++v) vf_start[v + 1] += vf_start[v];
  {
    std::vector<int> fill(vf_start.begin(), vf_start.end() - 1);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) vf[fill[mesh.F(f, k)]++] = f;
  }
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (cut.singular(v))
      for (int j = vf_start[v]; j < vf_start[v + 1]; ++j)
        weights(vf[j]) = options.singular_fan_weight;
  ContinuousPart cont;
  const MatXd P = integer_constraint_basis(layout.constraints, layout.num_integer);
  const std::vector<FixedCorner> fixed = fixed_corners(mesh, cut, layout);
  const std::vector<NearPair> near = near_fixed_pairs(mesh, cut, layout, fixed, 12);
  Solution sol;
  VecXd dist;
  std::vector<int> flipped;
  struct {
    Solution sol;
    std::vector<int> flipped;
    VecXd dist;
    MatXd uv;
  } best;
  for (int round = 0;; ++round) {
    const auto t0 = Clock::now();
    const SeamlessSystem sys = assemble_seamless_system(mesh, cut, layout, h, weights);
    factor_continuous(layout, sys, cont, round == 0);
    out.timings.factor += since(t0);
    const auto t1 = Clock::now();
    if (round == 0 || (!flipped.empty() && round % 2 == 0))
      sol.xi = round_integers(layout, reduced_system(layout, sys, P, cont), P, near,
                              &out.separated_pairs);
    sol.xc = solve_continuous(layout, sys, cont, sol.xi);
    out.timings.rounding += since(t1);
    out.corner_uv = corner_uvs(mesh, cut, layout, sol);
    if (out.corner_uv.cwiseAbs().maxCoeff() >= kMaxCells)
      throw InvalidInput("integer_grid_map: the map spans more than 2^30 cells; h = " +
                         std::to_string(h) + " is too small");
    flipped = invalid_faces(mesh, cut, out.corner_uv, vf_start, vf);
    // A local repair: a map folded on more than 2% of its faces is left to stiffening.
    if (!flipped.empty() && options.untangle &&
        flipped.size() <= std::max<size_t>(256, static_cast<size_t>(nf) / 50)) {
      // The repair path: a fold-free relaxation of the continuous unknowns around the
      // flips with the integers fixed (uv_untangle.h).
      const auto t2 = Clock::now();
      const UntangleResult u =
          untangle_uv_map(mesh, cut, layout, h, weights, sol.xi, sol.xc, flipped);
      for (int i = 0; i < sol.xc.size(); ++i)
        sol.xc(i) = std::round(sol.xc(i) / kQuantum) * kQuantum;
      out.corner_uv = corner_uvs(mesh, cut, layout, sol);
      flipped = invalid_faces(mesh, cut, out.corner_uv, vf_start, vf);
      out.untangled_vertices += u.region_vertices;
      out.timings.untangle += since(t2);
    }
    dist = distortion(mesh, cut, out.corner_uv, h);
    out.stiffening_rounds = round;
    // Stiffening and re-rounding can also make things worse (measured on the Armadillo):
    // the map with the fewest flips is the one kept.
    if (round == 0 || flipped.size() < best.flipped.size()) {
      best.sol = sol;
      best.flipped = flipped;
      best.dist = dist;
      best.uv = out.corner_uv;
    }
    if (flipped.empty() || round >= options.stiffening_rounds) break;
    for (int f = 0; f < nf; ++f)
      if (dist(f) > options.stiffening_threshold) weights(f) += std::min(dist(f), 10.0);
    // Flipped faces and every face sharing a vertex with one: a flip is usually the face of a
    // fan whose neighbours pull it over, so the whole fan is stiffened.
    std::vector<char> mark(nf, 0);
    for (int f : flipped)
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.F(f, k);
        for (int j = vf_start[v]; j < vf_start[v + 1]; ++j) mark[vf[j]] = 1;
      }
    for (int f = 0; f < nf; ++f)
      if (mark[f]) weights(f) *= 4.0;
  }

  sol = std::move(best.sol);
  flipped = std::move(best.flipped);
  dist = std::move(best.dist);
  out.corner_uv = std::move(best.uv);
  out.cut_edge = cut.cut_edge;
  out.vertex_index = cut.index;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (cut.singular(v)) out.singular_vertices.push_back(v);
  fill_transitions(mesh, cut, layout, sol, out);
  double e = 0.0;
  for (int f = 0; f < nf; ++f) e += mesh.area(f) * dist(f) * dist(f);
  out.energy = e / mesh.total_area();
  out.max_distortion = dist.maxCoeff();
  // A fan that still winds the wrong way after the repair is returned as it is (the
  // extraction gives a polygon there, counted in its stats); only flipped or degenerate
  // triangles fail the map.
  flipped.erase(std::remove_if(flipped.begin(), flipped.end(),
                               [&](int f) { return signed_uv_area(out.corner_uv, f) > 0.0; }),
                flipped.end());
  out.flipped_faces = flipped;
  out.status = flipped.empty() ? "ok" : "flipped";
  out.timings.total = since(t_start);
  if (!flipped.empty() && !options.allow_flips)
    throw SolverError("integer_grid_map: " + std::to_string(flipped.size()) +
                      " UV triangles remain flipped after " +
                      std::to_string(out.stiffening_rounds) + " stiffening rounds: faces " +
                      face_list(flipped));
  return out;
}

}  // namespace framefield
