#pragma once
/// \file mesh_parse.h
/// Internal to the mesh readers (not installed, not part of the API): what the OFF, OBJ
/// and PLY parsers share. A parser turns a file's bytes into `Parsed` (raw arrays plus
/// the line of every vertex and face, for messages); mesh_read.cpp validates that.
/// Every helper that refuses input throws IoError with the message prefix it is given.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/polygon_triangulation.h"

namespace framefield::detail {

using Tri = std::array<int, 3>;

// ---------------------------------------------------------------------------------------------
// Small text helpers (mesh_parse.cpp)

/// The extension of `path` after the last dot, lower case; "" if none.
std::string lower_extension(const std::string& path);
/// ASCII white space (the C locale's isspace, without the locale).
inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
/// The white-space separated tokens of `s` (views into `s`).
std::vector<std::string_view> split(std::string_view s);
/// `s` up to its first '#'.
std::string_view strip_comment(std::string_view s);
/// Locale-independent parsing of a whole token (an optional leading '+' allowed); false if
/// the token is not entirely a number.
bool parse_double(std::string_view t, double& out);
bool parse_int(std::string_view t, long long& out);
/// `x` with 6 significant digits, for messages.
std::string number(double x);
/// `t` in single quotes, cut after 40 characters, for messages.
std::string quoted(std::string_view t);

/// Iterates over the lines of a buffer, counting them from 1; strips a trailing '\r'.
class LineReader {
 public:
  LineReader(std::string_view buf, size_t start = 0) : buf_(buf), pos_(start) {}
  bool next(std::string_view& line) {
    if (pos_ >= buf_.size()) return false;
    const size_t end = buf_.find('\n', pos_);
    const size_t stop = end == std::string_view::npos ? buf_.size() : end;
    line = buf_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end == std::string_view::npos ? buf_.size() : end + 1;
    ++line_;
    return true;
  }
  int line() const { return line_; }
  size_t pos() const { return pos_; }

