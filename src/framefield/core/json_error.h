#pragma once
/// \file json_error.h
/// Where and why a JSON text fails to parse, in one line for an error message; shared by the
/// readers of JSON files (the 2D constraints, warp2d/constraints.h, and the surface
/// constraints, field/constraint_sources.h), which throw InvalidInput("<file>: " + this).

#include <string>

namespace framefield {

/// For a text that is not valid JSON: "malformed JSON at line L, column C (in <path>): <reason>",
/// where <path> names the value being read (e.g. "constraints[2].scale[0]") and is left out
/// at the top level; for a number out of the double range (1e999): "<path>: must be finite
/// (got 1e999 at line L, column C, out of range)". Lines and columns count from 1.
/// For a valid text, "malformed JSON at line 1, column 1: cannot parse" (callers only ask
/// after a parse failed).
std::string describe_json_error(const std::string& text);

}  // namespace framefield
