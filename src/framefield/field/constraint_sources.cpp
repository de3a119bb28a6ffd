#include "framefield/field/constraint_sources.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/core/frame.h"
#include "framefield/core/json_error.h"

namespace framefield {
namespace {

// A vector as m * 2^e with the largest |m_i| in [0.5, 1): exact, so that the checks below
// do not depend on the vector's scale and nothing in them overflows or underflows.
struct Scaled {
  Vec3 m = Vec3::Zero();
  int e = 0;
};

Scaled scaled(const Vec3& x) {
  Scaled s;
  std::frexp(x.cwiseAbs().maxCoeff(), &s.e);
  for (int k = 0; k < 3; ++k) s.m(k) = std::ldexp(x(k), -s.e);
  return s;
}

std::string percent(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g%%", 100.0 * x);
  return b;
}

// A frame (columns in the face basis) from two world vectors named `nu` and `nv`, det > 0
// after negating the second if needed. Returns why they cannot be one, or "" and the frame.
// Each vector is projected into the face's tangent plane, and must keep at least
// kMinTangentPart of its length there; the projections must not be parallel (|sin| of
// their angle at least kMinSine); all of it computed on scaled copies, so any finite
// vectors pass or fail alike whatever their scale. Lengths whose squares or products
// overflow or underflow (outside kMinLength .. kMaxLength) are refused by value.
constexpr double kMinTangentPart = 0.5;  // at most 60 degrees out of the face's plane
constexpr double kMinSine = 1e-3;        // at least 0.057 degrees apart after projection
constexpr double kMinLength = 1e-150, kMaxLength = 1e150;

std::string frame_from_world(const TriMesh& mesh, int f, const Vec3& u, const Vec3& v,
                             const std::string& nu, const std::string& nv, Mat2& frame) {
  const std::string face = "face " + std::to_string(f);
  const Vec3 n = mesh.N.row(f).transpose();
  const Vec3* in[2] = {&u, &v};
  const std::string* name[2] = {&nu, &nv};
  Vec2 t[2];  // unit tangent directions in the face basis
  double length[2];
  for (int k = 0; k < 2; ++k) {
    if (in[k]->isZero(0.0)) return "field '" + *name[k] + "' is the zero vector";
    const Scaled s = scaled(*in[k]);
    const Vec3 tangent = s.m - s.m.dot(n) * n;
    const double part = tangent.norm() / s.m.norm();
    if (!(part >= kMinTangentPart))
      return "field '" + *name[k] + "' lies along the normal of " + face + ": only " +
             percent(part) + " of its length is tangent to the face (at least " +
             percent(kMinTangentPart) + " must be)";
    t[k] = mesh.to_local(f, tangent / tangent.norm());
    length[k] = std::ldexp(tangent.norm(), s.e);
    if (!(length[k] >= kMinLength && length[k] <= kMaxLength)) {
      char b[200];
      std::snprintf(b, sizeof b,
                    "' has tangent length %.3g, outside [%.0e, %.0e] (lengths are squared "
                    "and multiplied, which must not overflow)",
                    length[k], kMinLength, kMaxLength);
      return "field '" + *name[k] + b;
    }
  }
  const double sine = t[0](0) * t[1](1) - t[0](1) * t[1](0);
  if (!(std::abs(sine) >= kMinSine)) {
    char b[160];
    std::snprintf(
        b, sizeof b, "' are parallel in the plane of %s (%.3g degrees apart; at least %.3g needed)",
        face.c_str(), std::asin(std::min(1.0, std::abs(sine))) * 180.0 / 3.14159265358979323846,
        std::asin(kMinSine) * 180.0 / 3.14159265358979323846);
    return "fields '" + nu + "' and '" + nv + b;
  }
  frame.col(0) = length[0] * t[0];
  frame.col(1) = (sine < 0 ? -length[1] : length[1]) * t[1];
  return "";
}

bool parse_double(const std::string& token, double& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  return end != begin && *end == '\0';
}

bool parse_int(const std::string& token, long& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtol(begin, &end, 10);
  return end != begin && *end == '\0' && errno == 0;
}

}  // namespace

FrameConstraints read_face_constraints_text(const std::string& path, const TriMesh& mesh) {
  std::istringstream in(read_file(path, "constraint file"));
  static const char* kFields[7] = {"face", "v1x", "v1y", "v1z", "v2x", "v2y", "v2z"};
  const int nf = mesh.num_faces();
  std::vector<int> line_of_face(nf, 0);
  FrameConstraints c;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    std::istringstream s(line);
    std::vector<std::string> tokens;
    std::string tok;
    while (s >> tok) tokens.push_back(tok);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    if (tokens.size() < 7) throw IoError(where + "missing field '" + kFields[tokens.size()] + "'");
    if (tokens.size() > 7 && tokens[7][0] != '#')
      throw IoError(where + "extra field after 'v2z': '" + tokens[7] + "'");
    long face = 0;
    if (!parse_int(tokens[0], face))
      throw IoError(where + "field 'face': not an integer: '" + tokens[0] + "'");
    double x[6];
    for (int k = 0; k < 6; ++k) {
      if (!parse_double(tokens[k + 1], x[k]))
        throw IoError(where + "field '" + kFields[k + 1] + "': not a number: '" + tokens[k + 1] +
                      "'");
      if (!std::isfinite(x[k]))
        throw InvalidInput(where + "field '" + kFields[k + 1] + "' is not finite");
    }
    if (face < 0 || face >= nf)
      throw InvalidInput(where + "field 'face': " + tokens[0] + " is out of range [0, " +
                         std::to_string(nf) + ")");
    const int f = static_cast<int>(face);
    if (line_of_face[f] > 0)
      throw InvalidInput(where + "field 'face': face " + std::to_string(f) +
                         " already constrained on line " + std::to_string(line_of_face[f]));
    line_of_face[f] = line_no;
    Mat2 frame;
    const std::string problem = frame_from_world(mesh, f, Vec3(x[0], x[1], x[2]),
                                                 Vec3(x[3], x[4], x[5]), "v1", "v2", frame);
    if (!problem.empty()) throw InvalidInput(where + "face " + std::to_string(f) + ": " + problem);
    c.faces.push_back(f);
    c.frames.push_back(frame);
  }
  return c;
}

