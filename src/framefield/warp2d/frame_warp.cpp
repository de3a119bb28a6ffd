#include "framefield/warp2d/frame_warp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/core/frame.h"
#include "framefield/core/mesh_io.h"
#include "framefield/warp2d/detail/accuracy_rounds.h"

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
Mat2 stretch_part(const Mat2& A) {
  return spd_sqrt(A.transpose() * A);
}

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

namespace {

/// Signed singular values of a 2 x 2 matrix: sigma_max >= |sigma_min|, and
/// sigma_min < 0 when det < 0 (a reflection counts as a wrong direction).
std::pair<double, double> signed_singular_values(const Mat2& M) {
  const double a = M(0, 0), b = M(0, 1), c = M(1, 0), d = M(1, 1);
  const double big = 0.5 * (std::hypot(a + d, c - b) + std::hypot(a - d, b + c));
  const double det = a * d - b * c;
  return {big, big > 0.0 ? det / big : 0.0};
}

}  // namespace

double direction_error(const Mat2& J, const Mat2& S) {
  const auto [hi, lo] = signed_singular_values(J * S.inverse());
  return std::max(std::abs(hi - 1.0), std::abs(lo - 1.0));
}

namespace {

/// How far an item's stretch is from a rotation: max |log sigma| (strokes: at
/// both ends).
double extremeness(const ConstraintItem& item) {
  double worst = 0.0;
  for (double t : {0.0, 1.0}) {
    const auto [hi, lo] = signed_singular_values(item_stretch(item, t));
    const double e = (hi > 0.0 && lo > 0.0 && std::isfinite(hi) && std::isfinite(lo))
                         ? std::max(std::abs(std::log(hi)), std::abs(std::log(lo)))
                         : std::numeric_limits<double>::infinity();
    worst = std::max(worst, e);
  }
  return worst;
}

std::string fmt_number(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

/// A stage failed on constraints that passed the parser: a SolverError naming the
/// constraints file and the item most likely to blame.
[[noreturn]] void throw_stage_failure(const ConstraintSet& c, const char* stage,
                                      const std::string& what) {
  const std::string file = c.source.empty() ? "constraints" : c.source;
  int worst = -1;
  double worst_e = -1.0;
  for (size_t k = 0; k < c.items.size(); ++k) {
    const double e = extremeness(c.items[k]);
    if (e > worst_e) {
      worst_e = e;
      worst = static_cast<int>(k);
    }
  }
  std::string msg = file + ": the " + stage + " failed";
  if (worst >= 0) {
    const auto [hi, lo] = signed_singular_values(item_stretch(c.items[worst], 0.0));
    msg += " on constraints[" + std::to_string(worst) +
           "], the most extreme item (stretch singular values " + fmt_number(hi) + " and " +
           fmt_number(lo) + ")";
  }
  throw SolverError(msg + ": " + what);
}

bool on_image_border(const TriMesh& mesh, int v, double width, double height) {
  const double tol = 1e-9 * std::max(width, height);
  const double x = mesh.V(v, 0), y = mesh.V(v, 1);
  return std::abs(x) <= tol || std::abs(y) <= tol || std::abs(x - width) <= tol ||
         std::abs(y - height) <= tol;
}

void report(const WarpOptions& o, const char* stage, double fraction) {
  if (o.progress) o.progress(stage, fraction, o.progress_user);
}

}  // namespace

void finish_warp(WarpSolution& s, const ConstraintSet& constraints, const WarpOptions& options,
                 const std::vector<int>& outline_vertices) {
  report(options, "interpolate", 0.0);
  auto t0 = Clock::now();
  try {
    if (s.face_stretch.faces.empty())
      s.field = identity_frame_field(s.mesh.num_faces());
    else
      s.field = interpolate_frame_field(
          s.mesh, frame_constraints_from_stretch(s.mesh, s.face_stretch), options.interpolation);
  } catch (const Error& e) {
    // Its only inputs are the mesh and the validated constraints.
    throw_stage_failure(constraints, "interpolation", e.what());
  }
  // The interpolated field is expressed in face bases; identity_frame_field is
  // W = I, which is the identity in any basis.
  s.timings.interpolate = seconds_since(t0);
  report(options, "interpolate", 1.0);

  report(options, "deform", 0.0);
  t0 = Clock::now();
  std::vector<int> weighted;
  for (size_t i = 0; i < s.face_stretch.faces.size(); ++i)
    if (s.face_stretch.item[i] >= 0) weighted.push_back(s.face_stretch.faces[i]);
  std::vector<Pin> pins;
  auto add_pin = [&](int v) {
    if (std::any_of(pins.begin(), pins.end(), [v](const Pin& p) { return p.vertex == v; }))
      return false;
    pins.push_back({v, s.mesh.V.row(v).transpose()});
    return true;
  };
  for (int v : s.face_stretch.pin_vertex) add_pin(v);
  const size_t user_pins = pins.size();
  for (int v : s.face_stretch.border_vertices) add_pin(v);
  DeformOptions deform = options.deform;
  if (!deform.progress && options.progress) {
    deform.progress = options.progress;
    deform.progress_user = options.progress_user;
  }
  try {
    s.deformation = deform_to_frame_field(s.mesh, s.field, weighted, pins, deform);
    detail::run_accuracy_rounds(s.mesh, s.field, s.face_stretch, constraints.items.size(),
                                weighted, pins, deform,
                                s.deformation);
  } catch (const SolverError& e) {
    throw_stage_failure(constraints, "deformation", e.what());
  }
  s.timings.deform = seconds_since(t0);
  report(options, "deform", 1.0);

  // Requested against achieved stretch, per item.
  s.reports.resize(constraints.items.size());
  for (size_t k = 0; k < s.reports.size(); ++k) s.reports[k].item = static_cast<int>(k);
  for (size_t i = 0; i < s.face_stretch.faces.size(); ++i) {
    const int item = s.face_stretch.item[i];
    if (item < 0) continue;
    const int f = s.face_stretch.faces[i];
    const Mat2& S = s.face_stretch.stretch[i];
    const Mat2 J = image_jacobian(s.mesh, s.deformation.V, f);
    const Mat2 want = stretch_part(S);
    const Mat2 got = stretch_part(J);
    ConstraintReport& r = s.reports[item];
    const double a = s.mesh.area(f);
    r.faces += 1;
    r.area += a;
    r.requested += a * want;
    r.achieved += a * got;
    r.error += a * (got - want).norm() / want.norm();
    r.direction_error += a * direction_error(J, S);
  }
  const std::string file = constraints.source.empty() ? "constraints" : constraints.source;
  for (ConstraintReport& r : s.reports) {
    const std::string name = file + ": constraints[" + std::to_string(r.item) + "]";
    if (r.faces == 0) {
      s.warnings.push_back(name +
                           " owns no face: later items cover all of its region (where items "
                           "overlap, the later one wins), or it is thinner than a triangle");
      continue;
    }
    r.requested /= r.area;
    r.achieved /= r.area;
    r.error /= r.area;
    r.direction_error /= r.area;
    if (r.direction_error > kConstraintErrorWarning)
      s.warnings.push_back(name + " ends " + fmt_number(100.0 * r.direction_error) +
                           "% off its requested stretch in its worst direction (more than " +
                           fmt_number(100.0 * kConstraintErrorWarning) + "%)");
  }
  for (size_t i = 0; i < user_pins; ++i)
    s.pin_error.push_back(
        (s.deformation.V.row(pins[i].vertex).transpose() - pins[i].position).norm());
  std::vector<double> motion;
  for (int v : outline_vertices) motion.push_back((s.deformation.V.row(v) - s.mesh.V.row(v)).norm());
  if (!motion.empty()) {
    std::sort(motion.begin(), motion.end());
    s.border_motion_median = motion[motion.size() / 2];
    s.border_motion_max = motion.back();
  }
}

WarpSolution solve_warp(double width, double height, const ConstraintSet& constraints,
                        const WarpOptions& options) {
  options.validate();
  if (!(width >= 1.0) || !(height >= 1.0))
    throw InvalidInput("solve_warp: image size must be at least 1 x 1 pixels");
  WarpSolution s;
  s.width = width;
  s.height = height;
  s.border = constraints.border;

  report(options, "triangulate", 0.0);
  auto t0 = Clock::now();
  s.mesh = triangulate_image(width, height, constraint_outlines(constraints, width, height),
                             constraints.pins, options.triangulate);
  s.face_stretch = assign_constraints(s.mesh, constraints, width, height);
  s.timings.triangulate = seconds_since(t0);
  report(options, "triangulate", 1.0);

  std::vector<int> outline;
  for (int v = 0; v < s.mesh.num_vertices(); ++v)
    if (on_image_border(s.mesh, v, width, height)) outline.push_back(v);
  finish_warp(s, constraints, options, outline);
  return s;
}

Canvas warp_canvas(const WarpSolution& s, WarpOptions::CanvasMode mode) {
  if (mode == WarpOptions::CanvasMode::source || s.border == ConstraintSet::Border::fixed) {
    Canvas c;
    c.width = static_cast<std::int64_t>(std::lround(s.width));
    c.height = static_cast<std::int64_t>(std::lround(s.height));
    return c;
  }
  return bounding_canvas(s.deformation.V.leftCols(2));
}

Image render_warp(const Image& source, WarpSolution& s, const Canvas& canvas,
                  const ResampleOptions& options, ProgressCallback progress, void* progress_user) {
  options.validate();
  if (static_cast<double>(source.width) != s.width ||
      static_cast<double>(source.height) != s.height)
    throw InvalidInput("render_warp: image is " + std::to_string(source.width) + " x " +
                       std::to_string(source.height) + " but the warp was solved for " +
                       std::to_string(static_cast<long long>(s.width)) + " x " +
                       std::to_string(static_cast<long long>(s.height)));
  if (progress) progress("resample", 0.0, progress_user);
  const auto t0 = Clock::now();
  Image out = warp_image(source, s.mesh.V.leftCols(2), s.deformation.V.leftCols(2), s.mesh.F,
                         canvas, options);
  s.timings.resample += seconds_since(t0);
  if (progress) progress("resample", 1.0, progress_user);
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
  const std::string dir = obj_path.find_last_of('/') == std::string::npos
                              ? ""
                              : obj_path.substr(0, obj_path.find_last_of('/') + 1);
  const std::string mtl_name = stem_of(obj_path) + ".mtl";
  MatXd TC(s.mesh.num_vertices(), 2);
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    TC(v, 0) = s.mesh.V(v, 0) / s.width;
    TC(v, 1) = 1.0 - s.mesh.V(v, 1) / s.height;
  }
  MatXd V = s.deformation.V;
  V.col(2).setZero();
  write_file_atomically(dir + mtl_name,
                        "newmtl warped\nKa 1 1 1\nKd 1 1 1\nillum 0\nmap_Kd " + image_path + "\n");
  write_obj(obj_path, V, s.mesh.F, TC, mtl_name, "warped");
}

