#pragma once
// What the framequad tests share: the bundled meshes, running framequad, reading --stats.

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "app_runner.h"

namespace framefield::test {

inline const std::string kMeshes = std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes";

/// Runs framequad with `args` (see run_app).
inline Outcome framequad(const std::string& args) { return run_app("framequad", args); }

/// The JSON file `path` (a --stats output).
inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace framefield::test