FrameConstraints parse_face_constraints_json(const std::string& text, const TriMesh& mesh,
                                             const std::string& name) {
  using nlohmann::json;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception&) {
    throw InvalidInput(name + ": " + describe_json_error(text));
  }
  if (!doc.is_object()) throw InvalidInput(name + ": top level must be an object");
  if (!doc.contains("version") || !doc["version"].is_number_integer())
    throw InvalidInput(name + ": field 'version' is missing or not an integer");
  if (doc["version"].get<long>() != 1)
    throw InvalidInput(name + ": field 'version': unsupported version " +
                       std::to_string(doc["version"].get<long>()) + " (expected 1)");
  for (const auto& kv : doc.items())
    if (kv.key() != "version" && kv.key() != "faces" && kv.key() != "quads")
      throw InvalidInput(name + ": unknown field '" + kv.key() +
                         "' (expected 'version', 'faces', 'quads')");
  if (!doc.contains("faces") && !doc.contains("quads"))
    throw InvalidInput(name + ": neither 'faces' nor 'quads' is given");
  if (doc.contains("faces") && !doc["faces"].is_array())
    throw InvalidInput(name + ": field 'faces' is not an array");
  if (doc.contains("quads") && !doc["quads"].is_array())
    throw InvalidInput(name + ": field 'quads' is not an array");
  // A 3-vector of finite numbers at `x`, named `what` in messages.
  auto vec3 = [](const nlohmann::json& x, const std::string& what) {
    if (!x.is_array() || x.size() != 3) throw InvalidInput(what + " must be an array of 3 numbers");
    Vec3 p;
    for (int d = 0; d < 3; ++d) {
      if (!x[d].is_number())
        throw InvalidInput(what + "[" + std::to_string(d) + "] is not a number");
      p(d) = x[d].get<double>();
      if (!std::isfinite(p(d)))
        throw InvalidInput(what + "[" + std::to_string(d) + "] is not finite");
    }
    return p;
  };
  const int nf = mesh.num_faces();
  std::vector<int> item_of_face(nf, -1);
  FrameConstraints c;
  const json items = doc.value("faces", json::array());
  for (size_t i = 0; i < items.size(); ++i) {
    const std::string where = name + ": faces[" + std::to_string(i) + "]";
    const json& item = items[i];
    if (!item.is_object()) throw InvalidInput(where + " is not an object");
    for (const auto& kv : item.items())
      if (kv.key() != "face" && kv.key() != "u" && kv.key() != "v")
        throw InvalidInput(where + ": unknown field '" + kv.key() + "'");
    if (!item.contains("face") || !item["face"].is_number_integer())
      throw InvalidInput(where + ": field 'face' is missing or not an integer");
    const long face = item["face"].get<long>();
    if (face < 0 || face >= nf)
      throw InvalidInput(where + ": field 'face': " + std::to_string(face) +
                         " is out of range [0, " + std::to_string(nf) + ")");
    Vec3 uv[2];
    const char* keys[2] = {"u", "v"};
    for (int k = 0; k < 2; ++k) {
      if (!item.contains(keys[k]))
        throw InvalidInput(where + ": field '" + keys[k] + "' must be an array of 3 numbers");
      uv[k] = vec3(item[keys[k]], where + ": field '" + keys[k] + "'");
    }
    const int f = static_cast<int>(face);
    if (item_of_face[f] >= 0)
      throw InvalidInput(where + ": field 'face': face " + std::to_string(f) + " repeats faces[" +
                         std::to_string(item_of_face[f]) + "]");
    item_of_face[f] = static_cast<int>(i);
    Mat2 frame;
    const std::string problem = frame_from_world(mesh, f, uv[0], uv[1], "u", "v", frame);
    if (!problem.empty())
      throw InvalidInput(where + " (face " + std::to_string(f) + "): " + problem);
    c.faces.push_back(f);
    c.frames.push_back(frame);
  }
  // Constraint quads (paper §8) constrain the faces they cover that no 'faces' item names.
  const json quads_json = doc.value("quads", json::array());
  std::vector<ConstraintQuad> quads;
  for (size_t q = 0; q < quads_json.size(); ++q) {
    const std::string where = name + ": quads[" + std::to_string(q) + "]";
    const json& item = quads_json[q];
    if (!item.is_object() || !item.contains("corners") || !item["corners"].is_array() ||
        item["corners"].size() != 4)
      throw InvalidInput(where + ": field 'corners' must be an array of 4 points");
    for (const auto& kv : item.items())
      if (kv.key() != "corners") throw InvalidInput(where + ": unknown field '" + kv.key() + "'");
    ConstraintQuad quad;
    for (int k = 0; k < 4; ++k)
      quad.corners[k] =
          vec3(item["corners"][k], where + ": field 'corners'[" + std::to_string(k) + "]");
    quads.push_back(quad);
  }
  if (!quads.empty()) {
    FrameConstraints from_quads;
    try {
      from_quads = quad_constraints(mesh, quads);
    } catch (const InvalidInput& e) {
      throw InvalidInput(name + ": " + e.what());
    }
    for (size_t k = 0; k < from_quads.faces.size(); ++k)
      if (item_of_face[from_quads.faces[k]] < 0) {
        c.faces.push_back(from_quads.faces[k]);
        c.frames.push_back(from_quads.frames[k]);
      }
  }
  return c;
}

