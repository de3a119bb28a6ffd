#include "framefield/image/frame_warp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/file_io.h"
#include "framefield/core/mesh_io.h"

#include <nlohmann/json.hpp>

namespace framefield {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Rows: the face basis vectors in image coordinates, so local = Bt * x.
Mat2 basis_rows(const TriMesh& mesh, int f) {
  Mat2 Bt;
  Bt << mesh.B1(f, 0), mesh.B1(f, 1), mesh.B2(f, 0), mesh.B2(f, 1);
  return Bt;
}

/// sqrt(A^T A): the stretch of A without its rotation.
Mat2 stretch_part(const Mat2& A) { return spd_sqrt(A.transpose() * A); }

}  // namespace

DeformOptions image_deform_defaults() {
  DeformOptions o;
  o.fidelity = 10.0;
  o.prevent_flips = true;
  return o;
}

FrameConstraints frame_constraints_from_stretch(const TriMesh& mesh, const FaceStretch& stretch) {
  FrameConstraints c;
  c.faces = stretch.faces;
  c.frames.reserve(stretch.faces.size());
  for (size_t i = 0; i < stretch.faces.size(); ++i) {
    const Mat2& S = stretch.stretch[i];
    if (!(S.determinant() > 0.0))
      throw InvalidInput("frame_constraints_from_stretch: stretch of face " +
                         std::to_string(stretch.faces[i]) + " has det <= 0");
    // frame = S^-1 in image coordinates, expressed in the face basis.
    c.frames.push_back(basis_rows(mesh, stretch.faces[i]) * S.inverse());
  }
  return c;
}

Mat2 image_jacobian(const TriMesh& mesh, const MatXd& deformed, int f) {
  const Eigen::Matrix<double, 3, 2> J = face_jacobian(mesh, deformed, f);
  return J.topRows<2>() * basis_rows(mesh, f);
}

WarpSolution solve_warp(double width, double height, const ConstraintSet& constraints,
                        const WarpOptions& options) {
  if (!(width >= 1.0) || !(height >= 1.0))
    throw InvalidInput("solve_warp: image size must be at least 1 x 1 pixels");
  WarpSolution s;
  s.width = width;
  s.height = height;

  auto t0 = Clock::now();
  s.mesh = triangulate_image(width, height, constraint_outlines(constraints, width, height),
                             constraints.pins, options.triangulate);
  s.constraints = assign_constraints(s.mesh, constraints, width, height);
  s.timings.triangulate = seconds_since(t0);

  t0 = Clock::now();
  if (s.constraints.faces.empty())
    s.field = identity_frame_field(s.mesh.num_faces());
  else
    s.field = interpolate_frame_field(s.mesh, frame_constraints_from_stretch(s.mesh, s.constraints),
                                      options.interpolation);
  // The interpolated field is expressed in face bases; identity_frame_field is
  // W = I, which is the identity in any basis.
  s.timings.interpolate = seconds_since(t0);

  t0 = Clock::now();
  std::vector<int> weighted;
  for (size_t i = 0; i < s.constraints.faces.size(); ++i)
    if (s.constraints.item[i] >= 0) weighted.push_back(s.constraints.faces[i]);
  std::vector<Pin> pins;
  for (int v : s.constraints.pin_vertex) {
    if (std::any_of(pins.begin(), pins.end(), [v](const Pin& p) { return p.vertex == v; }))
      continue;
    pins.push_back({v, s.mesh.V.row(v).transpose()});
  }
  s.deformation = deform_to_frame_field(s.mesh, s.field, weighted, pins, options.deform);
  s.timings.deform = seconds_since(t0);

  // Requested against achieved stretch, per item.
  s.reports.resize(constraints.items.size());
  for (size_t k = 0; k < s.reports.size(); ++k) {
    s.reports[k].item = static_cast<int>(k);
    s.reports[k].requested.setZero();
    s.reports[k].achieved.setZero();
  }
  for (size_t i = 0; i < s.constraints.faces.size(); ++i) {
    const int item = s.constraints.item[i];
    if (item < 0) continue;
    const int f = s.constraints.faces[i];
    const Mat2 want = stretch_part(s.constraints.stretch[i]);
    const Mat2 got = stretch_part(image_jacobian(s.mesh, s.deformation.V, f));
    ConstraintReport& r = s.reports[item];
    const double a = s.mesh.area(f);
    r.faces += 1;
    r.area += a;
    r.requested += a * want;
    r.achieved += a * got;
    r.error += a * (got - want).norm() / want.norm();
  }
  for (ConstraintReport& r : s.reports)
    if (r.area > 0.0) {
      r.requested /= r.area;
      r.achieved /= r.area;
      r.error /= r.area;
    }
  for (const Pin& p : pins)
    s.pin_error.push_back((s.deformation.V.row(p.vertex).transpose() - p.position).norm());
  return s;
}

