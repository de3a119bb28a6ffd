// The local fold repair of surface deformations (docs/deformation.md, "Local fold
// repair"): the vertices near the folds are solved again fold-free on a sub-mesh, first
// with their surroundings pulled towards the folded result by soft pins from a
// similarity of the rest shape (which folds nothing), then with the surroundings held
// exactly there.

#include "framefield/deform/fold_repair.h"

#include <algorithm>
#include <deque>
#include <limits>

#include <Eigen/Geometry>

#include "framefield/core/error.h"
#include "framefield/core/topology.h"
#include "framefield/deform/detail/deform_checks.h"
#include "framefield/deform/detail/rotation_fit.h"

namespace framefield {
namespace {

using detail::vertex_of;

/// The region of one attempt, as a sub-mesh of the rest mesh.
struct Region {
  TriMesh mesh;
  std::vector<int> vertex;  ///< sub-mesh vertex -> mesh vertex
  std::vector<int> face;    ///< sub-mesh face -> mesh face
  std::vector<char> free;   ///< per sub-mesh vertex: solved again
  int free_count = 0;
  int region_faces = 0;  ///< faces with a free vertex
};

/// Ring distance (through faces) of every vertex from `seeds`, up to `max_rings`
/// (further vertices: max_rings + 1).
std::vector<int> ring_distance(const std::vector<std::vector<int>>& adjacency,
                               const std::vector<int>& seeds, int max_rings) {
  std::vector<int> d(adjacency.size(), max_rings + 1);
  std::deque<int> queue;
  for (int v : seeds)
    if (d[v] != 0) {
      d[v] = 0;
      queue.push_back(v);
    }
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    if (d[v] >= max_rings) continue;
    for (int u : adjacency[v])
      if (d[u] > d[v] + 1) {
        d[u] = d[v] + 1;
        queue.push_back(u);
      }
  }
  return d;
}

/// Free vertices within `rings` of the seeds; the sub-mesh holds every face with a
/// vertex within rings + 2, so that each term of the energy that a free vertex moves
/// (its faces' data and barrier, the regulariser at its neighbours, the hinges and the
/// orientation planes of the faces whose edge neighbourhood holds it) is computed on
/// the sub-mesh as on the mesh.
Region make_region(const TriMesh& mesh, const std::vector<std::vector<int>>& adjacency,
                   const std::vector<int>& seeds, int rings) {
  const std::vector<int> d = ring_distance(adjacency, seeds, rings + 2);
  const int nf = mesh.num_faces();
  std::vector<char> in(nf, 0);
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) in[f] |= d[mesh.F(f, i)] <= rings + 2;
  // Where the region's faces about a vertex form more than one fan (more than two of
  // its edges on the region's border), it takes all of the vertex's faces, so that the
  // sub-mesh is manifold; the added faces have no free vertex.
  std::vector<std::vector<int>> faces_of(mesh.num_vertices());
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) faces_of[mesh.F(f, i)].push_back(f);
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> border(mesh.num_vertices(), 0);
    for (int e = 0; e < mesh.num_edges(); ++e) {
      const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
      if ((f0 >= 0 && in[f0]) + (f1 >= 0 && in[f1]) != 1) continue;
      ++border[mesh.EV(e, 0)];
      ++border[mesh.EV(e, 1)];
    }
    for (int v = 0; v < mesh.num_vertices(); ++v)
      if (border[v] > 2)
        for (int f : faces_of[v])
          if (!in[f]) in[f] = changed = true;
  }
  Region r;
  std::vector<int> local(mesh.num_vertices(), -1);
  std::vector<int> F;
  for (int f = 0; f < nf; ++f) {
    if (!in[f]) continue;
    int nearest = rings + 3;
    for (int i = 0; i < 3; ++i) nearest = std::min(nearest, d[mesh.F(f, i)]);
    if (nearest <= rings) ++r.region_faces;
    r.face.push_back(f);
    for (int i = 0; i < 3; ++i) {
      const int v = mesh.F(f, i);
      if (local[v] < 0) {
        local[v] = static_cast<int>(r.vertex.size());
        r.vertex.push_back(v);
        r.free.push_back(d[v] <= rings ? 1 : 0);
        r.free_count += d[v] <= rings;
      }
      F.push_back(local[v]);
    }
  }
  MatXd V(r.vertex.size(), 3);
  for (size_t i = 0; i < r.vertex.size(); ++i) V.row(i) = mesh.V.row(r.vertex[i]);
  const MatXi Fm = Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      F.data(), static_cast<Eigen::Index>(r.face.size()), 3);
  r.mesh = make_tri_mesh(V, Fm, "fold repair region");
  return r;
}

