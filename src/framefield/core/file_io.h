#pragma once
/// \file file_io.h
/// Reading a whole file, and writing one so that readers never see it half-written.

#include <string>

namespace framefield {

/// The whole content of `path`. \param what names the file in messages
/// ("<path>: cannot open <what>").
/// \throw IoError naming the file if it cannot be opened or read.
std::string read_file(const std::string& path, const std::string& what);

/// A name for a temporary file beside `path` (same folder, so that renaming it onto
/// `path` is atomic): hidden, unique to this process and call, and ending in `path`'s
/// extension, so that writers which choose the format by extension choose the same one:
/// "dir/name.png" -> "dir/.name.tmp-<pid>-<n>.png".
std::string temporary_sibling(const std::string& path);

/// Writes `bytes` to a temporary sibling of `path` and renames it to `path`; on failure
/// the temporary file is removed and `path` is left as it was.
/// \throw IoError naming the file.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace framefield
