#pragma once
// What every harness shares: the readers under test take file names, so each input is
// written to a file private to the fuzzing process, with the extension that picks the
// format. Only framefield errors are expected; anything else escapes and libFuzzer
// reports it (a crash, a sanitizer report, another exception, a timeout, memory).

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace framefield::fuzz {

/// Writes `data` to a per-process file ending in `extension` and returns its name.
inline std::string input_file(const char* extension, const uint8_t* data, size_t size) {
  static const std::string dir = [] {
    const char* d = std::getenv("FUZZ_TMPDIR");
    return std::string(d && *d ? d : "/tmp");
  }();
  const std::string path = dir + "/framefield_fuzz_" + std::to_string(getpid()) + extension;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace framefield::fuzz