FrameConstraints read_face_constraints_json(const std::string& path, const TriMesh& mesh) {
  return parse_face_constraints_json(read_file(path, "constraint file"), mesh, path);
}

void write_face_constraints_json(const std::string& path, const TriMesh& mesh,
                                 const FrameConstraints& constraints) {
  const char* fn = "write_face_constraints_json";
  if (constraints.faces.size() != constraints.frames.size())
    throw InvalidInput(std::string(fn) +
                       ": constraints.faces and constraints.frames differ in size");
  nlohmann::json items = nlohmann::json::array();
  for (size_t i = 0; i < constraints.faces.size(); ++i) {
    const int f = constraints.faces[i];
    if (f < 0 || f >= mesh.num_faces())
      throw InvalidInput(std::string(fn) + ": constraints.faces[" + std::to_string(i) +
                         "] = " + std::to_string(f) + " is out of range");
    const Vec3 u = mesh.to_world(f, constraints.frames[i].col(0));
    const Vec3 v = mesh.to_world(f, constraints.frames[i].col(1));
    items.push_back({{"face", f}, {"u", {u(0), u(1), u(2)}}, {"v", {v(0), v(1), v(2)}}});
  }
  const nlohmann::json doc = {{"version", 1}, {"faces", items}};
  write_file_atomically(path, doc.dump(1) + "\n");
}