 private:
  std::string_view buf_;
  size_t pos_;
  int line_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Parsed data with where each item came from

struct Parsed {
  std::vector<Vec3> V;
  std::vector<Vec2> TC;
  std::vector<Tri> F, FTC;
  std::vector<int> tri_source;   // file face of each triangle
  std::vector<std::vector<int>> faces, face_tc;  // file faces as given (corners, texture ids)
  std::vector<Vec3> N;           // normals: OBJ `vn`, or per vertex (PLY nx ny nz, OFF N)
  std::vector<std::vector<int>> face_n;  // normal ids per corner of each file face (OBJ), or empty
  std::vector<Eigen::Vector4d> C;           // per-vertex colours RGBA in [0, 1] (when every vertex has one)
  int colour_channels = 0;       // 3 or 4: the colours the file gives (alpha 1 when 3)
  std::vector<int> vertex_line;  // text formats: line of each vertex
  std::vector<int> face_line;    // text formats: line of each file face
  int num_file_faces = 0;
  int num_polygons_split = 0;
  bool all_tc = true;
  std::string format;
};

// Adds one file face: a triangle as it is, a polygon split by triangulate_polygon()
// (PolygonMode::triangulate) or refused (PolygonMode::refuse). `ids` are 0-based and
// already range-checked. `tc` is empty or one texture id per corner. `line` is the face's
// line (text formats) or 0. `where()` builds the error prefix (file, line or element, face).
template <class Where>
void add_face(Parsed& p, const std::vector<int>& ids, const std::vector<int>& tc,
              const MeshReadOptions& opt, int line, const Where& where) {
  const int n = static_cast<int>(ids.size());
  if (n < 3)
    throw IoError(where() + "has " + std::to_string(n) + " vertices; a face needs at least 3");
  if (n > 3 && opt.polygons == PolygonMode::refuse)
    throw IoError(where() + "has " + std::to_string(n) +
                  " vertices; only triangles are accepted (PolygonMode::refuse)");
  const int face = p.num_file_faces++;
  if (line > 0) p.face_line.push_back(line);
  const bool has_tc = static_cast<int>(tc.size()) == n;
  if (!has_tc) p.all_tc = false;
  p.faces.push_back(ids);
  p.face_tc.push_back(has_tc ? tc : std::vector<int>());
  auto push = [&](int a, int b, int c) {
    p.F.push_back({ids[a], ids[b], ids[c]});
    if (has_tc) p.FTC.push_back({tc[a], tc[b], tc[c]});
    p.tri_source.push_back(face);
  };
  if (n == 3) {
    push(0, 1, 2);
    return;
  }
  std::vector<Vec3> P(n);
  for (int k = 0; k < n; ++k) P[k] = p.V[ids[k]];
  for (int k = 0; k < n; ++k)
    if (!P[k].allFinite())
      throw IoError(where() + "cannot be triangulated: corner " + std::to_string(k) + " (vertex " +
                    std::to_string(ids[k]) + ") has a non-finite coordinate");
  using Status = PolygonTriangulation::Status;
  const PolygonTriangulation split = triangulate_polygon(P);
  const std::string gon = std::to_string(n) + "-gon";
  switch (split.status) {
    case Status::ok:
      break;
    case Status::too_many_corners:
      throw IoError(where() + "has " + std::to_string(n) + " corners; faces with more than " +
                    std::to_string(kMaxPolygonCorners) + " corners are not triangulated");
    case Status::degenerate:
      throw IoError(where() + "is a degenerate " + gon +
                    " (zero area in its best-fit plane) and cannot be triangulated");
    case Status::self_intersecting:
      throw IoError(where() + "is a self-intersecting " + gon +
                    " and cannot be triangulated: in its best-fit plane the edge from corner " +
                    std::to_string(split.edge_a) + " to " + std::to_string((split.edge_a + 1) % n) +
                    " crosses the edge from corner " + std::to_string(split.edge_b) + " to " +
                    std::to_string((split.edge_b + 1) % n));
    case Status::too_intricate:
      throw IoError(where() + "is a " + gon +
                    " too intricate to triangulate within the work limit (many long edges "
                    "crowd together in its best-fit plane); split it into smaller faces");
    case Status::no_ear:
      throw IoError(where() + "is a " + gon +
                    " that overlaps itself in its best-fit plane and cannot be triangulated "
                    "(no ear left after " +
                    std::to_string(split.triangles_done) + " triangles)");
  }
  for (const auto& t : split.triangles) push(t[0], t[1], t[2]);
  ++p.num_polygons_split;
}

/// The arrays of read_mesh_data() from a parse.
MeshData to_mesh_data(const Parsed& p);

// Reserve no more than the data could hold: `count` items of at least `min_bytes` each.
inline size_t capped(long long count, size_t remaining, size_t min_bytes) {
  const size_t most = remaining / std::max<size_t>(min_bytes, 1);
  return static_cast<size_t>(std::min<long long>(count, static_cast<long long>(most)));
}

constexpr long long kMaxCount = std::numeric_limits<int>::max() / 3;

// ---------------------------------------------------------------------------------------------
// Binary helpers

struct ByteReader {
  std::string_view buf;
  size_t pos;
  bool big_endian;
  size_t remaining() const { return buf.size() - pos; }
  bool has(size_t n) const { return remaining() >= n; }
  uint64_t raw(int bytes) {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) {
      const uint64_t b = static_cast<unsigned char>(buf[pos + i]);
      v |= big_endian ? b << (8 * (bytes - 1 - i)) : b << (8 * i);
    }
    pos += bytes;
    return v;
  }
};

// ---------------------------------------------------------------------------------------------
// The parsers: each reads the whole buffer `buf` of the file `path` (messages name `path`).

Parsed read_off(const std::string& path, std::string_view buf, const MeshReadOptions& opt);
Parsed read_obj(const std::string& path, std::string_view buf, const MeshReadOptions& opt);
Parsed read_ply(const std::string& path, std::string_view buf, const MeshReadOptions& opt);

/// Reads `path` whole and runs the parser its extension (case-insensitive) names.
/// \throw IoError for an unknown extension, a file that cannot be read, or a parse error.
Parsed parse(const std::string& path, const MeshReadOptions& opt);

}  // namespace framefield::detail
