#include "framefield/render/hatch_uv.h"

#include <cmath>
#include <queue>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"

namespace framefield {
namespace {

// Quarter turn k of a frame: F R(k pi / 2), exact for the four cases.
Mat2 quarter_turn(const Mat2& F, int k) {
  Mat2 G;
  switch (((k % 4) + 4) % 4) {
    case 0:
      G = F;
      break;
    case 1:
      G << F.col(1), -F.col(0);
      break;
    case 2:
      G = -F;
      break;
    default:
      G << -F.col(1), F.col(0);
      break;
  }
  return G;
}

// Local corner positions of face f relative to corner 0, in its basis (2 x 3).
Eigen::Matrix<double, 2, 3> local_corners(const TriMesh& mesh, int f) {
  Eigen::Matrix<double, 2, 3> Q;
  Q.col(0).setZero();
  Q.rightCols<2>() = mesh.local_edges(f);
  return Q;
}

int corner_of(const TriMesh& mesh, int f, int v) {
  for (int i = 0; i < 3; ++i)
    if (mesh.F(f, i) == v) return i;
  return -1;
}

Vec2 corner_uv(const MatXd& UV, int f, int i) {
  return Vec2(UV(f, 2 * i), UV(f, 2 * i + 1));
}

// Texture-space direction of edge e as seen from face f (unit length; zero if degenerate).
Vec2 edge_direction(const TriMesh& mesh, const MatXd& UV, int f, int e) {
  const int ia = corner_of(mesh, f, mesh.EV(e, 0)), ib = corner_of(mesh, f, mesh.EV(e, 1));
  const Vec2 d = corner_uv(UV, f, ib) - corner_uv(UV, f, ia);
  const double n = d.norm();
  return n > 0.0 ? Vec2(d / n) : Vec2(Vec2::Zero());
}

// The frame of the face across edge e from face `from`, expressed in the basis of `from`.
Mat2 transported(const TriMesh& mesh, const Mat2& frame, int e, int from) {
  const double a = mesh.EF(e, 0) == from ? mesh.transport(e) : -mesh.transport(e);
  return rotation(a) * frame;
}

// The quarter turn k of `frame` (already in the reference face's basis) closest to
// `reference`, and its squared Frobenius distance relative to the two sizes.
std::pair<int, double> best_turn(const Mat2& reference, const Mat2& frame) {
  int best = 0;
  double best_err = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double err = (reference - quarter_turn(frame, k)).squaredNorm();
    if (k == 0 || err < best_err) {
      best = k;
      best_err = err;
    }
  }
  return {best, best_err / (reference.squaredNorm() + frame.squaredNorm())};
}

// One combing of the 4-RoSy frame field for both layers: the quarter turn of every
// face, chosen over a spanning tree grown smoothest edge first (Prim's order), so
// that the edges where the combed frames jump by a quarter turn gather where the
// field turns most (around its singularities). `tree` receives 1 on the tree's
// edges (#E).
VecXi comb_frames(const TriMesh& mesh, const std::vector<Mat2>& frames, std::vector<char>& tree) {
  const int nf = mesh.num_faces();
  VecXi turns = VecXi::Zero(nf);
  std::vector<Mat2> combed(nf);
  std::vector<char> done(nf, 0);
  tree.assign(mesh.num_edges(), 0);
  using Item = std::tuple<double, int, int, int>;  // -mismatch, -edge, parent, turn of the child
  std::priority_queue<Item> heap;
  auto push_edges = [&](int f) {
    for (int i = 0; i < 3; ++i) {
      const int g = mesh.TT(f, i);
      if (g < 0 || done[g]) continue;
      const int e = mesh.FE(f, i);
      const auto [k, mismatch] = best_turn(combed[f], transported(mesh, frames[g], e, f));
      heap.emplace(-mismatch, -e, f, k);
    }
  };
  for (int root = 0; root < nf; ++root) {
    if (done[root]) continue;
    combed[root] = frames[root];
    done[root] = 1;
    push_edges(root);
    while (!heap.empty()) {
      const auto [neg_mismatch, neg_e, p, k] = heap.top();
      heap.pop();
      (void)neg_mismatch;
      const int e = -neg_e;
      const int c = mesh.EF(e, 0) == p ? mesh.EF(e, 1) : mesh.EF(e, 0);
      if (done[c]) continue;
      turns(c) = k;
      combed[c] = quarter_turn(frames[c], k);
      done[c] = 1;
      tree[e] = 1;
      push_edges(c);
    }
  }
  return turns;
}

// One layer on the combed frames: the translations are joined over a spanning tree
// of the edges across which the combed frames match (they include the combing's
// tree, so every face is reached), grown across the layer's lines first.
HatchLayerUV build_layer(const TriMesh& mesh, const std::vector<Mat2>& combed,
                         const std::vector<char>& matched, const VecXi& turns, int layer) {
  const int nf = mesh.num_faces();
  HatchLayerUV out;
  out.UV.setZero(nf, 6);
  out.turns = turns;
  out.seam.setZero(mesh.num_edges());
  out.tree.setZero(mesh.num_edges());
  std::vector<char> done(nf, 0);
  // Layer 0 draws iso-lines of u(1): an edge crosses them best when its texture
  // direction has a large u(1) component. Layer 1 likewise with u(0).
  const int across = layer == 0 ? 1 : 0;

  using Item = std::tuple<double, int, int>;  // priority, -edge (ties: low edge first), parent
  std::priority_queue<Item> heap;
  auto push_edges = [&](int f) {
    for (int i = 0; i < 3; ++i) {
      const int g = mesh.TT(f, i);
      const int e = mesh.FE(f, i);
      if (g < 0 || done[g] || !matched[e]) continue;
      const double priority = std::abs(edge_direction(mesh, out.UV, f, e)(across));
      heap.emplace(priority, -e, f);
    }
  };
  auto place = [&](int f, const Vec2& t) {
    const Eigen::Matrix<double, 2, 3> U = combed[f].inverse() * local_corners(mesh, f);
    for (int i = 0; i < 3; ++i) {
      out.UV(f, 2 * i) = U(0, i) + t(0);
      out.UV(f, 2 * i + 1) = U(1, i) + t(1);
    }
    done[f] = 1;
  };

  for (int root = 0; root < nf; ++root) {
    if (done[root]) continue;
    place(root, Vec2::Zero());
    push_edges(root);
    while (!heap.empty()) {
      const auto [priority, neg_e, p] = heap.top();
      heap.pop();
      (void)priority;
      const int e = -neg_e;
      const int c = mesh.EF(e, 0) == p ? mesh.EF(e, 1) : mesh.EF(e, 0);
      if (done[c]) continue;
      // Translation that makes the two shared vertices agree on average.
      const Eigen::Matrix<double, 2, 3> U = combed[c].inverse() * local_corners(mesh, c);
      Vec2 t = Vec2::Zero();
      for (int s = 0; s < 2; ++s) {
        const int v = mesh.EV(e, s);
        t += corner_uv(out.UV, p, corner_of(mesh, p, v)) - U.col(corner_of(mesh, c, v));
      }
      place(c, 0.5 * t);
      out.tree(e) = 1;
      push_edges(c);
    }
  }

  for (int e = 0; e < mesh.num_edges(); ++e) {
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    if (f1 < 0 || out.tree(e)) continue;
    double diff = 0.0, size = 1.0;
    for (int s = 0; s < 2; ++s) {
      const int v = mesh.EV(e, s);
      const Vec2 u0 = corner_uv(out.UV, f0, corner_of(mesh, f0, v));
      const Vec2 u1 = corner_uv(out.UV, f1, corner_of(mesh, f1, v));
      diff = std::max(diff, (u0 - u1).norm());
      size = std::max(size, u0.norm());
    }
    if (diff > 1e-9 * size) {
      out.seam(e) = 1;
      ++out.num_seams;
    }
  }
  return out;
}

}  // namespace