void write_warp_stats(const std::string& path, const WarpSolution& s, const Canvas& canvas,
                      double io_seconds) {
  nlohmann::json j;
  j["triangles"] = s.mesh.num_faces();
  j["vertices"] = s.mesh.num_vertices();
  j["constrained_faces"] = s.face_stretch.faces.size();
  j["E_d"] = s.deformation.E_d;
  j["flipped_triangles"] = s.deformation.flipped_triangles;
  j["iterations"] = s.deformation.iterations;
  j["converged"] = s.deformation.converged;
  j["energy"] = s.deformation.energy.empty() ? 0.0 : s.deformation.energy.back();
  j["output"] = {{"width", canvas.width},
                 {"height", canvas.height},
                 {"origin", {canvas.origin_x, canvas.origin_y}}};
  j["status"] = to_string(s.deformation.status);
  j["border"] = s.border == ConstraintSet::Border::fixed      ? "fixed"
                : s.border == ConstraintSet::Border::identity ? "identity"
                                                              : "free";
  nlohmann::json items = nlohmann::json::array();
  double worst = 0.0, worst_direction = 0.0;
  for (const ConstraintReport& r : s.reports) {
    nlohmann::json item = {{"item", r.item}, {"faces", r.faces}, {"area", r.area}};
    if (r.faces > 0) {  // an item that owns no face has no figures
      item["requested"] = matrix_json(r.requested);
      item["achieved"] = matrix_json(r.achieved);
      item["error"] = r.error;
      item["direction_error"] = r.direction_error;
      worst = std::max(worst, r.error);
      worst_direction = std::max(worst_direction, r.direction_error);
    }
    items.push_back(std::move(item));
  }
  j["constraints"] = items;
  j["max_constraint_error"] = worst;
  j["max_direction_error"] = worst_direction;
  j["pin_error"] = s.pin_error;
  j["border_motion"] = {{"median", s.border_motion_median}, {"max", s.border_motion_max}};
  j["warnings"] = s.warnings;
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
