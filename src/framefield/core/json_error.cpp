// Locating a JSON parse error (core/json_error.h): a SAX pass keeps the path of the value
// being read, so that the message names the field, and counts lines and columns.

#include "framefield/core/json_error.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

namespace framefield {
namespace {

using Json = nlohmann::json;

// Finds where and why a JSON text fails to parse: "malformed JSON at line L,
// column C (in <path>): <reason>". A SAX pass keeps the path of the value being
// read, so that a number overflow (1e999) names its field.
class JsonErrorLocator : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(string_t& k) override {
    frames_.back().key = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    position_ = position;
    overflow_ = ex.id == 406;  // a number literal out of the double range
    token_ = last_token;
    reason_ = ex.what();
    const size_t colon = reason_.find(": ");
    const size_t bracket = reason_.find("] ");
    if (reason_.rfind("[json.exception.parse_error", 0) == 0 && colon != std::string::npos)
      reason_ = reason_.substr(colon + 2);
    else if (bracket != std::string::npos)
      reason_ = reason_.substr(bracket + 2);
    path_ = path();
    return false;
  }

  size_t position() const { return position_; }
  const std::string& reason() const { return reason_; }
  const std::string& error_path() const { return path_; }
  bool overflow() const { return overflow_; }
  const std::string& token() const { return token_; }

 private:
  struct Frame {
    bool array = false;
    size_t index = 0;
    std::string key;
  };
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool open(bool array) {
    frames_.push_back({array, 0, ""});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return value();
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.array)
        p += "[" + std::to_string(f.index) + "]";
      else if (!f.key.empty())
        p += (p.empty() ? "" : ".") + f.key;
    }
    return p;
  }

  std::vector<Frame> frames_;
  size_t position_ = 0;
  std::string reason_ = "cannot parse";
  std::string path_;
  bool overflow_ = false;
  std::string token_;
};

}  // namespace

std::string describe_json_error(const std::string& text) {
  JsonErrorLocator locator;
  Json::sax_parse(text, &locator);
  // `position` counts the characters read; the offending one is the last of them.
  const size_t end = std::min(locator.position() > 0 ? locator.position() - 1 : 0, text.size());
  size_t line = 1, column = 1;
  for (size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  const std::string at = "line " + std::to_string(line) + ", column " + std::to_string(column);
  if (locator.overflow())
    return (locator.error_path().empty() ? "number" : locator.error_path()) +
           ": must be finite (got " + locator.token() + " at " + at + ", out of range)";
  std::string where = "malformed JSON at " + at;
  if (!locator.error_path().empty()) where += " (in " + locator.error_path() + ")";
  return where + ": " + locator.reason();
}

}  // namespace framefield