void check_hatch_field(const TriMesh& mesh, const FrameField& field, const char* who) {
  const int nf = mesh.num_faces();
  if (field.theta.size() != nf || field.W.rows() != nf || field.W.cols() != 3)
    throw InvalidInput(std::string(who) + ": field must have #F = " + std::to_string(nf) +
                       " faces (theta " + std::to_string(field.theta.size()) + ", W " +
                       std::to_string(field.W.rows()) + " x " + std::to_string(field.W.cols()) +
                       ")");
  for (int f = 0; f < nf; ++f) {
    if (!std::isfinite(field.theta(f)) || !field.W.row(f).allFinite())
      throw InvalidInput(std::string(who) + ": field: face " + std::to_string(f) +
                         " has a non-finite angle or tensor");
    if (!is_spd(field.tensor(f), 0.0))
      throw InvalidInput(std::string(who) + ": field: tensor of face " + std::to_string(f) +
                         " is not positive definite");
  }
}

HatchUV hatch_uv(const TriMesh& mesh, const FrameField& field, double scale) {
  check_hatch_field(mesh, field, "hatch_uv");
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw InvalidInput("hatch_uv: scale must be positive and finite, got " + std::to_string(scale));
  const int nf = mesh.num_faces();
  std::vector<Mat2> frames(nf);
  for (int f = 0; f < nf; ++f) frames[f] = scale * field.frame(f);
  std::vector<char> matched;  // the combing's tree, then every edge without a quarter turn
  const VecXi turns = comb_frames(mesh, frames, matched);
  std::vector<Mat2> combed(nf);
  for (int f = 0; f < nf; ++f) combed[f] = quarter_turn(frames[f], turns(f));
  for (int e = 0; e < mesh.num_edges(); ++e) {
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    if (f1 >= 0 && !matched[e])
      matched[e] = best_turn(combed[f0], transported(mesh, combed[f1], e, f0)).first == 0;
  }
  HatchUV uv;
  for (int l = 0; l < 2; ++l) uv.layer[l] = build_layer(mesh, combed, matched, turns, l);
  return uv;
}

}  // namespace framefield
