#include "framefield/core/mesh_io.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "framefield/core/error.h"

namespace framefield {
namespace {

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

MeshData to_mesh_data(const std::vector<Vec3>& v, const std::vector<Eigen::Vector3i>& f,
                      const std::vector<Vec2>& tc, const std::vector<Eigen::Vector3i>& ftc) {
  MeshData d;
  d.V.resize(static_cast<int>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) d.V.row(i) = v[i];
  d.F.resize(static_cast<int>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) d.F.row(i) = f[i];
  if (!tc.empty()) {
    d.TC.resize(static_cast<int>(tc.size()), 2);
    for (size_t i = 0; i < tc.size(); ++i) d.TC.row(i) = tc[i];
  }
  if (!ftc.empty() && ftc.size() == f.size()) {
    d.FTC.resize(static_cast<int>(ftc.size()), 3);
    for (size_t i = 0; i < ftc.size(); ++i) d.FTC.row(i) = ftc[i];
  }
  return d;
}

MeshData read_off(const std::string& path, std::istream& in) {
  auto fail = [&](const std::string& what) { throw IoError(path + ": " + what); };
  std::string token;
  // Read tokens skipping comments.
  auto next = [&](std::string& t) -> bool {
    while (in >> t) {
      if (!t.empty() && t[0] == '#') {
        std::string rest;
        std::getline(in, rest);
        continue;
      }
      return true;
    }
    return false;
  };
  if (!next(token) || token != "OFF") fail("not an OFF file (missing 'OFF' header)");
  std::string a, b, c;
  if (!next(a) || !next(b) || !next(c)) fail("truncated header");
  long nv = 0, nf = 0;
  try {
    nv = std::stol(a);
    nf = std::stol(b);
  } catch (...) {
    fail("bad vertex/face counts in header");
  }
  if (nv < 0 || nf < 0) fail("negative vertex or face count");
  std::vector<Vec3> V(nv);
  for (long i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) {
      if (!next(token)) fail("truncated at vertex " + std::to_string(i));
      try {
        V[i](k) = std::stod(token);
      } catch (...) {
        fail("vertex " + std::to_string(i) + ": bad coordinate '" + token + "'");
      }
    }
  std::vector<Eigen::Vector3i> F;
  F.reserve(nf);
  for (long i = 0; i < nf; ++i) {
    if (!next(token)) fail("truncated at face " + std::to_string(i));
    int n = 0;
    try {
      n = std::stoi(token);
    } catch (...) {
      fail("face " + std::to_string(i) + ": bad vertex count '" + token + "'");
    }
    if (n < 3) fail("face " + std::to_string(i) + " has " + std::to_string(n) + " vertices");
    std::vector<int> ids(n);
    for (int k = 0; k < n; ++k) {
      if (!next(token)) fail("truncated at face " + std::to_string(i));
      try {
        ids[k] = std::stoi(token);
      } catch (...) {
        fail("face " + std::to_string(i) + ": bad index '" + token + "'");
      }
    }
    for (int k = 1; k + 1 < n; ++k) F.emplace_back(ids[0], ids[k], ids[k + 1]);
    std::string rest;
    std::getline(in, rest);  // optional colour
  }
  return to_mesh_data(V, F, {}, {});
}

MeshData read_obj(const std::string& path, std::istream& in) {
  std::vector<Vec3> V;
  std::vector<Vec2> TC;
  std::vector<Eigen::Vector3i> F, FTC;
  std::string line;
  int line_no = 0;
  bool all_tc = true;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag)) continue;
    auto fail = [&](const std::string& what) {
      throw IoError(path + ":" + std::to_string(line_no) + ": " + what);
    };
    if (tag == "v") {
      Vec3 p;
      if (!(s >> p(0) >> p(1) >> p(2))) fail("bad vertex");
      V.push_back(p);
    } else if (tag == "vt") {
      Vec2 t;
      if (!(s >> t(0) >> t(1))) fail("bad texture coordinate");
      TC.push_back(t);
    } else if (tag == "f") {
      std::vector<int> vi, ti;
      std::string corner;
      while (s >> corner) {
        const auto slash = corner.find('/');
        try {
          int v = std::stoi(corner.substr(0, slash));
          if (v < 0) v += static_cast<int>(V.size()) + 1;
          vi.push_back(v - 1);
          if (slash != std::string::npos && slash + 1 < corner.size() && corner[slash + 1] != '/') {
            int t = std::stoi(corner.substr(slash + 1));
            if (t < 0) t += static_cast<int>(TC.size()) + 1;
            ti.push_back(t - 1);
          }
        } catch (...) {
          fail("bad face corner '" + corner + "'");
        }
      }
      if (vi.size() < 3) fail("face with fewer than 3 vertices");
      if (ti.size() != vi.size()) all_tc = false;
      for (size_t k = 1; k + 1 < vi.size(); ++k) {
        F.emplace_back(vi[0], vi[k], vi[k + 1]);
        if (ti.size() == vi.size()) FTC.emplace_back(ti[0], ti[k], ti[k + 1]);
      }
    }
  }
  if (!all_tc) FTC.clear();
  return to_mesh_data(V, F, TC, FTC);
}

}  // namespace

MeshData read_mesh_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open for reading");
  const std::string ext = lower_extension(path);
  if (ext == "off") return read_off(path, in);
  if (ext == "obj") return read_obj(path, in);
  throw IoError(path + ": unsupported mesh format '." + ext + "' (use .off or .obj)");
}

TriMesh read_mesh(const std::string& path) {
  const MeshData d = read_mesh_data(path);
  return make_tri_mesh(d.V, d.F, path);
}

void write_obj(const std::string& path, const MatXd& V, const MatXi& F, const MatXd& TC,
               const std::string& mtllib, const std::string& material) {
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp);
    if (!out) throw IoError(path + ": cannot open for writing");
    out.precision(10);
    if (!mtllib.empty()) out << "mtllib " << mtllib << "\n";
    for (int i = 0; i < V.rows(); ++i)
      out << "v " << V(i, 0) << ' ' << V(i, 1) << ' ' << (V.cols() > 2 ? V(i, 2) : 0.0) << '\n';
    const bool tc = TC.rows() == V.rows() && TC.cols() == 2;
    if (tc)
      for (int i = 0; i < TC.rows(); ++i) out << "vt " << TC(i, 0) << ' ' << TC(i, 1) << '\n';
    if (!material.empty()) out << "usemtl " << material << "\n";
    for (int f = 0; f < F.rows(); ++f) {
      out << 'f';
      for (int k = 0; k < F.cols(); ++k) {
        out << ' ' << F(f, k) + 1;
        if (tc) out << '/' << F(f, k) + 1;
      }
      out << '\n';
    }
    if (!out) throw IoError(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError(path + ": cannot rename temporary file into place");
  }
}

}  // namespace framefield
