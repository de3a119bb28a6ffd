#include "framefield/core/mesh_io.h"


#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <string_view>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/core/polygon_triangulation.h"

namespace framefield {
namespace {

using Tri = std::array<int, 3>;

// ---------------------------------------------------------------------------------------------
// Small text helpers

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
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

// Iterates over the lines of a buffer, counting them from 1.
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

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw IoError(path + ": cannot determine the file size");
  in.seekg(0, std::ios::beg);
  std::string buf(static_cast<size_t>(size), '\0');
  if (size > 0 && !in.read(&buf[0], size)) throw IoError(path + ": read error");
  return buf;
}

// ---------------------------------------------------------------------------------------------
// Parsed data with where each item came from

struct Parsed {
  std::vector<Vec3> V;
  std::vector<Vec2> TC;
  std::vector<Tri> F, FTC;
  std::vector<int> tri_source;   // file face of each triangle
  std::vector<std::vector<int>> faces, face_tc;  // file faces as given (corners, texture ids)
  std::vector<int> vertex_line;  // text formats: line of each vertex
  std::vector<int> face_line;    // text formats: line of each file face
  int num_file_faces = 0;
  int num_polygons_split = 0;
  bool all_tc = true;
  std::string format;
};

// Adds one file face. `ids` are 0-based and already range-checked. `tc` is empty or one
// texture id per corner. `where` builds the error prefix (file, line or element, face).
template <class Where>
void add_face(Parsed& p, const std::vector<int>& ids, const std::vector<int>& tc,
              const MeshReadOptions& opt, int line, const Where& where) {
  const int n = static_cast<int>(ids.size());
  if (n < 3)
    throw IoError(where() + "has " + std::to_string(n) + " vertices; a face needs at least 3");
  if (n > 3 && opt.polygons == PolygonMode::kRefuse)
    throw IoError(where() + "has " + std::to_string(n) +
                  " vertices; only triangles are accepted (PolygonMode::kRefuse)");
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
    case Status::kOk:
      break;
    case Status::kTooManyCorners:
      throw IoError(where() + "has " + std::to_string(n) + " corners; faces with more than " +
                    std::to_string(kMaxPolygonCorners) + " corners are not triangulated");
    case Status::kDegenerate:
      throw IoError(where() + "is a degenerate " + gon +
                    " (zero area in its best-fit plane) and cannot be triangulated");
    case Status::kSelfIntersecting:
      throw IoError(where() + "is a self-intersecting " + gon +
                    " and cannot be triangulated: in its best-fit plane the edge from corner " +
                    std::to_string(split.edge_a) + " to " + std::to_string((split.edge_a + 1) % n) +
                    " crosses the edge from corner " + std::to_string(split.edge_b) + " to " +
                    std::to_string((split.edge_b + 1) % n));
    case Status::kTooIntricate:
      throw IoError(where() + "is a " + gon +
                    " too intricate to triangulate within the work limit (many long edges "
                    "crowd together in its best-fit plane); split it into smaller faces");
    case Status::kNoEar:
      throw IoError(where() + "is a " + gon +
                    " that overlaps itself in its best-fit plane and cannot be triangulated "
                    "(no ear left after " +
                    std::to_string(split.triangles_done) + " triangles)");
  }
  for (const auto& t : split.triangles) push(t[0], t[1], t[2]);
  ++p.num_polygons_split;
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
  d.polygons = p.faces;
  d.polygon_tc = p.face_tc;
  d.num_file_faces = p.num_file_faces;
  d.num_polygons_split = p.num_polygons_split;
  d.format = p.format;
  return d;
}