/// The rest shape of each component of the region moved by its best similarity
/// (Umeyama) onto the target positions: it flips no face and bends no edge.
MatXd similar_start(const Region& r, const MatXd& target) {
  const std::vector<int> comp = vertex_components(r.mesh);
  const int n = static_cast<int>(r.vertex.size());
  const int nc = comp.empty() ? 0 : *std::max_element(comp.begin(), comp.end()) + 1;
  MatXd S = r.mesh.V;
  for (int c = 0; c < nc; ++c) {
    std::vector<int> ids;
    for (int i = 0; i < n; ++i)
      if (comp[i] == c) ids.push_back(i);
    Eigen::Matrix3Xd src(3, ids.size()), dst(3, ids.size());
    for (size_t k = 0; k < ids.size(); ++k) {
      src.col(k) = r.mesh.V.row(ids[k]).transpose();
      dst.col(k) = vertex_of(target, r.vertex[ids[k]]);
    }
    const Eigen::Matrix4d T = Eigen::umeyama(src, dst, true);
    if (!T.allFinite()) continue;
    for (size_t k = 0; k < ids.size(); ++k)
      S.row(ids[k]) =
          (T.topLeftCorner<3, 3>() * src.col(k) + T.topRightCorner<3, 1>()).transpose();
  }
  return S;
}

/// One attempt: the region solved fold-free with its fixed vertices where P has them;
/// Q = P with the free vertices replaced. Returns false if a stage cannot start or Q
/// still folds.
bool repair_region(const TriMesh& mesh, const FrameField& field,
                   const std::vector<int>& weighted_faces, const DeformOptions& options,
                   const Region& r, bool untangle, const MatXd& P, MatXd& Q,
                   int& iterations) {
  FrameField sub_field;
  sub_field.theta.resize(r.face.size());
  sub_field.W.resize(r.face.size(), 3);
  std::vector<char> weighted(mesh.num_faces(), 0);
  for (int f : weighted_faces) weighted[f] = 1;
  std::vector<int> sub_weighted;
  for (size_t i = 0; i < r.face.size(); ++i) {
    sub_field.theta(i) = field.theta(r.face[i]);
    sub_field.W.row(i) = field.W.row(r.face[i]);
    if (weighted[r.face[i]]) sub_weighted.push_back(static_cast<int>(i));
  }
  std::vector<Pin> pins;
  for (size_t i = 0; i < r.vertex.size(); ++i)
    if (!r.free[i]) pins.push_back({static_cast<int>(i), vertex_of(P, r.vertex[i])});
  // The sub-mesh's energy is the mesh's times A_sub / A (the data term is a mean over
  // the area, the regulariser a mean over the vertices): the same minimiser with
  // lambda scaled by (A n_sub) / (n A_sub).
  int n_used = 0;
  {
    std::vector<char> used(mesh.num_vertices(), 0);
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int i = 0; i < 3; ++i) used[mesh.F(f, i)] = 1;
    n_used = static_cast<int>(std::count(used.begin(), used.end(), 1));
  }
  DeformOptions o = options;
  o.prevent_flips = true;
  o.progress = nullptr;
  o.perturbation = 0.0;
  o.lambda = options.lambda * mesh.total_area() * static_cast<double>(r.vertex.size()) /
             (static_cast<double>(n_used) * r.mesh.total_area());
  MatXd S(r.vertex.size(), 3);
  for (size_t i = 0; i < r.vertex.size(); ++i) S.row(i) = vertex_of(P, r.vertex[i]).transpose();
  try {
    if (untangle) {
      DeformOptions soft = o;
      soft.soft_pins = true;
      soft.pin_weight = 1e4;
      FrameDeformer pull(r.mesh, sub_field, sub_weighted, pins, soft);
      const DeformResult a = pull.solve(similar_start(r, P));
      iterations += a.iterations;
      S = a.V;
      for (const Pin& p : pins) S.row(p.vertex) = p.position.transpose();
    }
    FrameDeformer hold(r.mesh, sub_field, sub_weighted, pins, o);
    const DeformResult b = hold.solve(S);
    iterations += b.iterations;
    S = b.V;
  } catch (const SolverError&) {
    return false;  // the snapped start folds, or a stage failed
  }
  Q = P;
  for (size_t i = 0; i < r.vertex.size(); ++i)
    if (r.free[i]) Q.row(r.vertex[i]) = S.row(i);
  return count_flipped_triangles(mesh, Q) == 0 && count_folded_edges(mesh, Q) == 0;
}

}  // namespace

