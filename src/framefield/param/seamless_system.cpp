#include "framefield/param/seamless_system.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"

namespace framefield {
namespace {

using Mat2i = Eigen::Matrix2i;

Mat2i quarter(int k) { return quarter_turn(k); }

using Expr = std::vector<CopyTerm>;

void add_term(Expr& e, int block, const Mat2i& M) {
  for (auto& t : e)
    if (t.block == block) {
      t.M += M;
      return;
    }
  e.push_back({block, M});
}

void drop_zeros(Expr& e) {
  Expr kept;
  for (const auto& t : e)
    if (!t.M.isZero()) kept.push_back(t);
  e.swap(kept);
}

// A M e + B on block b.
Expr transformed(const Expr& e, const Mat2i& A, int b, const Mat2i& B) {
  Expr out;
  for (const auto& t : e) add_term(out, t.block, A * t.M);
  add_term(out, b, B);
  drop_zeros(out);
  return out;
}

// A seam pairing at a vertex: uv(copy_b) = R^k uv(copy_a) + L tau_branch.
struct Pairing {
  int copy_a, copy_b, k, branch;
  Mat2i L;
};

int copy_at(const TriMesh& mesh, const CombedCut& cut, int f, int v) {
  for (int k = 0; k < 3; ++k)
    if (mesh.F(f, k) == v) return cut.corner_copy(3 * f + k);
  return -1;
}

// One boundary edge's condition: coordinate `axis` of uv(a) - uv(b) = 0 in the chart of
// its face, as integer coefficients per block (row `axis` of each term's matrix).
struct BoundaryCondition {
  std::vector<std::pair<int, Eigen::Vector2i>> terms;
  double misalignment = 0.0;  ///< angle between the edge and its axis, radians
};

// The coordinate across each boundary edge: the one whose iso-line runs along the edge in
// the combed chart of its face (u constant if the edge is nearer the v axis, else v).
std::vector<BoundaryCondition> boundary_conditions(const TriMesh& mesh, const CombedCut& cut,
                                                   const std::vector<Expr>& copy_expr) {
  std::vector<BoundaryCondition> out;
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (!mesh.is_boundary_edge(e)) continue;
    const int f = mesh.EF(e, 0);
    const int i = mesh.edge_index_in_face(f, e);
    const Mat2 E = mesh.local_edges(f);
    const Vec2 p[3] = {Vec2::Zero(), E.col(0), E.col(1)};
    const Vec2 d = p[(i + 1) % 3] - p[i];
    const double phi = std::atan2(d.y(), d.x()) - cut.theta(f);
    // |cos| >= |sin|: the edge runs along u, so v is constant on it.
    const int axis = std::abs(std::cos(phi)) >= std::abs(std::sin(phi)) ? 1 : 0;
    const double off = std::abs(std::remainder(phi, 0.5 * kPi));
    Expr diff;
    for (const auto& t : copy_expr[cut.corner_copy(3 * f + i)]) add_term(diff, t.block, t.M);
    for (const auto& t : copy_expr[cut.corner_copy(3 * f + (i + 1) % 3)])
      add_term(diff, t.block, -t.M);
    BoundaryCondition c;
    c.misalignment = off;
    for (const auto& t : diff) {
      const Eigen::Vector2i row = t.M.row(axis).transpose();
      if (!row.isZero()) c.terms.push_back({t.block, row});
    }
    if (!c.terms.empty()) out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

Eigen::Matrix2i quarter_turn(int k) {
  Eigen::Matrix2i R;
  switch (((k % 4) + 4) % 4) {
    case 1: R << 0, -1, 1, 0; break;
    case 2: R << -1, 0, 0, -1; break;
    case 3: R << 0, 1, -1, 0; break;
    default: R << 1, 0, 0, 1;
  }
  return R;
}

SeamlessLayout build_seamless_layout(const TriMesh& mesh, const CombedCut& cut,
                                     bool align_boundary) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces(), ne = mesh.num_edges();
  const int ncopies = static_cast<int>(cut.copy_vertex.size());
  SeamlessLayout L;
  L.num_blocks = nv + cut.num_branches;

  // Seam pairings per vertex, from both endpoints of every cut edge.
  std::vector<std::vector<Pairing>> pairings(nv);
  for (int e = 0; e < ne; ++e) {
    if (!cut.cut_edge(e)) continue;
    const int k = cut.edge_rotation(e);
    const Mat2i Le = cut.edge_branch_reversed(e) ? Mat2i(-quarter(k)) : Mat2i::Identity();
    for (int s = 0; s < 2; ++s) {
      const int v = mesh.EV(e, s);
      pairings[v].push_back({copy_at(mesh, cut, mesh.EF(e, 0), v),
                             copy_at(mesh, cut, mesh.EF(e, 1), v), k, cut.edge_branch(e), Le});
    }
  }

  // Express every copy through its vertex's root copy (block terms only); the pairings off
  // the tree of each vertex close a loop and become constraints (`loops`, residual = 0).
  std::vector<std::vector<int>> vertex_copies(nv);
  for (int c = 0; c < ncopies; ++c) vertex_copies[cut.copy_vertex(c)].push_back(c);
  L.copy_expr.assign(ncopies, {});
  std::vector<char> assigned(ncopies, 0);
  std::vector<std::pair<int, Expr>> loops;  // (vertex, residual)
  for (int v = 0; v < nv; ++v) {
    if (vertex_copies[v].empty()) continue;
    const int root = vertex_copies[v].front();
    L.copy_expr[root] = {{v, Mat2i::Identity()}};
    assigned[root] = 1;
    std::vector<char> used(pairings[v].size(), 0);
    for (bool grew = true; grew;) {
      grew = false;
      for (size_t p = 0; p < pairings[v].size(); ++p) {
        const Pairing& q = pairings[v][p];
        if (used[p] || assigned[q.copy_a] == assigned[q.copy_b]) continue;
        const int nb = nv + q.branch;
        if (assigned[q.copy_a]) {  // uv_b = R^k uv_a + L tau
          L.copy_expr[q.copy_b] = transformed(L.copy_expr[q.copy_a], quarter(q.k), nb, q.L);
          assigned[q.copy_b] = 1;
        } else {  // uv_a = R^-k uv_b - R^-k L tau
          const Mat2i Ri = quarter(-q.k);
          L.copy_expr[q.copy_a] = transformed(L.copy_expr[q.copy_b], Ri, nb, -Ri * q.L);
          assigned[q.copy_a] = 1;
        }
        used[p] = 1;
        grew = true;
      }
    }
    for (int c : vertex_copies[v])
      if (!assigned[c])
        throw SolverError("build_seamless_layout: copy " + std::to_string(c) + " of vertex " +
                          std::to_string(v) + " is not reached by the seam (inconsistent cut)");
    for (size_t p = 0; p < pairings[v].size(); ++p) {
      if (used[p]) continue;
      const Pairing& q = pairings[v][p];
      // R^k uv_a + L tau - uv_b = 0.
      Expr r = transformed(L.copy_expr[q.copy_a], quarter(q.k), nv + q.branch, q.L);
      for (const auto& t : L.copy_expr[q.copy_b]) add_term(r, t.block, -t.M);
      drop_zeros(r);
      loops.push_back({v, std::move(r)});
    }
  }

  // Boundary alignment (docs/parametrization.md §5a): per boundary edge, the coordinate
  // across it is the same on both endpoints; the vertex unknowns it involves are integer.
  const std::vector<BoundaryCondition> boundary =
      align_boundary ? boundary_conditions(mesh, cut, L.copy_expr) : std::vector<BoundaryCondition>{};
  std::vector<char> integer_scalar(2 * L.num_blocks, 0);
  for (int v = 0; v < nv; ++v)
    if (cut.singular(v)) integer_scalar[2 * v] = integer_scalar[2 * v + 1] = 1;
  for (const BoundaryCondition& b : boundary)
    for (const auto& [block, coef] : b.terms)
      if (block < nv)
        for (int comp = 0; comp < 2; ++comp)
          if (coef(comp) != 0) integer_scalar[2 * block + comp] = 1;

  // Which vertex blocks are pinned: one per component where the energy does not fix the
  // translation (a singular vertex if there is one: it must be integer anyway, and shifting
  // the map by an integer vector keeps every translation integer; else a boundary corner,
  // both of whose coordinates are integer, for the same reason).
  std::vector<int> vertex_component(nv, -1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) vertex_component[mesh.F(f, k)] = cut.component(f);
  std::vector<int> first_singular(cut.num_components, -1), first_vertex(cut.num_components, -1);
  std::vector<int> first_corner(cut.num_components, -1);
  std::vector<char> rotated(cut.num_components, 0);
  for (int v = nv - 1; v >= 0; --v) {
    const int c = vertex_component[v];
    if (c < 0) continue;
    first_vertex[c] = v;
    if (cut.singular(v)) first_singular[c] = v;
    if (!cut.singular(v) && integer_scalar[2 * v] && integer_scalar[2 * v + 1]) first_corner[c] = v;
  }
  for (int e = 0; e < ne; ++e)
    if (cut.cut_edge(e) && cut.edge_rotation(e) != 0) rotated[cut.component(mesh.EF(e, 0))] = 1;
  std::vector<char> pinned(nv, 0);
  for (int v = 0; v < nv; ++v)
    if (vertex_component[v] < 0) pinned[v] = 1;  // unreferenced vertex: no unknown
  for (int c = 0; c < cut.num_components; ++c) {
    if (first_singular[c] >= 0)
      pinned[first_singular[c]] = 1;
    else if (first_corner[c] >= 0)
      pinned[first_corner[c]] = 1;
    else if (!rotated[c])
      pinned[first_vertex[c]] = 1;
  }
  L.continuous_index = VecXi::Constant(2 * L.num_blocks, -1);
  L.integer_index = VecXi::Constant(2 * L.num_blocks, -1);
  for (int v = 0; v < nv; ++v) {
    if (pinned[v]) continue;
    for (int a = 0; a < 2; ++a) {
      if (integer_scalar[2 * v + a])
        L.integer_index(2 * v + a) = L.num_integer++;
      else
        L.continuous_index(2 * v + a) = L.num_continuous++;
    }
  }
  for (int b = 0; b < cut.num_branches; ++b)
    for (int a = 0; a < 2; ++a) L.integer_index(2 * (nv + b) + a) = L.num_integer++;

  // The constraints on the integer unknowns: seam loops (two rows each), boundary rows.
  std::vector<std::vector<double>> rows;
  auto push_row = [&](std::vector<double>&& row) {
    for (double x : row)
      if (x != 0.0) {
        rows.push_back(std::move(row));
        return;
      }
  };
  for (const auto& [v, r] : loops) {
    std::vector<double> row[2] = {std::vector<double>(L.num_integer, 0.0),
                                  std::vector<double>(L.num_integer, 0.0)};
    for (const auto& t : r) {
      if (t.block == v && !pinned[v] && !cut.singular(v))
        throw SolverError("build_seamless_layout: the seam does not close around regular "
                          "vertex " + std::to_string(v) + " (inconsistent period jumps)");
      for (int comp = 0; comp < 2; ++comp) {
        const int col = L.integer_index(2 * t.block + comp);
        if (col < 0) continue;  // pinned
        for (int a = 0; a < 2; ++a) row[a][col] += t.M(a, comp);
      }
    }
    for (int a = 0; a < 2; ++a) push_row(std::move(row[a]));
  }
  for (const BoundaryCondition& b : boundary) {
    std::vector<double> row(L.num_integer, 0.0);
    for (const auto& [block, coef] : b.terms)
      for (int comp = 0; comp < 2; ++comp) {
        const int col = L.integer_index(2 * block + comp);
        if (col >= 0) row[col] += coef(comp);
      }
    push_row(std::move(row));
  }
  L.boundary_edges = static_cast<int>(boundary.size());
  for (const BoundaryCondition& b : boundary) {
    L.boundary_misalignment_max = std::max(L.boundary_misalignment_max, b.misalignment);
    L.boundary_misalignment_mean += b.misalignment / static_cast<double>(boundary.size());
  }
  L.constraints = MatXd::Zero(static_cast<int>(rows.size()), L.num_integer);
  for (size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < L.num_integer; ++j) L.constraints(static_cast<int>(i), j) = rows[i][j];
  return L;
}

SeamlessSystem assemble_seamless_system(const TriMesh& mesh, const CombedCut& cut,
                                        const SeamlessLayout& layout, double h,
                                        const VecXd& weights) {
  const int nf = mesh.num_faces();
  std::vector<Triplet> tc, ti;
  tc.reserve(static_cast<size_t>(nf) * 24);
  SeamlessSystem S;
  S.b.resize(4 * nf);
  for (int f = 0; f < nf; ++f) {
    const double sw = std::sqrt(mesh.area(f) * weights(f));
    const Mat2 Einv = mesh.local_edges(f).inverse();
    const double g[3][2] = {{-(Einv(0, 0) + Einv(1, 0)), -(Einv(0, 1) + Einv(1, 1))},
                            {Einv(0, 0), Einv(0, 1)},
                            {Einv(1, 0), Einv(1, 1)}};
    const double c = std::cos(cut.theta(f)), s = std::sin(cut.theta(f));
    const double target[2][2] = {{c, s}, {-s, c}};  // rows: d^T and (N x d)^T
    for (int a = 0; a < 2; ++a)
      for (int j = 0; j < 2; ++j) {
        const int row = 4 * f + 2 * a + j;
        S.b(row) = sw * target[a][j];
        for (int k = 0; k < 3; ++k) {
          const double coef = sw * h * g[k][j];
          for (const auto& t : layout.copy_expr[cut.corner_copy(3 * f + k)])
            for (int comp = 0; comp < 2; ++comp) {
              if (t.M(a, comp) == 0) continue;
              const double val = coef * t.M(a, comp);
              const int x = 2 * t.block + comp;
              if (layout.continuous_index(x) >= 0)
                tc.emplace_back(row, layout.continuous_index(x), val);
              else if (layout.integer_index(x) >= 0)
                ti.emplace_back(row, layout.integer_index(x), val);
            }
        }
      }
  }
  S.Ac.resize(4 * nf, layout.num_continuous);
  S.Ac.setFromTriplets(tc.begin(), tc.end());
  S.Ai.resize(4 * nf, layout.num_integer);
  S.Ai.setFromTriplets(ti.begin(), ti.end());
  return S;
}

}  // namespace framefield