// Reserve no more than the data could hold: `count` items of at least `min_bytes` each.
size_t capped(long long count, size_t remaining, size_t min_bytes) {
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
// OFF

Parsed read_off_binary(const std::string& path, std::string_view buf, size_t start, bool has_st,
                       bool has_c, bool has_n, const MeshReadOptions& opt) {
  Parsed p;
  p.format = "OFF binary";
  ByteReader r{buf, start, true};
  auto fail = [&](const std::string& what) -> void { throw IoError(path + ": " + what); };
  if (!r.has(12)) fail("truncated binary OFF header (needs the vertex, face and edge counts)");
  const auto nv = static_cast<int32_t>(r.raw(4));
  const auto nf = static_cast<int32_t>(r.raw(4));
  r.raw(4);  // edge count, unused
  if (nv < 0 || nf < 0)
    fail("negative count in binary OFF header (vertices " + std::to_string(nv) + ", faces " +
         std::to_string(nf) + ")");
  const int floats = 3 + (has_n ? 3 : 0) + (has_c ? 4 : 0) + (has_st ? 2 : 0);
  if (static_cast<unsigned long long>(nv) * floats * 4 > r.remaining())
    fail("header says " + std::to_string(nv) + " vertices but the file holds at most " +
         std::to_string(r.remaining() / (floats * 4)));
  p.V.reserve(nv);
  for (int i = 0; i < nv; ++i) {
    float x[12];
    for (int k = 0; k < floats; ++k) {
      const auto bits = static_cast<uint32_t>(r.raw(4));
      std::memcpy(&x[k], &bits, 4);
    }
    p.V.emplace_back(x[0], x[1], x[2]);
    if (has_st) p.TC.emplace_back(x[floats - 2], x[floats - 1]);
  }
  if (static_cast<unsigned long long>(nf) * 16 > r.remaining())
    fail("header says " + std::to_string(nf) + " faces but the file holds at most " +
         std::to_string(r.remaining() / 16));
  p.F.reserve(nf);
  std::vector<int> ids, tc;
  for (int f = 0; f < nf; ++f) {
    auto where = [&]() { return path + ": binary face " + std::to_string(f) + " "; };
    if (!r.has(4))
      fail("truncated at binary face " + std::to_string(f) + " of " + std::to_string(nf));
    const auto n = static_cast<int32_t>(r.raw(4));
    if (n < 0 || static_cast<size_t>(n) * 4 + 4 > r.remaining())
      fail("binary face " + std::to_string(f) + ": vertex count " + std::to_string(n) +
           " exceeds the data left in the file");
    ids.assign(n, 0);
    for (int k = 0; k < n; ++k) {
      const auto id = static_cast<int32_t>(r.raw(4));
      if (id < 0 || id >= nv)
        fail("binary face " + std::to_string(f) + ", corner " + std::to_string(k) +
             ": vertex index " + std::to_string(id) + " out of range [0, " + std::to_string(nv) +
             ")");
      ids[k] = id;
    }
    const auto nc = static_cast<int32_t>(r.raw(4));
    if (nc < 0 || static_cast<size_t>(nc) * 4 > r.remaining())
      fail("binary face " + std::to_string(f) + ": colour count " + std::to_string(nc) +
           " exceeds the data left in the file");
    r.pos += static_cast<size_t>(nc) * 4;
    if (has_st) tc = ids;
    add_face(p, ids, tc, opt, 0, where);
  }
  return p;
}

Parsed read_off(const std::string& path, std::string_view buf, const MeshReadOptions& opt) {
  LineReader lines(buf);
  std::string_view line;
  std::vector<std::string_view> tok;
  // Next non-empty line without comments; false at the end of the file.
  auto next = [&]() {
    while (lines.next(line)) {
      tok = split(strip_comment(line));
      if (!tok.empty()) return true;
    }
    return false;
  };
  auto at = [&]() { return path + ":" + std::to_string(lines.line()) + ": "; };
  if (!next()) throw IoError(path + ": empty file (missing 'OFF' header)");
  std::string_view key = tok[0];
  if (key.size() < 3 || key.substr(key.size() - 3) != "OFF")
    throw IoError(at() + "not an OFF file (the first word is " + quoted(key) + ", not 'OFF')");
  std::string_view prefix = key.substr(0, key.size() - 3);
  bool has_st = false, has_c = false, has_n = false;
  if (prefix.substr(0, 2) == "ST") has_st = true, prefix.remove_prefix(2);
  if (!prefix.empty() && prefix[0] == 'C') has_c = true, prefix.remove_prefix(1);
  if (!prefix.empty() && prefix[0] == 'N') has_n = true, prefix.remove_prefix(1);
  if (!prefix.empty() && (prefix[0] == '4' || prefix[0] == 'n'))
    throw IoError(at() + "the '" + std::string(key) +
                  "' variant (4D or n-dimensional vertices) is not supported");
  if (!prefix.empty()) throw IoError(at() + "unknown OFF variant " + quoted(key));
  size_t first = 1;
  if (tok.size() > 1 && tok[1] == "BINARY")
    return read_off_binary(path, buf, lines.pos(), has_st, has_c, has_n, opt);
  if (tok.size() == 1) {  // the counts are on the next line
    if (!next()) throw IoError(path + ": truncated OFF header (no counts)");
    first = 0;
  }
  if (tok.size() < first + 2) throw IoError(at() + "OFF header needs the vertex and face counts");
  long long nv = 0, nf = 0;
  if (!parse_int(tok[first], nv))
    throw IoError(at() + "bad vertex count " + quoted(tok[first]) + " in OFF header");
  if (!parse_int(tok[first + 1], nf))
    throw IoError(at() + "bad face count " + quoted(tok[first + 1]) + " in OFF header");
  if (nv < 0 || nf < 0 || nv > kMaxCount || nf > kMaxCount)
    throw IoError(at() + "vertex or face count out of range (" + std::to_string(nv) + ", " +
                  std::to_string(nf) + ")");
  Parsed p;
  p.format = "OFF";
  const size_t remaining = buf.size() - std::min(buf.size(), lines.pos());
  p.V.reserve(capped(nv, remaining, 6));
  p.vertex_line.reserve(capped(nv, remaining, 6));
  for (long long i = 0; i < nv; ++i) {
    if (!next())
      throw IoError(path + ": truncated: the file ends after " + std::to_string(i) + " of " +
                    std::to_string(nv) + " vertices");
    const size_t need = has_st ? 5 : 3;
    if (tok.size() < need)
      throw IoError(at() + "vertex " + std::to_string(i) + " has " + std::to_string(tok.size()) +
                    " numbers, needs " + std::to_string(need));
    Vec3 x;
    for (int k = 0; k < 3; ++k)
      if (!parse_double(tok[k], x(k)))
        throw IoError(at() + "vertex " + std::to_string(i) + ": bad coordinate " +
                      std::string(1, "xyz"[k]) + " = " + quoted(tok[k]));
    p.V.push_back(x);
    p.vertex_line.push_back(lines.line());
    if (has_st) {
      Vec2 st;
      for (int k = 0; k < 2; ++k)
        if (!parse_double(tok[tok.size() - 2 + k], st(k)))
          throw IoError(at() + "vertex " + std::to_string(i) + ": bad texture coordinate " +
                        quoted(tok[tok.size() - 2 + k]));
      p.TC.push_back(st);
    }
  }
  std::vector<int> ids, tc;
  for (long long f = 0; f < nf; ++f) {
    if (!next())
      throw IoError(path + ": truncated: the file ends after " + std::to_string(f) + " of " +
                    std::to_string(nf) + " faces");
    auto where = [&]() { return at() + "face " + std::to_string(f) + " "; };
    long long n = 0;
    if (!parse_int(tok[0], n)) throw IoError(where() + "has a bad vertex count " + quoted(tok[0]));
    if (n < 0 || n + 1 > static_cast<long long>(tok.size()))
      throw IoError(where() + "says " + std::to_string(n) + " vertices but lists " +
                    std::to_string(tok.size() - 1) + " numbers");
    ids.assign(static_cast<size_t>(n), 0);
    for (long long k = 0; k < n; ++k) {
      long long id = 0;
      if (!parse_int(tok[k + 1], id))
        throw IoError(where() + "corner " + std::to_string(k) + ": bad vertex index " +
                      quoted(tok[k + 1]));
      if (id < 0 || id >= nv)
        throw IoError(where() + "corner " + std::to_string(k) + ": vertex index " +
                      std::to_string(id) + " out of range [0, " + std::to_string(nv) + ")");
      ids[k] = static_cast<int>(id);
    }
    if (has_st) tc = ids;
    add_face(p, ids, tc, opt, lines.line(), where);
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// OBJ

Parsed read_obj(const std::string& path, std::string_view buf, const MeshReadOptions& opt) {
  Parsed p;
  p.format = "OBJ";
  LineReader lines(buf);
  std::string_view raw;
  std::string joined;
  std::vector<int> ids, tc;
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
    } else if (tag == "f") {
      const int face = p.num_file_faces;
      auto where = [&]() { return at() + "face " + std::to_string(face) + " "; };
      ids.clear();
      tc.clear();
      bool corner_tc = true;
      for (size_t c = 1; c < tok.size(); ++c) {
        const std::string_view corner = tok[c];
        const size_t s1 = corner.find('/');
        const std::string_view vs = corner.substr(0, s1);
        std::string_view ts;
        if (s1 != std::string_view::npos) {
          const size_t s2 = corner.find('/', s1 + 1);
          ts = corner.substr(s1 + 1,
                             s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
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
      }
      if (!corner_tc) tc.clear();
      add_face(p, ids, tc, opt, line_no, where);
    }
    // vn, l, p, o, g, s, usemtl, mtllib and unknown statements carry nothing we need.
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// PLY

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ply_type(std::string_view s, PlyType& t) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& n : kNames)
    if (s == n.first) {
      t = n.second;
      return true;
    }
  return false;
}

int ply_size(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

bool ply_is_integer(PlyType t) {
  return t != PlyType::kFloat32 && t != PlyType::kFloat64;
}

double ply_binary_value(ByteReader& r, PlyType t) {
  const uint64_t v = r.raw(ply_size(t));
  switch (t) {
    case PlyType::kInt8:
      return static_cast<int8_t>(v);
    case PlyType::kUint8:
      return static_cast<uint8_t>(v);
    case PlyType::kInt16:
      return static_cast<int16_t>(v);
    case PlyType::kUint16:
      return static_cast<uint16_t>(v);
    case PlyType::kInt32:
      return static_cast<int32_t>(v);
    case PlyType::kUint32:
      return static_cast<uint32_t>(v);
    case PlyType::kFloat32: {
      const auto bits = static_cast<uint32_t>(v);
      float f;
      std::memcpy(&f, &bits, 4);
      return f;
    }
    case PlyType::kFloat64: {
      double d;
      std::memcpy(&d, &v, 8);
      return d;
    }
  }
  return 0.0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // item type for lists
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> props;
  int line = 0;
};

// Reads an element's values one property at a time, from ASCII tokens or binary bytes.
class PlySource {
 public:
  PlySource(const std::string& path, std::string_view buf, size_t start, int first_line, int format)
      : path_(path),
        buf_(buf),
        format_(format),
        bytes_{buf, start, format == 2},
        pos_(start),
        line_(first_line) {}

  bool ascii() const { return format_ == 0; }
  size_t remaining() const { return buf_.size() - (ascii() ? pos_ : bytes_.pos); }
  int line() const { return line_; }

  // Start of an element instance: used to report the line in ASCII files.
  void begin_item() {
    if (ascii()) skip_space(), item_line_ = line_;
  }

  double scalar(PlyType t, const std::string& where) {
    if (!ascii()) {
      if (!bytes_.has(ply_size(t))) throw IoError(where + ": truncated (the file ends here)");
      return ply_binary_value(bytes_, t);
    }
    const std::string_view tok = token(where);
    if (ply_is_integer(t)) {
      long long v = 0;
      if (!parse_int(tok, v)) throw IoError(where + ": bad integer " + quoted(tok));
      return static_cast<double>(v);
    }
    double v = 0.0;
    if (!parse_double(tok, v)) throw IoError(where + ": bad number " + quoted(tok));
    return v;
  }

  // An integer value (list count or index); refuses non-integral floats.
  long long integer(PlyType t, const std::string& where) {
    const double v = scalar(t, where);
    if (!(v == std::floor(v)) || std::abs(v) > 9e15)
      throw IoError(where + ": value " + std::to_string(v) + " is not an integer");
    return static_cast<long long>(v);
  }

  std::string at() const {
    return ascii() ? path_ + ":" + std::to_string(item_line_) + ": " : path_ + ": ";
  }

 private:
  void skip_space() {
    while (pos_ < buf_.size() && is_space(buf_[pos_])) {
      if (buf_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string_view token(const std::string& where) {
    skip_space();
    if (pos_ >= buf_.size()) throw IoError(where + ": truncated (the file ends here)");
    const size_t b = pos_;
    while (pos_ < buf_.size() && !is_space(buf_[pos_])) ++pos_;
    return buf_.substr(b, pos_ - b);
  }

  const std::string& path_;
  std::string_view buf_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
  ByteReader bytes_;
  size_t pos_;
  int line_;
  int item_line_ = 0;
};

Parsed read_ply(const std::string& path, std::string_view buf, const MeshReadOptions& opt) {
  LineReader lines(buf);
  std::string_view line;
  auto at = [&]() { return path + ":" + std::to_string(lines.line()) + ": "; };
  if (!lines.next(line) || split(line).size() != 1 || split(line)[0] != "ply")
    throw IoError(path + ":1: not a PLY file (the first line must be 'ply')");
  int format = -1;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (lines.next(line)) {
    const std::vector<std::string_view> tok = split(line);
    if (tok.empty()) continue;
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "format") {
      if (tok.size() != 3) throw IoError(at() + "bad format line (format <type> 1.0)");
      if (tok[1] == "ascii")
        format = 0;
      else if (tok[1] == "binary_little_endian")
        format = 1;
      else if (tok[1] == "binary_big_endian")
        format = 2;
      else
        throw IoError(at() + "unknown PLY format " + quoted(tok[1]));
      if (tok[2] != "1.0") throw IoError(at() + "unsupported PLY version " + quoted(tok[2]));
    } else if (tok[0] == "element") {
      long long n = 0;
      if (tok.size() != 3 || !parse_int(tok[2], n) || n < 0)
        throw IoError(at() + "bad element line (element <name> <count>)");
      elements.push_back({std::string(tok[1]), n, {}, lines.line()});
    } else if (tok[0] == "property") {
      if (elements.empty()) throw IoError(at() + "property before any element");
      PlyProperty prop;
      if (tok.size() == 5 && tok[1] == "list") {
        prop.is_list = true;
        if (!ply_type(tok[2], prop.count_type) || !ply_type(tok[3], prop.type))
          throw IoError(at() + "unknown type in list property " + quoted(tok[4]));
        if (!ply_is_integer(prop.count_type))
          throw IoError(at() + "list property " + quoted(tok[4]) + " has a non-integer count type");
        prop.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        if (!ply_type(tok[1], prop.type))
          throw IoError(at() + "unknown type " + quoted(tok[1]) + " of property " + quoted(tok[2]));
        prop.name = std::string(tok[2]);
      } else {
        throw IoError(at() + "bad property line");
      }
      elements.back().props.push_back(prop);
    } else {
      throw IoError(at() + "unknown PLY header keyword " + quoted(tok[0]));
    }
  }
  if (!ended) throw IoError(path + ": truncated PLY header (no 'end_header')");
  if (format < 0) throw IoError(path + ": PLY header has no 'format' line");

  // Find the vertex and face elements and the properties we use.
  const PlyElement* ve = nullptr;
  const PlyElement* fe = nullptr;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex" && !ve) ve = &e;
    if (e.name == "face" && !fe) fe = &e;
  }
  if (!ve) throw IoError(path + ": PLY header has no 'vertex' element");
  if (!fe) throw IoError(path + ": PLY header has no 'face' element (a point cloud is not a mesh)");
  auto find = [](const PlyElement& e, std::initializer_list<const char*> names) {
    for (const char* n : names)
      for (size_t i = 0; i < e.props.size(); ++i)
        if (e.props[i].name == n) return static_cast<int>(i);
    return -1;
  };
  int xyz[3] = {find(*ve, {"x"}), find(*ve, {"y"}), find(*ve, {"z"})};
  for (int k = 0; k < 3; ++k)
    if (xyz[k] < 0 || ve->props[xyz[k]].is_list)
      throw IoError(path + ":" + std::to_string(ve->line) +
                    ": element 'vertex' has no scalar property '" + std::string(1, "xyz"[k]) + "'");
  int uv[2] = {find(*ve, {"u", "s", "texture_u", "texture_s"}),
               find(*ve, {"v", "t", "texture_v", "texture_t"})};
  const bool has_uv =
      uv[0] >= 0 && uv[1] >= 0 && !ve->props[uv[0]].is_list && !ve->props[uv[1]].is_list;
  const int vi = find(*fe, {"vertex_indices", "vertex_index"});
  if (vi < 0 || !fe->props[vi].is_list)
    throw IoError(path + ":" + std::to_string(fe->line) +
                  ": element 'face' has no list property 'vertex_indices' or 'vertex_index'");
  if (ve->count > kMaxCount || fe->count > kMaxCount)
    throw IoError(path + ": element count too large (vertex " + std::to_string(ve->count) +
                  ", face " + std::to_string(fe->count) + ")");

  Parsed p;
  p.format = format == 0   ? "PLY ascii"
             : format == 1 ? "PLY binary_little_endian"
                           : "PLY binary_big_endian";
  PlySource src(path, buf, lines.pos(), lines.line() + 1, format);
  const long long nv = ve->count;
  bool vertices_read = false;
  std::vector<int> ids, tc;
  for (const PlyElement& e : elements) {
    // Least bytes one instance takes: a count check before anything is reserved.
    size_t min_bytes = 0;
    for (const PlyProperty& q : e.props)
      min_bytes += src.ascii() ? 2 : ply_size(q.is_list ? q.count_type : q.type);
    if (!src.ascii() && min_bytes > 0 &&
        static_cast<unsigned long long>(e.count) > src.remaining() / min_bytes)
      throw IoError(path + ": element '" + e.name + "' count " + std::to_string(e.count) +
                    " exceeds the data: at most " + std::to_string(src.remaining() / min_bytes) +
                    " fit in the rest of the file");
    const bool is_vertex = &e == ve, is_face = &e == fe;
    if (e.props.empty()) continue;  // an element without properties takes no data
    if (is_vertex) {
      p.V.reserve(capped(e.count, src.remaining(), min_bytes));
      if (src.ascii()) p.vertex_line.reserve(capped(e.count, src.remaining(), min_bytes));
    }
    if (is_face) {
      if (!vertices_read) throw IoError(path + ": element 'face' comes before element 'vertex'");
      p.F.reserve(capped(e.count, src.remaining(), min_bytes));
    }
    for (long long i = 0; i < e.count; ++i) {
      src.begin_item();
      const int item_line = src.ascii() ? src.line() : 0;
      auto where_prop = [&](const PlyProperty& q) {
        return src.at() + "element '" + e.name + "' " + std::to_string(i) + ", property '" +
               q.name + "'";
      };
      double vals[3] = {0, 0, 0}, tvals[2] = {0, 0};
      for (size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& q = e.props[k];
        if (!q.is_list) {
          const double v = src.scalar(q.type, where_prop(q));
          for (int c = 0; c < 3; ++c)
            if (is_vertex && static_cast<int>(k) == xyz[c]) vals[c] = v;
          if (is_vertex && has_uv && static_cast<int>(k) == uv[0]) tvals[0] = v;
          if (is_vertex && has_uv && static_cast<int>(k) == uv[1]) tvals[1] = v;
          continue;
        }
        const long long n = src.integer(q.count_type, where_prop(q) + " (list count)");
        if (n < 0 || (!src.ascii() &&
                      static_cast<unsigned long long>(n) * ply_size(q.type) > src.remaining()))
          throw IoError(where_prop(q) + ": list count " + std::to_string(n) +
                        (n < 0 ? " is negative"
                               : " needs " + std::to_string(n * ply_size(q.type)) +
                                     " bytes but only " + std::to_string(src.remaining()) +
                                     " remain (truncated file?)"));
        if (is_face && static_cast<int>(k) == vi) {
          ids.clear();
          for (long long c = 0; c < n; ++c) {
            const long long id = src.integer(q.type, where_prop(q) + " item " + std::to_string(c));
            if (id < 0 || id >= nv)
              throw IoError(where_prop(q) + ": vertex index " + std::to_string(id) +
                            " out of range [0, " + std::to_string(nv) + ")");
            ids.push_back(static_cast<int>(id));
          }
        } else {
          for (long long c = 0; c < n; ++c) src.scalar(q.type, where_prop(q));
        }
      }
      if (is_vertex) {
        p.V.emplace_back(vals[0], vals[1], vals[2]);
        if (src.ascii()) p.vertex_line.push_back(item_line);
        if (has_uv) p.TC.emplace_back(tvals[0], tvals[1]);
      } else if (is_face) {
        auto where = [&]() { return src.at() + "face " + std::to_string(i) + " "; };
        if (has_uv) tc = ids;
        add_face(p, ids, tc, opt, item_line, where);
      }
    }
    if (is_vertex) vertices_read = true;
  }
  return p;
}

Parsed parse(const std::string& path, const MeshReadOptions& opt) {
  const std::string ext = lower_extension(path);
  if (ext != "off" && ext != "obj" && ext != "ply")
    throw IoError(path + ": unsupported mesh format '." + ext + "' (use .off, .obj or .ply)");
  const std::string buf = read_file(path);
  if (ext == "off") return read_off(path, buf, opt);
  if (ext == "obj") return read_obj(path, buf, opt);
  return read_ply(path, buf, opt);
}

// ---------------------------------------------------------------------------------------------
// Validation

class Namer {
 public:
  Namer(const Parsed& p) : p_(p) {}
  std::string vertex(int v) const {
    std::string s = "vertex " + std::to_string(v);
    if (v >= 0 && v < static_cast<int>(p_.vertex_line.size()))
      s += " (line " + std::to_string(p_.vertex_line[v]) + ")";
    return s;
  }
  std::string face_of_triangle(int t) const {
    const int f = p_.tri_source[t];
    std::string s = "face " + std::to_string(f);
    if (f < static_cast<int>(p_.face_line.size()))
      s += " (line " + std::to_string(p_.face_line[f]) + ")";
    return s;
  }
  // As face_of_triangle, saying which triangle of a split polygon is meant.
  std::string triangle(int t) const {
    if (p_.num_polygons_split == 0) return face_of_triangle(t);
    return "triangle " + std::to_string(t) + " (file " + face_of_triangle(t) + ")";
  }
  // How make_tri_mesh names what it refuses: in the file's terms, from the indices.
  ElementNames element_names() const {
    return {[this](int t) { return triangle(t); }, [this](int v) { return vertex(v); }};
  }

 private:
  const Parsed& p_;
};

}  // namespace

MeshData read_mesh_data(const std::string& path, const MeshReadOptions& options) {
  return to_mesh_data(parse(path, options));
}

TriMesh read_mesh(const std::string& path, const MeshReadOptions& options, MeshReport* report) {
  const Parsed p = parse(path, options);
  const Namer name(p);
  MeshReport rep;
  rep.format = p.format;
  rep.num_file_vertices = static_cast<int>(p.V.size());
  rep.num_file_faces = p.num_file_faces;
  rep.num_polygons_split = p.num_polygons_split;
  if (p.F.empty()) throw InvalidInput(path + ": the file has no faces");
  const int nv = static_cast<int>(p.V.size());
  const int nt = static_cast<int>(p.F.size());

  // Coordinates: every vertex, used or not.
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(p.V[v](k)))
        throw InvalidInput(path + ": " + name.vertex(v) + " has a non-finite coordinate " +
                           std::string(1, "xyz"[k]) + " = " + number(p.V[v](k)));

  // Face-local checks, named in file terms (the same area threshold as make_tri_mesh).
  Vec3 lo = p.V[0], hi = p.V[0];
  for (const Vec3& x : p.V) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double diag = (hi - lo).norm();
  const double min_area = 1e-14 * diag * diag;
  for (int t = 0; t < nt; ++t) {
    const Tri& f = p.F[t];
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0])
      throw InvalidInput(path + ": " + name.face_of_triangle(t) + " is degenerate: it repeats " +
                         name.vertex(f[0] == f[1] || f[0] == f[2] ? f[0] : f[1]));
    const double area = 0.5 * (p.V[f[1]] - p.V[f[0]]).cross(p.V[f[2]] - p.V[f[0]]).norm();
    if (!(area > min_area))
      throw InvalidInput(path + ": " + name.face_of_triangle(t) + " has zero area (" +
                         number(area) + ", vertices " + std::to_string(f[0]) + ", " +
                         std::to_string(f[1]) + ", " + std::to_string(f[2]) + ")");
  }

  MatXd V(nv, 3);
  for (int v = 0; v < nv; ++v) V.row(v) = p.V[v];
  MatXi F(nt, 3);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) F(t, k) = p.F[t][k];

  // Topology on the file's own numbering (unused vertices do not disturb make_tri_mesh).
  TriMesh full = make_tri_mesh(V, F, path, name.element_names());

  std::vector<int> used(nv, 0);
  for (const Tri& f : p.F)
    for (int v : f) used[v] = 1;
  const int unused = nv - static_cast<int>(std::count(used.begin(), used.end(), 1));
  if (unused > 0 && !options.remove_unused_vertices) {
    const int first = static_cast<int>(std::find(used.begin(), used.end(), 0) - used.begin());
    throw InvalidInput(path + ": " + name.vertex(first) + " is not used by any face (" +
                       std::to_string(unused) +
                       " unused vertices; MeshReadOptions::remove_unused_vertices removes them)");
  }
  rep.num_unused_vertices_removed = unused;

  // Components through shared edges.
  std::vector<int> comp(nt, -1);
  std::vector<int> sizes;
  {
    std::vector<int> stack;
    for (int s = 0; s < nt; ++s) {
      if (comp[s] >= 0) continue;
      const int c = static_cast<int>(sizes.size());
      sizes.push_back(0);
      comp[s] = c;
      stack.push_back(s);
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        ++sizes[c];
        for (int i = 0; i < 3; ++i) {
          const int g = full.TT(f, i);
          if (g >= 0 && comp[g] < 0) comp[g] = c, stack.push_back(g);
        }
      }
    }
  }
  rep.num_components = static_cast<int>(sizes.size());
  rep.component_sizes = sizes;
  std::vector<char> keep_face(nt, 1);
  if (sizes.size() > 1) {
    if (options.components == ComponentMode::kRefuse) {
      std::vector<int> sorted = sizes;
      std::sort(sorted.rbegin(), sorted.rend());
      std::string list;
      for (size_t i = 0; i < sorted.size() && i < 10; ++i)
        list += (i ? ", " : "") + std::to_string(sorted[i]);
      if (sorted.size() > 10) list += ", ...";
      const int other = static_cast<int>(
          std::find_if(comp.begin(), comp.end(), [](int c) { return c != 0; }) - comp.begin());
      throw InvalidInput(
          path + ": the mesh has " + std::to_string(sizes.size()) +
          " connected components (sizes in triangles: " + list + "); " +
          name.face_of_triangle(other) + " is the first face not connected to " +
          name.face_of_triangle(0) +
          " (ComponentMode::kKeepLargest keeps only the largest, kKeepAll keeps all)");
    }
    if (options.components == ComponentMode::kKeepLargest) {
      const int largest =
          static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
      for (int t = 0; t < nt; ++t) keep_face[t] = comp[t] == largest;
      rep.num_components_dropped = rep.num_components - 1;
      rep.num_faces_dropped = nt - sizes[largest];
    }
  }

  // Compact: kept faces, and the vertices they use, in file order.
  std::vector<int> new_id(nv, -1);
  std::vector<int> tri_keep;
  for (int t = 0; t < nt; ++t)
    if (keep_face[t]) tri_keep.push_back(t);
  std::vector<int> used_kept(nv, 0);
  for (int t : tri_keep)
    for (int v : p.F[t]) used_kept[v] = 1;
  int nk = 0;
  for (int v = 0; v < nv; ++v)
    if (used_kept[v]) new_id[v] = nk++;
  rep.num_vertices_dropped = nv - unused - nk;
  rep.vertex_source.resize(nk);
  for (int v = 0; v < nv; ++v)
    if (new_id[v] >= 0) rep.vertex_source(new_id[v]) = v;
  rep.face_source.resize(static_cast<int>(tri_keep.size()));
  for (size_t i = 0; i < tri_keep.size(); ++i) rep.face_source(i) = p.tri_source[tri_keep[i]];

  TriMesh result;
  if (nk == nv && static_cast<int>(tri_keep.size()) == nt) {
    result = std::move(full);
  } else {
    MatXd V2(nk, 3);
    for (int i = 0; i < nk; ++i) V2.row(i) = V.row(rep.vertex_source(i));
    MatXi F2(static_cast<int>(tri_keep.size()), 3);
    for (size_t i = 0; i < tri_keep.size(); ++i)
      for (int k = 0; k < 3; ++k) F2(i, k) = new_id[p.F[tri_keep[i]][k]];
    result = make_tri_mesh(V2, F2, path);
  }
  if (report) *report = std::move(rep);
  return result;
}

