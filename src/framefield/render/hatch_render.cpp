#include "framefield/render/hatch_render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/triangle_raster.h"
#include "framefield/render/hatch_shading.h"
#include "framefield/render/hatch_uv.h"

namespace framefield {
namespace {

constexpr const char* kWho = "render_hatched_mesh";
constexpr int kBandRows = 32;  // picture rows rasterised together (bounds the sample buffers)

void check_mesh(const TriMesh& mesh, const char* who) {
  const int nf = mesh.num_faces();
  if (nf == 0) throw InvalidInput(std::string(who) + ": mesh has no faces");
  if (mesh.V.cols() != 3)
    throw InvalidInput(std::string(who) + ": mesh.V must be #V x 3, got " +
                       std::to_string(mesh.V.rows()) + " x " + std::to_string(mesh.V.cols()));
  if (mesh.F.cols() != 3 || mesh.N.rows() != nf || mesh.N.cols() != 3 || mesh.B1.rows() != nf ||
      mesh.B2.rows() != nf || mesh.area.size() != nf || mesh.FE.rows() != nf ||
      mesh.TT.rows() != nf)
    throw InvalidInput(std::string(who) + ": mesh arrays do not match #F = " + std::to_string(nf) +
                       " (normals, bases, areas or adjacency are stale; call update_geometry)");
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!mesh.V.row(v).allFinite())
      throw InvalidInput(std::string(who) + ": mesh: vertex " + std::to_string(v) +
                         " is not finite");
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i)
      if (mesh.F(f, i) < 0 || mesh.F(f, i) >= mesh.num_vertices())
        throw InvalidInput(std::string(who) + ": mesh: face " + std::to_string(f) +
                           " has a vertex id out of range");
}

// Centre of the bounding box and radius of the bounding sphere around it.
void bounding_sphere(const TriMesh& mesh, Vec3& centre, double& radius) {
  const Vec3 lo = mesh.V.colwise().minCoeff().transpose();
  const Vec3 hi = mesh.V.colwise().maxCoeff().transpose();
  centre = 0.5 * (lo + hi);
  radius = 0.0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    radius = std::max(radius, (mesh.V.row(v).transpose() - centre).norm());
}

// Unit vertex normals: area-weighted face normals (the face normal of a corner if
// they cancel).
MatXd vertex_normals(const TriMesh& mesh) {
  MatXd N = MatXd::Zero(mesh.num_vertices(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) N.row(mesh.F(f, i)) += mesh.area(f) * mesh.N.row(f);
  for (int v = 0; v < N.rows(); ++v) {
    const double n = N.row(v).norm();
    if (n > 0.0) N.row(v) /= n;
  }
  return N;
}

// Per-face data of the shading pass.
struct FaceShading {
  Vec3 p0;                           // corner 0
  Vec3 n;                            // unit face normal
  Mat2 Einv;                         // inverse of the local edge matrix (face basis)
  Eigen::Matrix<double, 2, 3> M[2];  // d uv / d position of both layers (world, tangent part)
  Vec2 uv0[2];                       // uv of corner 0 of both layers
};

// Face ids of the samples of a band: `cols` x `rows` samples.
struct SampleBand {
  int cols = 0, rows = 0;
  std::vector<int> face;
  std::vector<float> inv_depth;
};

}  // namespace

HatchOptions default_surface_hatch_options() {
  HatchOptions o;
  o.spacing = 6.0;
  return o;
}

Vec2 RenderCamera::project(const Vec3& p, double* depth) const {
  const Vec3 q = p - eye;
  const double z = q.dot(forward);
  if (depth) *depth = z;
  return Vec2(0.5 * width + focal * q.dot(right) / z, 0.5 * width - focal * q.dot(up) / z);
}

