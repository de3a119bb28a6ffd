// What the mesh parsers share: text helpers, the parse result's conversion, and the
// dispatch by extension.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>

#include "framefield/core/detail/mesh_parse.h"
#include "framefield/core/file_io.h"

namespace framefield::detail {

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const size_t b = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

std::string_view strip_comment(std::string_view s) {
  const auto hash = s.find('#');
  return hash == std::string_view::npos ? s : s.substr(0, hash);
}

// Locale-independent number parsing of a whole token.
bool parse_double(std::string_view t, double& out) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parse_int(std::string_view t, long long& out) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

std::string quoted(std::string_view t) {
  constexpr size_t kMax = 40;
  std::string s(t.substr(0, kMax));
  if (t.size() > kMax) s += "...";
  return "'" + s + "'";
}

MeshData to_mesh_data(const Parsed& p) {
  MeshData d;
  d.V.resize(static_cast<int>(p.V.size()), 3);
  for (size_t i = 0; i < p.V.size(); ++i) d.V.row(i) = p.V[i];
  d.F.resize(static_cast<int>(p.F.size()), 3);
  for (size_t i = 0; i < p.F.size(); ++i)
    for (int k = 0; k < 3; ++k) d.F(i, k) = p.F[i][k];
  if (!p.TC.empty()) {
    d.TC.resize(static_cast<int>(p.TC.size()), 2);
    for (size_t i = 0; i < p.TC.size(); ++i) d.TC.row(i) = p.TC[i];
  }
  if (p.all_tc && !p.FTC.empty() && p.FTC.size() == p.F.size()) {
    d.FTC.resize(static_cast<int>(p.FTC.size()), 3);
    for (size_t i = 0; i < p.FTC.size(); ++i)
      for (int k = 0; k < 3; ++k) d.FTC(i, k) = p.FTC[i][k];
  }
  d.face_source.resize(static_cast<int>(p.tri_source.size()));
  for (size_t i = 0; i < p.tri_source.size(); ++i) d.face_source(i) = p.tri_source[i];
  d.num_file_faces = p.num_file_faces;
  d.num_polygons_split = p.num_polygons_split;
  d.polygons = p.faces;
  d.polygon_tc = p.face_tc;
  if (!p.N.empty()) {
    d.N.resize(static_cast<int>(p.N.size()), 3);
    for (size_t i = 0; i < p.N.size(); ++i) d.N.row(i) = p.N[i];
  }
  if (p.face_n.size() == p.faces.size()) d.polygon_n = p.face_n;
  if (!p.C.empty() && p.C.size() == p.V.size()) {
    const int c = p.colour_channels == 4 ? 4 : 3;
    d.VC.resize(static_cast<int>(p.C.size()), c);
    for (size_t i = 0; i < p.C.size(); ++i) d.VC.row(i) = p.C[i].head(c).transpose();
  }
  d.format = p.format;
  return d;
}

Parsed parse(const std::string& path, const MeshReadOptions& opt) {
  const std::string ext = lower_extension(path);
  if (ext != "off" && ext != "obj" && ext != "ply")
    throw IoError(path + ": unsupported mesh format '." + ext + "' (use .off, .obj or .ply)");
  const std::string buf = read_file(path, "the mesh");
  if (ext == "off") return read_off(path, buf, opt);
  if (ext == "obj") return read_obj(path, buf, opt);
  return read_ply(path, buf, opt);
}

}  // namespace framefield::detail
