#pragma once
/// \file atomic_file.h
/// Writing a file so that readers never see it half-written.

#include <string>

namespace framefield {

/// Writes `bytes` to `path + ".part"` and renames it to `path`; on failure the
/// temporary file is removed and `path` is left as it was.
/// \throw IoError naming the file.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace framefield