RenderCamera make_render_camera(const TriMesh& mesh, const HatchRenderOptions& o) {
  const char* who = "make_render_camera";
  o.validate();
  if (mesh.num_vertices() == 0 || mesh.V.cols() != 3)
    throw InvalidInput(std::string(who) + ": mesh has no vertices or V is not #V x 3");
  if (!mesh.V.allFinite()) throw InvalidInput(std::string(who) + ": mesh has non-finite vertices");
  Vec3 centre;
  double radius;
  bounding_sphere(mesh, centre, radius);
  if (!(radius > 0.0)) radius = 1.0;  // a single point: any scale will do
  const double half_fov = 0.5 * o.fov_deg * kPi / 180.0;
  double distance = o.distance;
  if (distance == 0.0) {
    // The sphere's silhouette has angular radius asin(r / d); put it at the
    // picture's half-width minus the margin.
    const double target = std::atan((1.0 - 2.0 * o.margin) * std::tan(half_fov));
    distance = radius / std::sin(target);
  } else if (!(distance > radius)) {
    throw InvalidInput(std::string(who) +
                       ": options.distance must exceed the bounding-sphere radius " +
                       std::to_string(radius) + ", got " + std::to_string(distance));
  }
  const double yaw = o.yaw_deg * kPi / 180.0, pitch = o.pitch_deg * kPi / 180.0;
  const Vec3 towards_eye(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                         std::cos(pitch) * std::cos(yaw));
  RenderCamera c;
  c.eye = centre + distance * towards_eye;
  c.forward = -towards_eye;
  c.right = c.forward.cross(Vec3(0.0, 1.0, 0.0)).normalized();  // |pitch| < 90: non-zero
  c.up = c.right.cross(c.forward);
  c.width = o.width;
  c.focal = 0.5 * o.width / std::tan(half_fov);
  return c;
}

double hatch_unit_length(const TriMesh& mesh, const FrameField& field, double spacing) {
  check_mesh(mesh, "hatch_unit_length");
  check_hatch_field(mesh, field, "hatch_unit_length");
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw InvalidInput("hatch_unit_length: spacing must be positive and finite, got " +
                       std::to_string(spacing));
  double edges = 0.0;
  for (int e = 0; e < mesh.num_edges(); ++e)
    edges += (mesh.V.row(mesh.EV(e, 0)) - mesh.V.row(mesh.EV(e, 1))).norm();
  const double mean_edge = edges / std::max(1, mesh.num_edges());
  double size = 0.0, area = 0.0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    size += mesh.area(f) * std::sqrt(field.tensor(f).determinant());
    area += mesh.area(f);
  }
  if (!(mean_edge > 0.0) || !(size > 0.0) || !(area > 0.0))
    throw InvalidInput("hatch_unit_length: mesh has zero edge length or area");
  return spacing * mean_edge / (size / area);
}

