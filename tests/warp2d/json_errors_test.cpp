// Both JSON readers of the library, the 2D constraints (warp2d/constraints.h) and the surface
// constraints (field/constraint_sources.h), answer the same malformed documents with the same
// error: InvalidInput naming the file, where the text breaks and, for a number out of range,
// the field being read (core/json_error.h).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/json_error.h"
#include "framefield/core/primitives.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/warp2d/constraints.h"

using namespace framefield;

namespace {

struct Malformed {
  std::string text;
  std::vector<std::string> expected;  ///< parts of the message after "<file>: "
};

// Texts that are not JSON, each with where it breaks.
const std::vector<Malformed>& malformed_texts() {
  static const std::vector<Malformed> cases = {
      {"", {"malformed JSON at line 1, column 1"}},
      {"{\"version\": 1,", {"malformed JSON at line 1"}},
      {"{\"version\": 1,\n \"x\": [1, 2,\n  ]}",
       {"malformed JSON at line 3, column 3 (in x[2])", "unexpected ']'"}},
      {"{\"version\": 1} trailing",
       {"malformed JSON at line 1, column 18", "expected end of input"}},
      {"{\"version\": 1, \"a\": [NaN]}", {"malformed JSON at line 1, column 22 (in a[0])"}},
      {"{\"version\": 1, \"a\": [1, \"unterminated]}", {"(in a[1])", "missing closing quote"}},
      {"{\"version\": 1, 'single': 2}", {"malformed JSON at line 1, column 16"}},
      {"\x7f\x45\x4c\x46", {"malformed JSON at line 1, column 1"}},
  };
  return cases;
}

template <class Parse>
void expect_located(Parse&& parse, const std::string& file, const Malformed& c) {
  try {
    parse(c.text);
    ADD_FAILURE() << "no exception for " << c.text;
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(file + ": ", 0), 0u) << what;
    for (const std::string& part : c.expected)
      EXPECT_NE(what.find(part), std::string::npos)
          << "message: " << what << "\nexpected to contain: " << part;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not InvalidInput for " << c.text << ": " << e.what();
  }
}

TEST(JsonErrors, BothReadersThrowInvalidInputNamingFileAndPlace) {
  const TriMesh mesh = make_grid(2, 2);
  auto parse_2d = [](const std::string& t) { parse_constraints(t, "plane.json", 100.0, 80.0); };
  auto parse_3d = [&](const std::string& t) { parse_face_constraints_json(t, mesh, "surf.json"); };
  for (const Malformed& c : malformed_texts()) {
    SCOPED_TRACE(c.text);
    expect_located(parse_2d, "plane.json", c);
    expect_located(parse_3d, "surf.json", c);
    // The message after the file name is the same for both.
    EXPECT_EQ(describe_json_error(c.text).rfind("malformed JSON at line ", 0), 0u);
  }
}

TEST(JsonErrors, NumberOutOfRangeNamesItemAndField) {
  const TriMesh mesh = make_grid(2, 2);
  const Malformed in_2d{R"({"version": 1, "constraints": [{"point": [1, 2], "radius": 1e999}]})",
                        {"constraints[0].radius: must be finite (got 1e999 at line 1"}};
  expect_located([](const std::string& t) { parse_constraints(t, "plane.json", 100.0, 80.0); },
                 "plane.json", in_2d);
  const Malformed in_3d{R"({"version": 1, "faces": [{"face": 0, "u": [1, -1e999, 0]}]})",
                        {"faces[0].u[1]: must be finite (got -1e999 at line 1"}};
  expect_located([&](const std::string& t) { parse_face_constraints_json(t, mesh, "surf.json"); },
                 "surf.json", in_3d);
}

}  // namespace