// ---------------------------------------------------------------------------------------------
// Writers

namespace {

void check_for_writing(const std::string& path, const MatXd& V, const MatXi& F, int max_cols) {
  if (V.cols() != 3 && V.cols() != 2)
    throw InvalidInput(path + ": vertex array must be #V x 3 (or #V x 2), got " +
                       std::to_string(V.rows()) + " x " + std::to_string(V.cols()));
  if (F.rows() > 0 && (F.cols() < 3 || F.cols() > max_cols))
    throw InvalidInput(path + ": face array must have 3 to " + std::to_string(max_cols) +
                       " columns, got " + std::to_string(F.cols()));
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < F.cols(); ++k)
      if (F(f, k) < 0 || F(f, k) >= V.rows())
        throw InvalidInput(path + ": face " + std::to_string(f) + " refers to vertex " +
                           std::to_string(F(f, k)) + ", out of range [0, " +
                           std::to_string(V.rows()) + ")");
}

// Writes through `body` into a buffer, then into `path` via write_file_atomically.
template <class Body>
void write_atomically(const std::string& path, const Body& body) {
  std::ostringstream out(std::ios::binary);
  body(out);
  write_file_atomically(path, out.str());
}

double z_of(const MatXd& V, int i) {
  return V.cols() > 2 ? V(i, 2) : 0.0;
}

