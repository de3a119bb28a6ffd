// The PLY reader: header, then ASCII or binary (either endianness) elements
// (mesh_io.h documents what is accepted).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "framefield/core/detail/mesh_parse.h"

namespace framefield::detail {
namespace {

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

bool ply_type(std::string_view s, PlyType& t) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const auto& n : kNames)
    if (s == n.first) {
      t = n.second;
      return true;
    }
  return false;
}

int ply_size(PlyType t) {
  switch (t) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 1;
}

bool ply_is_integer(PlyType t) {
  return t != PlyType::float32 && t != PlyType::float64;
}

double ply_binary_value(ByteReader& r, PlyType t) {
  const uint64_t v = r.raw(ply_size(t));
  switch (t) {
    case PlyType::int8:
      return static_cast<int8_t>(v);
    case PlyType::uint8:
      return static_cast<uint8_t>(v);
    case PlyType::int16:
      return static_cast<int16_t>(v);
    case PlyType::uint16:
      return static_cast<uint16_t>(v);
    case PlyType::int32:
      return static_cast<int32_t>(v);
    case PlyType::uint32:
      return static_cast<uint32_t>(v);
    case PlyType::float32: {
      const auto bits = static_cast<uint32_t>(v);
      float f;
      std::memcpy(&f, &bits, 4);
      return f;
    }
    case PlyType::float64: {
      double d;
      std::memcpy(&d, &v, 8);
      return d;
    }
  }
  return 0.0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // item type for lists
  bool is_list = false;
  PlyType count_type = PlyType::uint8;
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

}  // namespace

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
  int nxyz[3] = {find(*ve, {"nx"}), find(*ve, {"ny"}), find(*ve, {"nz"})};
  const bool has_n = nxyz[0] >= 0 && nxyz[1] >= 0 && nxyz[2] >= 0 && !ve->props[nxyz[0]].is_list &&
                     !ve->props[nxyz[1]].is_list && !ve->props[nxyz[2]].is_list;
  int rgba[4] = {find(*ve, {"red", "diffuse_red"}), find(*ve, {"green", "diffuse_green"}),
                 find(*ve, {"blue", "diffuse_blue"}), find(*ve, {"alpha", "diffuse_alpha"})};
  const bool has_c = rgba[0] >= 0 && rgba[1] >= 0 && rgba[2] >= 0 && !ve->props[rgba[0]].is_list &&
                     !ve->props[rgba[1]].is_list && !ve->props[rgba[2]].is_list;
  if (rgba[3] >= 0 && ve->props[rgba[3]].is_list) rgba[3] = -1;
  // Integer colours are divided by their type's maximum (255 for uchar).
  auto colour_scale = [&](int k) {
    switch (ve->props[rgba[k]].type) {
      case PlyType::int8: return 1.0 / 127.0;
      case PlyType::uint8: return 1.0 / 255.0;
      case PlyType::int16: return 1.0 / 32767.0;
      case PlyType::uint16: return 1.0 / 65535.0;
      case PlyType::int32: return 1.0 / 2147483647.0;
      case PlyType::uint32: return 1.0 / 4294967295.0;
      default: return 1.0;
    }
  };
  const int vi = find(*fe, {"vertex_indices", "vertex_index"});
  if (vi < 0 || !fe->props[vi].is_list)
    throw IoError(path + ":" + std::to_string(fe->line) +
                  ": element 'face' has no list property 'vertex_indices' or 'vertex_index'");
  if (ve->count > kMaxCount || fe->count > kMaxCount)
    throw IoError(path + ": element count too large (vertex " + std::to_string(ve->count) +
                  ", face " + std::to_string(fe->count) + ")");

  Parsed p;
  p.colour_channels = has_c ? (rgba[3] >= 0 ? 4 : 3) : 0;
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
      double vals[3] = {0, 0, 0}, tvals[2] = {0, 0}, nvals[3] = {0, 0, 0}, cvals[4] = {0, 0, 0, 1};
      for (size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& q = e.props[k];
        if (!q.is_list) {
          const double v = src.scalar(q.type, where_prop(q));
          for (int c = 0; c < 3; ++c)
            if (is_vertex && static_cast<int>(k) == xyz[c]) vals[c] = v;
          if (is_vertex && has_uv && static_cast<int>(k) == uv[0]) tvals[0] = v;
          if (is_vertex && has_uv && static_cast<int>(k) == uv[1]) tvals[1] = v;
          for (int c = 0; c < 3 && is_vertex && has_n; ++c)
            if (static_cast<int>(k) == nxyz[c]) nvals[c] = v;
          for (int c = 0; c < 4 && is_vertex && has_c; ++c)
            if (static_cast<int>(k) == rgba[c]) cvals[c] = v * colour_scale(c);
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
        if (has_n) p.N.emplace_back(nvals[0], nvals[1], nvals[2]);
        if (has_c) p.C.emplace_back(cvals[0], cvals[1], cvals[2], cvals[3]);
      } else if (is_face) {
        auto where = [&]() { return src.at() + "face " + std::to_string(i) + " "; };
        if (has_uv) tc = ids;
        add_face(p, ids, tc, opt, item_line, where);
        if (has_n) p.face_n.push_back(ids);
      }
    }
    if (is_vertex) vertices_read = true;
  }
  return p;
}

}  // namespace framefield::detail