Canvas warp_canvas(const WarpSolution& s, WarpOptions::CanvasMode mode) {
  if (mode == WarpOptions::CanvasMode::source) {
    Canvas c;
    c.width = static_cast<std::int64_t>(std::lround(s.width));
    c.height = static_cast<std::int64_t>(std::lround(s.height));
    return c;
  }
  return bounding_canvas(s.deformation.V.leftCols(2));
}

Image render_warp(const Image& source, WarpSolution& s, const Canvas& canvas,
                  const ResampleOptions& options) {
  if (static_cast<double>(source.width) != s.width ||
      static_cast<double>(source.height) != s.height)
    throw InvalidInput("render_warp: image is " + std::to_string(source.width) + " x " +
                       std::to_string(source.height) + " but the warp was solved for " +
                       std::to_string(static_cast<long long>(s.width)) + " x " +
                       std::to_string(static_cast<long long>(s.height)));
  const auto t0 = Clock::now();
  Image out = warp_image(source, s.mesh.V.leftCols(2), s.deformation.V.leftCols(2), s.mesh.F,
                         canvas, options);
  s.timings.resample += seconds_since(t0);
  return out;
}

WarpMap warp_map(const WarpSolution& s, const Canvas& canvas, int threads) {
  return rasterize_warp_map(s.mesh.V.leftCols(2), s.deformation.V.leftCols(2), s.mesh.F, canvas,
                            static_cast<std::int64_t>(std::lround(s.width)),
                            static_cast<std::int64_t>(std::lround(s.height)), threads);
}

namespace {

std::string file_name_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string stem_of(const std::string& path) {
  const std::string name = file_name_of(path);
  const auto dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

nlohmann::json matrix_json(const Mat2& M) {
  return nlohmann::json::array({{M(0, 0), M(0, 1)}, {M(1, 0), M(1, 1)}});
}

}  // namespace

void write_warp_obj(const std::string& obj_path, const WarpSolution& s,
                    const std::string& image_path) {
  const std::string dir =
      obj_path.find_last_of('/') == std::string::npos ? "" : obj_path.substr(0, obj_path.find_last_of('/') + 1);
  const std::string mtl_name = stem_of(obj_path) + ".mtl";
  MatXd TC(s.mesh.num_vertices(), 2);
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    TC(v, 0) = s.mesh.V(v, 0) / s.width;
    TC(v, 1) = 1.0 - s.mesh.V(v, 1) / s.height;
  }
  MatXd V = s.deformation.V;
  V.col(2).setZero();
  write_file_atomically(dir + mtl_name, "newmtl warped\nKa 1 1 1\nKd 1 1 1\nillum 0\nmap_Kd " +
                                            image_path + "\n");
  write_obj(obj_path, V, s.mesh.F, TC, mtl_name, "warped");
}

void write_warp_stats(const std::string& path, const WarpSolution& s, const Canvas& canvas,
                      double io_seconds) {
  nlohmann::json j;
  j["triangles"] = s.mesh.num_faces();
  j["vertices"] = s.mesh.num_vertices();
  j["constrained_faces"] = s.constraints.faces.size();
  j["E_d"] = s.deformation.E_d;
  j["flipped_triangles"] = s.deformation.flipped_triangles;
  j["iterations"] = s.deformation.iterations;
  j["converged"] = s.deformation.converged;
  j["energy"] = s.deformation.energy.empty() ? 0.0 : s.deformation.energy.back();
  j["output"] = {{"width", canvas.width},
                 {"height", canvas.height},
                 {"origin", {canvas.origin_x, canvas.origin_y}}};
  nlohmann::json items = nlohmann::json::array();
  double worst = 0.0;
  for (const ConstraintReport& r : s.reports) {
    items.push_back({{"item", r.item},
                     {"faces", r.faces},
                     {"area", r.area},
                     {"requested", matrix_json(r.requested)},
                     {"achieved", matrix_json(r.achieved)},
                     {"error", r.error}});
    worst = std::max(worst, r.error);
  }
  j["constraints"] = items;
  j["max_constraint_error"] = worst;
  j["pin_error"] = s.pin_error;
  const double pixels = static_cast<double>(canvas.width) * static_cast<double>(canvas.height);
  j["pixels_per_second"] = s.timings.resample > 0.0 ? pixels / s.timings.resample : 0.0;
  j["timings"] = {{"triangulate", s.timings.triangulate},
                  {"interpolate", s.timings.interpolate},
                  {"deform", s.timings.deform},
                  {"resample", s.timings.resample},
                  {"hatch", s.timings.hatch},
                  {"io", io_seconds}};
  write_file_atomically(path, j.dump(2) + "\n");
}

}  // namespace framefield
