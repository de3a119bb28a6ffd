#pragma once
// Checks shared by the tests of the options structs' validate(): which field an
// InvalidOption names.

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "framefield/core/error.h"

namespace framefield::test {

/// The field named by the InvalidOption that `fn` throws, or "(none)"; also checks that
/// the message names it as "options.<field>".
inline std::string refused_field(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InvalidOption& e) {
    EXPECT_NE(std::string(e.what()).find("options." + e.field()), std::string::npos) << e.what();
    return e.field();
  }
  return "(none)";
}

/// Sets a field of a copy of `base` with `set`, validates it, and returns the refused field.
template <class Options, class Set>
std::string refused(const Options& base, Set&& set) {
  Options o = base;
  set(o);
  return refused_field([&] { o.validate(); });
}

}  // namespace framefield::test
