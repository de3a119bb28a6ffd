#include "framefield/surface/quad_metrics.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/surface/surface_distance.h"

namespace framefield {
namespace {

constexpr double kDegrees = 180.0 / 3.14159265358979323846;

std::vector<std::vector<int>> all_faces(const QuadMesh& q) {
  std::vector<std::vector<int>> faces;
  faces.reserve(q.num_faces());
  for (const auto& quad : q.quads) faces.emplace_back(quad.begin(), quad.end());
  for (const auto& p : q.polygons) faces.push_back(p);
  return faces;
}

Vec3 row(const MatXd& V, int i) { return V.row(i).transpose(); }

double angle_between(const Vec2& a, const Vec2& b) {  // of lines, degrees in [0, 90]
  const double c = std::abs(a.dot(b)) / (a.norm() * b.norm());
  return std::acos(std::min(1.0, c)) * kDegrees;
}

}  // namespace

MatXi triangulate_quads(const QuadMesh& q) {
  std::vector<std::array<int, 3>> tris;
  for (const auto& face : all_faces(q))
    for (size_t k = 1; k + 1 < face.size(); ++k) tris.push_back({face[0], face[k], face[k + 1]});
  MatXi T(static_cast<int>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) T(static_cast<int>(t), k) = tris[t][k];
  return T;
}

QuadMetrics measure_quad_mesh(const QuadMesh& q, const TriMesh& surface, const FrameField& field,
                              const QuadMetricOptions& options) {
  options.validate();
  if (field.size() != surface.num_faces() || field.W.rows() != surface.num_faces())
    throw InvalidInput("measure_quad_mesh: the field has " + std::to_string(field.size()) +
                       " frames for " + std::to_string(surface.num_faces()) + " faces");
  if (q.num_faces() == 0) throw InvalidInput("measure_quad_mesh: the quad mesh has no face");
  if (!q.V.allFinite()) throw InvalidInput("measure_quad_mesh: a quad vertex is not finite");
  const auto faces = all_faces(q);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int v : faces[f])
      if (v < 0 || v >= q.num_vertices())
        throw InvalidInput("measure_quad_mesh: face " + std::to_string(f) + " names vertex " +
                           std::to_string(v) + " of " + std::to_string(q.num_vertices()));
  QuadMetrics m;
  m.quads = static_cast<int>(q.quads.size());
  m.non_quads = static_cast<int>(q.polygons.size());
  m.irregular_vertices = count_irregular_vertices(q);

  const MatXi T = triangulate_quads(q);
  const SurfaceDistance d =
      surface_distance(q.V, T, surface.V, surface.F, options.hausdorff_samples);
  const double diag = surface.bbox_diagonal();
  m.hausdorff_max_percent = 100.0 * d.max() / diag;
  m.hausdorff_mean_percent = 100.0 * d.mean() / diag;

  double min_angle = 180.0;
  for (const auto& face : faces) {
    const size_t n = face.size();
    for (size_t k = 0; k < n; ++k) {
      const Vec3 p = row(q.V, face[k]);
      const Vec3 a = row(q.V, face[(k + n - 1) % n]) - p, b = row(q.V, face[(k + 1) % n]) - p;
      const double na = a.norm(), nb = b.norm();
      if (na == 0.0 || nb == 0.0) {
        min_angle = 0.0;
        continue;
      }
      min_angle = std::min(min_angle,
                           std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0)) * kDegrees);
    }
  }
  m.min_angle_deg = min_angle;

  // E_q: per quad M = F^-1 Q with its best labelling (max tr(M R^k), which does not depend
  // on s), then s by least squares of sum A ||s M - I||^2, then the area-weighted mean.
  const TriangleLocator on_surface(surface.V, surface.F);
  std::vector<Mat2> M;
  std::vector<double> A;
  for (const auto& quad : q.quads) {
    const Vec3 a = row(q.V, quad[0]), b = row(q.V, quad[1]), c = row(q.V, quad[2]),
               e = row(q.V, quad[3]);
    const double area = 0.5 * ((b - a).cross(c - a).norm() + (c - a).cross(e - a).norm());
    if (!(area > 0.0)) continue;
    const int f = on_surface.nearest((a + b + c + e) / 4.0).face;
    Mat2 Q;
    Q.col(0) = surface.to_local(f, 0.5 * (b + c) - 0.5 * (e + a));
    Q.col(1) = surface.to_local(f, 0.5 * (c + e) - 0.5 * (a + b));
    const Mat2 Fi = field.frame(f).inverse();
    Mat2 best = Fi * Q, R;
    R << 0.0, -1.0, 1.0, 0.0;
    Mat2 QR = Q;
    for (int k = 1; k < 4; ++k) {
      QR = QR * R;
      const Mat2 candidate = Fi * QR;
      if (candidate.trace() > best.trace()) best = candidate;
    }
    M.push_back(best);
    A.push_back(area);
  }
  double num = 0.0, den = 0.0, total = 0.0;
  for (size_t i = 0; i < M.size(); ++i) {
    num += A[i] * M[i].trace();
    den += A[i] * M[i].squaredNorm();
    total += A[i];
  }
  m.frame_fit_scale = den > 0.0 && num > 0.0 ? num / den : 1.0;
  double fit = 0.0;
  for (size_t i = 0; i < M.size(); ++i)
    fit += A[i] * (m.frame_fit_scale * M[i] - Mat2::Identity()).norm();
  m.frame_fit_error = total > 0.0 ? fit / total : 0.0;

  std::set<std::pair<int, int>> edges;
  for (const auto& face : faces)
    for (size_t k = 0; k < face.size(); ++k) {
      const int u = face[k], v = face[(k + 1) % face.size()];
      edges.insert({std::min(u, v), std::max(u, v)});
    }
  double angle_sum = 0.0;
  int counted = 0;
  for (const auto& [u, v] : edges) {
    const Vec3 a = row(q.V, u), b = row(q.V, v);
    const int f = on_surface.nearest(0.5 * (a + b)).face;
    const Vec2 e = surface.to_local(f, b - a);
    if (!(e.norm() > 0.0)) continue;
    const Mat2 frame = field.frame(f);
    angle_sum += std::min(angle_between(e, frame.col(0)), angle_between(e, frame.col(1)));
    ++counted;
  }
  m.edge_alignment_deg = counted ? angle_sum / counted : 0.0;
  return m;
}

}  // namespace framefield