Image render_hatched_mesh(const TriMesh& mesh, const FrameField& field,
                          const HatchRenderOptions& o) {
  o.validate();
  const Vec3 light_cam(o.light[0], o.light[1], o.light[2]);
  check_mesh(mesh, kWho);
  check_hatch_field(mesh, field, kWho);

  const RenderCamera cam = make_render_camera(mesh, o);
  const int W = o.width, n = o.supersampling, nf = mesh.num_faces();
  const Vec3 light =
      (light_cam(0) * cam.right + light_cam(1) * cam.up - light_cam(2) * cam.forward).normalized();

  // Projected vertices in picture pixels and their inverse depths.
  const int nv = mesh.num_vertices();
  std::vector<Vec2> screen(nv);
  std::vector<double> inv_z(nv);
  for (int v = 0; v < nv; ++v) {
    double z;
    screen[v] = cam.project(mesh.V.row(v).transpose(), &z);
    inv_z[v] = 1.0 / z;  // z > 0: the camera is outside the bounding sphere
  }

  // Hatch coordinates and per-face shading data.
  std::vector<FaceShading> faces(nf);
  std::unique_ptr<HatchShader> shader;
  if (o.draw_hatch) {
    const HatchUV uv = hatch_uv(mesh, field, hatch_unit_length(mesh, field, o.hatch.spacing));
    shader = std::make_unique<HatchShader>(o.hatch);
    for (int f = 0; f < nf; ++f) {
      FaceShading& s = faces[f];
      const Mat2 E = mesh.local_edges(f);
      s.Einv = E.inverse();
      Eigen::Matrix<double, 2, 3> B;
      B.row(0) = mesh.B1.row(f);
      B.row(1) = mesh.B2.row(f);
      for (int l = 0; l < 2; ++l) {
        const MatXd& U = uv.layer[l].UV;
        Mat2 D;
        D << U(f, 2) - U(f, 0), U(f, 4) - U(f, 0), U(f, 3) - U(f, 1), U(f, 5) - U(f, 1);
        s.M[l] = D * s.Einv * B;
        s.uv0[l] = Vec2(U(f, 0), U(f, 1));
      }
    }
  }
  for (int f = 0; f < nf; ++f) {
    faces[f].p0 = mesh.V.row(mesh.F(f, 0)).transpose();
    faces[f].n = mesh.N.row(f).transpose();
    if (!o.draw_hatch) faces[f].Einv = mesh.local_edges(f).inverse();
  }
  const MatXd VN = vertex_normals(mesh);

  // Faces sorted into the bands their screen bounding boxes touch.
  // Rows [floor(ymin), floor(ymax)] of the screen bounding box, clipped to the picture.
  const raster::BandBins bins = raster::bin_by_band(
      static_cast<size_t>(nf), kBandRows, W, [&](size_t f, std::int64_t& y0, std::int64_t& y1) {
        double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
        for (int i = 0; i < 3; ++i) {
          ymin = std::min(ymin, screen[mesh.F(static_cast<int>(f), i)](1));
          ymax = std::max(ymax, screen[mesh.F(static_cast<int>(f), i)](1));
        }
        if (ymax < 0.0 || ymin > W) return;  // y0 > y1: in no band
        y0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(ymin)));
        y1 = std::min<std::int64_t>(W - 1, static_cast<std::int64_t>(std::floor(ymax)));
      });
  const int num_bands = static_cast<int>(bins.bands);

  const double base[3] = {o.base_color[0] / 255.0, o.base_color[1] / 255.0,
                          o.base_color[2] / 255.0};
  const double back[3] = {o.background[0] / 255.0, o.background[1] / 255.0,
                          o.background[2] / 255.0};
  Image out(W, W, 3, PixelType::u8);
  std::uint8_t* pixels = out.pixels<std::uint8_t>();

  SampleBand band;
  band.cols = W * n;
  for (int b = 0; b < num_bands; ++b) {
    const int row0 = b * kBandRows, rows = std::min(kBandRows, W - row0);
    band.rows = rows * n;
    band.face.assign(static_cast<size_t>(band.cols) * band.rows, -1);
    band.inv_depth.assign(band.face.size(), 0.0f);
    // Rasterise: sample (i, j) of the band sits at picture point
    // ((i + 0.5) / n, row0 + (j + 0.5) / n); larger 1 / z is nearer.
    for (size_t k = bins.offset[static_cast<size_t>(b)];
         k < bins.offset[static_cast<size_t>(b) + 1]; ++k) {
      const int f = static_cast<int>(bins.item[k]);
      const Vec2 p[3] = {screen[mesh.F(f, 0)], screen[mesh.F(f, 1)], screen[mesh.F(f, 2)]};
      const double area2 =
          (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
      if (!(std::abs(area2) > 1e-12)) continue;  // seen edge-on
      const double xmin = std::min({p[0].x(), p[1].x(), p[2].x()});
      const double xmax = std::max({p[0].x(), p[1].x(), p[2].x()});
      const double ymin = std::min({p[0].y(), p[1].y(), p[2].y()});
      const double ymax = std::max({p[0].y(), p[1].y(), p[2].y()});
      const int i0 = std::max(0, static_cast<int>(std::ceil(xmin * n - 0.5)));
      const int i1 = std::min(band.cols - 1, static_cast<int>(std::floor(xmax * n - 0.5)));
      const int j0 = std::max(0, static_cast<int>(std::ceil((ymin - row0) * n - 0.5)));
      const int j1 = std::min(band.rows - 1, static_cast<int>(std::floor((ymax - row0) * n - 0.5)));
      const double iz[3] = {inv_z[mesh.F(f, 0)], inv_z[mesh.F(f, 1)], inv_z[mesh.F(f, 2)]};
      for (int j = j0; j <= j1; ++j) {
        const double y = row0 + (j + 0.5) / n;
        for (int i = i0; i <= i1; ++i) {
          const double x = (i + 0.5) / n;
          // Screen-space barycentrics (edge functions), both orientations.
          const double w0 =
              ((p[1].x() - x) * (p[2].y() - y) - (p[1].y() - y) * (p[2].x() - x)) / area2;
          const double w1 =
              ((p[2].x() - x) * (p[0].y() - y) - (p[2].y() - y) * (p[0].x() - x)) / area2;
          const double w2 = 1.0 - w0 - w1;
          if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
          const float d = static_cast<float>(w0 * iz[0] + w1 * iz[1] + w2 * iz[2]);
          const size_t k = static_cast<size_t>(j) * band.cols + i;
          if (band.face[k] < 0 || d > band.inv_depth[k]) {
            band.face[k] = f;
            band.inv_depth[k] = d;
          }
        }
      }
    }

    // Shade: every face seen by a pixel's samples once, at their centroid.
    int ids[64], counts[64];
    double cx[64], cy[64];
    for (int y = row0; y < row0 + rows; ++y)
      for (int x = 0; x < W; ++x) {
        int groups = 0;
        for (int sj = 0; sj < n; ++sj)
          for (int si = 0; si < n; ++si) {
            const int f =
                band.face[static_cast<size_t>((y - row0) * n + sj) * band.cols + x * n + si];
            if (f < 0) continue;
            int g = 0;
            while (g < groups && ids[g] != f) ++g;
            if (g == groups) {
              ids[g] = f;
              counts[g] = 0;
              cx[g] = cy[g] = 0.0;
              ++groups;
            }
            ++counts[g];
            cx[g] += x + (si + 0.5) / n;
            cy[g] += y + (sj + 0.5) / n;
          }
        double rgb[3] = {0.0, 0.0, 0.0};
        int covered = 0;
        for (int g = 0; g < groups; ++g) {
          const int f = ids[g];
          const FaceShading& s = faces[f];
          const double px = cx[g] / counts[g], py = cy[g] / counts[g];
          // The ray through the point and its intersection with the face's plane.
          const Vec3 d = cam.forward + ((px - 0.5 * W) / cam.focal) * cam.right -
                         ((py - 0.5 * W) / cam.focal) * cam.up;
          const double nd = s.n.dot(d);
          double colour[3];
          Vec3 normal = s.n;
          Vec3 X;
          const bool grazing = !(std::abs(nd) > 1e-9);
          if (!grazing) {
            const double t = s.n.dot(s.p0 - cam.eye) / nd;
            X = cam.eye + t * d;
            // Barycentrics of the hit point (clamped: the centroid may sit on an edge).
            const Vec2 local(mesh.B1.row(f).dot(X - s.p0), mesh.B2.row(f).dot(X - s.p0));
            Vec2 bc = s.Einv * local;
            bc = bc.cwiseMax(0.0);
            if (bc.sum() > 1.0) bc /= bc.sum();
            const Vec3 vn = (1.0 - bc.sum()) * VN.row(mesh.F(f, 0)).transpose() +
                            bc(0) * VN.row(mesh.F(f, 1)).transpose() +
                            bc(1) * VN.row(mesh.F(f, 2)).transpose();
            if (vn.norm() > 1e-12) normal = vn.normalized();
            if (s.n.dot(d) > 0.0) normal = -normal;  // back side seen: two-sided lighting
          } else {
            X = s.p0;
          }
          const double lambert = o.ambient + (1.0 - o.ambient) * std::max(0.0, normal.dot(light));
          for (int c = 0; c < 3; ++c) colour[c] = base[c] * lambert;
          if (shader && !grazing) {
            // d X / d pixel on the plane (ray-plane intersection differentiated).
            const double t = s.n.dot(s.p0 - cam.eye) / nd;
            const Vec3 ddx = cam.right / cam.focal, ddy = -cam.up / cam.focal;
            const Vec3 dXdx = t * (ddx - (s.n.dot(ddx) / nd) * d);
            const Vec3 dXdy = t * (ddy - (s.n.dot(ddy) / nd) * d);
            Vec2 u[2];
            Mat2 A[2];
            for (int l = 0; l < 2; ++l) {
              u[l] = s.uv0[l] + s.M[l] * (X - s.p0);
              A[l].col(0) = s.M[l] * dXdx;
              A[l].col(1) = s.M[l] * dXdy;
            }
            shader->composite(shader->shade(u, A), colour);
          }
          for (int c = 0; c < 3; ++c) rgb[c] += counts[g] * colour[c];
          covered += counts[g];
        }
        const int total = n * n;
        std::uint8_t* o8 = pixels + (static_cast<size_t>(y) * W + x) * 3;
        for (int c = 0; c < 3; ++c) {
          const double v = (rgb[c] + (total - covered) * back[c]) / total;
          o8[c] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
        }
      }
  }
  return out;
}

}  // namespace framefield