FrameConstraints uv_jacobian_constraints(const TriMesh& mesh, const MatXd& TC, const MatXi& FTC,
                                         double scale) {
  const char* fn = "uv_jacobian_constraints";
  const int nf = mesh.num_faces();
  if (TC.cols() != 2 || TC.rows() == 0)
    throw InvalidInput(std::string(fn) + ": TC must be #TC x 2 with #TC > 0, got " +
                       std::to_string(TC.rows()) + " x " + std::to_string(TC.cols()));
  if (FTC.rows() != nf || FTC.cols() != 3)
    throw InvalidInput(std::string(fn) + ": FTC must be #F x 3 = " + std::to_string(nf) +
                       " x 3, got " + std::to_string(FTC.rows()) + " x " +
                       std::to_string(FTC.cols()));
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw InvalidInput(std::string(fn) + ": scale must be finite and > 0");
  for (int t = 0; t < TC.rows(); ++t)
    if (!TC.row(t).allFinite())
      throw InvalidInput(std::string(fn) + ": TC row " + std::to_string(t) + " is not finite");
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i)
      if (FTC(f, i) < 0 || FTC(f, i) >= TC.rows())
        throw InvalidInput(std::string(fn) + ": FTC(" + std::to_string(f) + ", " +
                           std::to_string(i) + ") = " + std::to_string(FTC(f, i)) +
                           " is out of range [0, " + std::to_string(TC.rows()) + ")");
  // Seam vertices: corners that disagree on (u, v).
  const int nv = mesh.num_vertices();
  std::vector<int> first_tc(nv, -1);
  std::vector<char> seam(nv, 0);
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int v = mesh.F(f, i), t = FTC(f, i);
      if (first_tc[v] < 0)
        first_tc[v] = t;
      else if (first_tc[v] != t && TC.row(first_tc[v]) != TC.row(t))
        seam[v] = 1;
    }
  FrameConstraints c;
  for (int f = 0; f < nf; ++f) {
    if (seam[mesh.F(f, 0)] || seam[mesh.F(f, 1)] || seam[mesh.F(f, 2)]) continue;
    Mat2 E;
    E.col(0) = (TC.row(FTC(f, 1)) - TC.row(FTC(f, 0))).transpose();
    E.col(1) = (TC.row(FTC(f, 2)) - TC.row(FTC(f, 0))).transpose();
    const double det = E.determinant();
    if (!(std::abs(det) > 1e-12 * E.col(0).norm() * E.col(1).norm())) continue;
    Mat2 J = scale * mesh.local_edges(f) * E.inverse();  // columns dp/du, dp/dv
    if (J.determinant() < 0) J.col(1) = -J.col(1);
    c.faces.push_back(f);
    c.frames.push_back(J);
  }
  return c;
}