void put_le(std::ostream& out, uint64_t bits, int bytes) {
  char b[8];
  for (int i = 0; i < bytes; ++i) b[i] = static_cast<char>((bits >> (8 * i)) & 0xff);
  out.write(b, bytes);
}

void put_double(std::ostream& out, double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, 8);
  put_le(out, bits, 8);
}

}  // namespace

void write_obj(const std::string& path, const MatXd& V, const MatXi& F, const MatXd& TC,
               const std::string& mtllib, const std::string& material) {
  check_for_writing(path, V, F, std::numeric_limits<int>::max());
  write_atomically(path, [&](std::ostream& out) {
    // Round-trip precision: a nearly collapsed triangle must keep its orientation.
    out.precision(std::numeric_limits<double>::max_digits10);
    if (!mtllib.empty()) out << "mtllib " << mtllib << "\n";
    for (int i = 0; i < V.rows(); ++i)
      out << "v " << V(i, 0) << ' ' << V(i, 1) << ' ' << z_of(V, i) << '\n';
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
  });
}

void write_off(const std::string& path, const MatXd& V, const MatXi& F) {
  check_for_writing(path, V, F, std::numeric_limits<int>::max());
  write_atomically(path, [&](std::ostream& out) {
    out.precision(std::numeric_limits<double>::max_digits10);
    out << "OFF\n" << V.rows() << ' ' << F.rows() << " 0\n";
    for (int i = 0; i < V.rows(); ++i)
      out << V(i, 0) << ' ' << V(i, 1) << ' ' << z_of(V, i) << '\n';
    for (int f = 0; f < F.rows(); ++f) {
      out << F.cols();
      for (int k = 0; k < F.cols(); ++k) out << ' ' << F(f, k);
      out << '\n';
    }
  });
}

