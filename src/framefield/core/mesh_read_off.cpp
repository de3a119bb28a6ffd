// The OFF reader: ASCII with the ST/C/N prefixes, and the big-endian binary variant
// (mesh_io.h documents what is accepted).
#include <algorithm>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "framefield/core/detail/mesh_parse.h"

namespace framefield::detail {
namespace {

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
    if (has_n) p.N.emplace_back(x[3], x[4], x[5]);
    if (has_c) {
      const int c0 = has_n ? 6 : 3;
      p.C.emplace_back(x[c0], x[c0 + 1], x[c0 + 2], x[c0 + 3]);
      p.colour_channels = 4;
    }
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
    if (has_n) p.face_n.push_back(ids);
  }
  return p;
}

}  // namespace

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
    const size_t need = 3 + (has_n ? 3 : 0) + (has_st ? 2 : 0);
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
    if (has_n) {
      Vec3 n;
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tok[3 + k], n(k)))
          throw IoError(at() + "vertex " + std::to_string(i) + ": bad normal " + quoted(tok[3 + k]));
      p.N.push_back(n);
    }
    if (has_c) {
      // r g b [a] between the normal and the texture coordinate: integers are 0..255.
      const size_t first_c = 3 + (has_n ? 3 : 0), end_c = tok.size() - (has_st ? 2 : 0);
      const size_t nc = end_c - first_c;
      if (nc != 3 && nc != 4)
        throw IoError(at() + "vertex " + std::to_string(i) + " has " + std::to_string(nc) +
                      " colour numbers (COFF needs r g b or r g b a)");
      Eigen::Vector4d c(0, 0, 0, 1);
      bool integers = true;
      for (size_t k = 0; k < nc; ++k) {
        long long v = 0;
        integers = integers && parse_int(tok[first_c + k], v);
        if (!parse_double(tok[first_c + k], c(static_cast<int>(k))))
          throw IoError(at() + "vertex " + std::to_string(i) + ": bad colour " +
                        quoted(tok[first_c + k]));
      }
      if (integers) c.head(static_cast<int>(nc)) /= 255.0;
      p.C.push_back(c);
      p.colour_channels = std::max(p.colour_channels, static_cast<int>(nc));
    }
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
    if (has_n) p.face_n.push_back(ids);
  }
  return p;
}

}  // namespace framefield::detail
