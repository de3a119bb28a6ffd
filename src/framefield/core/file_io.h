#pragma once
/// \file file_io.h
/// Reading a whole file, and writing one so that readers never see it half-written.

#include <string>

namespace framefield {

/// The whole content of `path`. \param what names the file in messages
/// ("<path>: cannot open <what>").
/// \throw IoError naming the file if it cannot be opened or read.
std::string read_file(const std::string& path, const std::string& what);

/// Writes `bytes` to `path + ".part"` and renames it to `path`; on failure the
/// temporary file is removed and `path` is left as it was.
/// \throw IoError naming the file.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace framefield