void write_ply(const std::string& path, const MatXd& V, const MatXi& F, const MatXd& TC) {
  check_for_writing(path, V, F, 255);
  const bool tc = TC.size() > 0;
  if (tc && (TC.rows() != V.rows() || TC.cols() != 2))
    throw InvalidInput(path + ": texture coordinates must be #V x 2 (" + std::to_string(V.rows()) +
                       " x 2), got " + std::to_string(TC.rows()) + " x " +
                       std::to_string(TC.cols()));
  write_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment written by framefield\n";
    out << "element vertex " << V.rows() << "\n";
    out << "property double x\nproperty double y\nproperty double z\n";
    if (tc) out << "property double u\nproperty double v\n";
    out << "element face " << F.rows() << "\n";
    out << "property list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < V.rows(); ++i) {
      put_double(out, V(i, 0));
      put_double(out, V(i, 1));
      put_double(out, z_of(V, i));
      if (tc) {
        put_double(out, TC(i, 0));
        put_double(out, TC(i, 1));
      }
    }
    for (int f = 0; f < F.rows(); ++f) {
      put_le(out, static_cast<uint64_t>(F.cols()), 1);
      for (int k = 0; k < F.cols(); ++k) put_le(out, static_cast<uint32_t>(F(f, k)), 4);
    }
  });
}

}  // namespace framefield