FrameConstraints quad_constraints(const TriMesh& mesh, const std::vector<ConstraintQuad>& quads,
                                  const QuadConstraintOptions& options) {
  const char* fn = "quad_constraints";
  options.validate();
  for (size_t q = 0; q < quads.size(); ++q) {
    const auto& p = quads[q].corners;
    for (int i = 0; i < 4; ++i)
      if (!p[i].allFinite())
        throw InvalidInput(std::string(fn) + ": quads[" + std::to_string(q) + "] corner " +
                           std::to_string(i) + " is not finite");
    const Vec3 centre_normal = (p[2] - p[0]).cross(p[3] - p[1]);
    const double diag2 = std::max((p[2] - p[0]).squaredNorm(), (p[3] - p[1]).squaredNorm());
    bool ok = centre_normal.norm() > 1e-12 * diag2;
    for (int i = 0; i < 4 && ok; ++i) {
      const Vec3 n = (p[(i + 1) % 4] - p[i]).cross(p[(i + 3) % 4] - p[i]);
      ok = n.dot(centre_normal) > 0.0 && n.norm() > 1e-12 * diag2;
    }
    if (!ok)
      throw InvalidInput(std::string(fn) + ": quads[" + std::to_string(q) +
                         "] is degenerate or folded");
  }
  const int nf = mesh.num_faces();
  std::vector<double> best(nf, std::numeric_limits<double>::infinity());
  std::vector<Mat2> frame(nf);
  for (const auto& quad : quads) {
    const auto& q = quad.corners;
    const Vec3 centre = 0.25 * (q[0] + q[1] + q[2] + q[3]);
    const double diag = std::max((q[2] - q[0]).norm(), (q[3] - q[1]).norm());
    double radius = 0.0;
    for (int i = 0; i < 4; ++i) radius = std::max(radius, (q[i] - centre).norm());
    const double max_dist = options.max_distance * diag;
    auto P = [&](double s, double t) {
      return ((1 - s) * (1 - t)) * q[0] + (s * (1 - t)) * q[1] + (s * t) * q[2] +
             ((1 - s) * t) * q[3];
    };
    auto Ps = [&](double t) { return ((1 - t) * (q[1] - q[0]) + t * (q[2] - q[3])).eval(); };
    auto Pt = [&](double s) { return ((1 - s) * (q[3] - q[0]) + s * (q[2] - q[1])).eval(); };
    for (int f = 0; f < nf; ++f) {
      const Vec3 c =
          (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2)))
              .transpose() /
          3.0;
      if ((c - centre).norm() > radius + max_dist) continue;
      // Gauss-Newton for the closest point P(s, t) to c.
      double s = 0.5, t = 0.5;
      for (int it = 0; it < 30; ++it) {
        Eigen::Matrix<double, 3, 2> J;
        J.col(0) = Ps(t);
        J.col(1) = Pt(s);
        const Vec2 step = (J.transpose() * J).ldlt().solve(-J.transpose() * (P(s, t) - c));
        s = std::clamp(s + step(0), -1.0, 2.0);
        t = std::clamp(t + step(1), -1.0, 2.0);
        if (step.norm() < 1e-13) break;
      }
      const double eps = 1e-9;
      if (s < -eps || s > 1 + eps || t < -eps || t > 1 + eps) continue;
      const double dist = (P(s, t) - c).norm();
      if (dist > max_dist || dist >= best[f]) continue;
      const Vec3 u = Ps(t), v = Pt(s);
      if (!(u.cross(v).normalized().dot(mesh.N.row(f).transpose()) > options.min_normal_dot))
        continue;
      Mat2 fr;
      fr.col(0) = mesh.to_local(f, u);
      fr.col(1) = mesh.to_local(f, v);
      const double det = fr.determinant();
      if (!(det > 1e-10 * fr.col(0).norm() * fr.col(1).norm())) continue;
      best[f] = dist;
      frame[f] = fr;
    }
  }
  FrameConstraints out;
  for (int f = 0; f < nf; ++f)
    if (std::isfinite(best[f])) {
      out.faces.push_back(f);
      out.frames.push_back(frame[f]);
    }
  return out;
}

}  // namespace framefield