std::vector<int> folded_faces(const TriMesh& mesh, const MatXd& V) {
  detail::check_positions(mesh, V, "folded_faces", "V");
  const int nf = mesh.num_faces();
  std::vector<Vec3> n(nf);
  for (int f = 0; f < nf; ++f) {
    const Vec3 p0 = vertex_of(V, mesh.F(f, 0));
    n[f] = (vertex_of(V, mesh.F(f, 1)) - p0).cross(vertex_of(V, mesh.F(f, 2)) - p0);
  }
  std::vector<char> bad(nf, 0);
  for (int f = 0; f < nf; ++f) {
    if (!(n[f].dot(detail::carried_rest_normal(mesh, V, f)) > 0.0)) bad[f] = 1;
    for (int i = 0; i < 3; ++i) {
      const int g = mesh.TT(f, i);
      if (g <= f) continue;
      if (mesh.N.row(f).dot(mesh.N.row(g)) > 0.0 && !(n[f].dot(n[g]) > 0.0)) bad[f] = bad[g] = 1;
    }
  }
  std::vector<int> out;
  for (int f = 0; f < nf; ++f)
    if (bad[f]) out.push_back(f);
  return out;
}

DeformResult repair_folds_locally(const TriMesh& mesh, const FrameField& field,
                                  const std::vector<int>& weighted_faces,
                                  const DeformOptions& options, const DeformResult& folded,
                                  LocalRepairReport* report) {
  LocalRepairReport local;
  LocalRepairReport& rep = report ? *report : local;
  rep = LocalRepairReport{};
  detail::check_mesh(mesh, "repair_folds_locally");
  detail::check_positions(mesh, folded.V, "repair_folds_locally", "folded.V");
  detail::check_field(mesh, field, "repair_folds_locally");
  options.validate();
  for (size_t i = 0; i < weighted_faces.size(); ++i)
    if (weighted_faces[i] < 0 || weighted_faces[i] >= mesh.num_faces())
      throw InvalidInput("repair_folds_locally: weighted_faces[" + detail::str(i) + "] = " +
                         detail::str(weighted_faces[i]) + " is out of range");
  const std::vector<int> bad = is_planar(mesh) ? std::vector<int>{} : folded_faces(mesh, folded.V);
  if (bad.empty()) {
    rep.repaired = folded.flipped_triangles == 0 && folded.folded_edges == 0;
    return folded;
  }
  std::vector<std::vector<int>> adjacency(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (i != j) adjacency[mesh.F(f, i)].push_back(mesh.F(f, j));
  for (auto& a : adjacency) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  std::vector<int> seeds;
  for (int f : bad)
    for (int i = 0; i < 3; ++i) seeds.push_back(mesh.F(f, i));
  MatXd P(mesh.num_vertices(), 3);
  for (int v = 0; v < mesh.num_vertices(); ++v) P.row(v) = vertex_of(folded.V, v).transpose();
  // Untangle: the smallest region (2, 4, 8, ... rings) whose fold-free solve from a
  // similarity of its rest shape folds nothing. Then, until E_d is no worse than that of
  // `folded` (a region just wide enough to untangle a fold leaves its faces strained),
  // regions twice as wide, each solved both from the best result so far (which is
  // fold-free, so no untangling is needed) and untangled afresh (which may find a
  // better arrangement about the fold than the one the barriers hold the first in);
  // the best result is kept, and the growth stops when a wider region gains nothing or
  // reaches a quarter of the faces.
  const double folded_error = deformation_error(mesh, P, field);
  double best_error = std::numeric_limits<double>::infinity();
  for (int rings = 2; rings <= 64 && best_error > folded_error; rings *= 2) {
    Region r;
    try {
      r = make_region(mesh, adjacency, seeds, rings);
    } catch (const InvalidInput&) {
      continue;  // a sub-mesh make_tri_mesh refuses: grow
    }
    if (4 * r.region_faces > mesh.num_faces()) break;  // the whole mesh is cheaper
    ++rep.attempts;
    bool gained = false;
    MatXd best;
    for (const bool untangle : {false, true}) {
      if (!untangle && !rep.repaired) continue;
      MatXd Q;
      if (!repair_region(mesh, field, weighted_faces, options, r, untangle, P, Q,
                         rep.iterations))
        continue;
      const double e = deformation_error(mesh, Q, field);
      if (!(e < best_error)) continue;
      best_error = e;
      best.swap(Q);
      gained = true;
      rep.rings = rings;
      rep.region_faces = r.region_faces;
      rep.free_vertices = r.free_count;
    }
    if (gained) {
      P.swap(best);
      rep.repaired = true;
    } else if (rep.repaired) {
      break;  // a wider region gains nothing more
    }
  }
  if (!rep.repaired) return folded;
  DeformResult out = folded;  // its status and initial energy
  out.energy.clear();
  out.accelerated_steps = out.refactorisations = 0;
  out.iterations = rep.iterations;
  out.E_d = deformation_error(mesh, P, field);
  out.flipped_triangles = count_flipped_triangles(mesh, P);
  out.folded_edges = count_folded_edges(mesh, P);
  out.V.swap(P);
  return out;
}

}  // namespace framefield
