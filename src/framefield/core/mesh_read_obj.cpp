// The OBJ reader (mesh_io.h documents what is accepted).
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "framefield/core/detail/mesh_parse.h"

namespace framefield::detail {

Parsed read_obj(const std::string& path, std::string_view buf, const MeshReadOptions& opt) {
  Parsed p;
  p.format = "OBJ";
  LineReader lines(buf);
  std::string_view raw;
  std::string joined;
  std::vector<int> ids, tc, nrm;
  while (lines.next(raw)) {
    const int line_no = lines.line();
    // Join continuation lines (a trailing backslash).
    std::string_view stmt = raw;
    auto ends_with_backslash = [](std::string_view s) {
      while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
      return !s.empty() && s.back() == '\\';
    };
    if (ends_with_backslash(stmt)) {
      joined.clear();
      std::string_view cur = stmt;
      while (true) {
        while (!cur.empty() && is_space(cur.back())) cur.remove_suffix(1);
        if (!cur.empty() && cur.back() == '\\') {
          cur.remove_suffix(1);
          joined.append(cur);
          joined.push_back(' ');
          if (!lines.next(cur)) break;
        } else {
          joined.append(cur);
          break;
        }
      }
      stmt = joined;
    }
    const std::vector<std::string_view> tok = split(strip_comment(stmt));
    if (tok.empty()) continue;
    auto at = [&]() { return path + ":" + std::to_string(line_no) + ": "; };
    const std::string_view tag = tok[0];
    if (tag == "v") {
      if (tok.size() < 4)
        throw IoError(at() + "vertex " + std::to_string(p.V.size()) + " needs x y z");
      Vec3 x;
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tok[k + 1], x(k)))
          throw IoError(at() + "vertex " + std::to_string(p.V.size()) + ": bad coordinate " +
                        std::string(1, "xyz"[k]) + " = " + quoted(tok[k + 1]));
      if (p.V.size() >= static_cast<size_t>(kMaxCount)) throw IoError(at() + "too many vertices");
      // Six numbers: x y z r g b. Kept only if every vertex has them.
      if (tok.size() == 7 && (p.V.empty() || !p.C.empty())) {
        Eigen::Vector4d c(0, 0, 0, 1);
        for (int k = 0; k < 3; ++k)
          if (!parse_double(tok[k + 4], c(k)))
            throw IoError(at() + "vertex " + std::to_string(p.V.size()) + ": bad colour " +
                          std::string(1, "rgb"[k]) + " = " + quoted(tok[k + 4]));
        p.C.push_back(c);
        p.colour_channels = 3;
      } else {
        p.C.clear();
      }
      p.V.push_back(x);
      p.vertex_line.push_back(line_no);
    } else if (tag == "vt") {
      if (tok.size() < 2)
        throw IoError(at() + "texture coordinate " + std::to_string(p.TC.size()) + " needs u [v]");
      Vec2 t(0.0, 0.0);
      for (int k = 0; k < 2 && k + 1 < static_cast<int>(tok.size()); ++k)
        if (!parse_double(tok[k + 1], t(k)))
          throw IoError(at() + "texture coordinate " + std::to_string(p.TC.size()) +
                        ": bad value " + quoted(tok[k + 1]));
      p.TC.push_back(t);
    } else if (tag == "vn") {
      if (tok.size() < 4)
        throw IoError(at() + "normal " + std::to_string(p.N.size()) + " needs x y z");
      Vec3 n;
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tok[k + 1], n(k)))
          throw IoError(at() + "normal " + std::to_string(p.N.size()) + ": bad value " +
                        quoted(tok[k + 1]));
      if (p.N.size() >= static_cast<size_t>(kMaxCount)) throw IoError(at() + "too many normals");
      p.N.push_back(n);
    } else if (tag == "f") {
      const int face = p.num_file_faces;
      auto where = [&]() { return at() + "face " + std::to_string(face) + " "; };
      ids.clear();
      tc.clear();
      nrm.clear();
      bool corner_tc = true, corner_n = true;
      for (size_t c = 1; c < tok.size(); ++c) {
        const std::string_view corner = tok[c];
        const size_t s1 = corner.find('/');
        const std::string_view vs = corner.substr(0, s1);
        std::string_view ts, ns;
        if (s1 != std::string_view::npos) {
          const size_t s2 = corner.find('/', s1 + 1);
          ts = corner.substr(s1 + 1,
                             s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
          if (s2 != std::string_view::npos) ns = corner.substr(s2 + 1);
        }
        auto resolve = [&](std::string_view t, size_t count, const char* what) {
          long long id = 0;
          if (!parse_int(t, id))
            throw IoError(where() + "corner " + std::to_string(c - 1) + " " + quoted(corner) +
                          ": bad " + what + " index");
          const long long n = static_cast<long long>(count);
          const long long r = id < 0 ? n + id : id - 1;
          if (id == 0 || r < 0 || r >= n)
            throw IoError(where() + "corner " + std::to_string(c - 1) + " " + quoted(corner) +
                          ": " + what + " index " + std::to_string(id) + " out of range (" +
                          std::to_string(n) + " defined so far)");
          return static_cast<int>(r);
        };
        ids.push_back(resolve(vs, p.V.size(), "vertex"));
        if (!ts.empty())
          tc.push_back(resolve(ts, p.TC.size(), "texture"));
        else
          corner_tc = false;
        if (!ns.empty())
          nrm.push_back(resolve(ns, p.N.size(), "normal"));
        else
          corner_n = false;
      }
      if (!corner_tc) tc.clear();
      if (!corner_n) nrm.clear();
      add_face(p, ids, tc, opt, line_no, where);
      p.face_n.push_back(nrm);
    }
    // l, p, o, g, s, usemtl, mtllib and unknown statements carry nothing we need.
  }
  return p;
}

}  // namespace framefield::detail
