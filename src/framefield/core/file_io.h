#pragma once
/// \file file_io.h
/// Reading a whole file, and writing one so that readers never see it half-written.
///
/// Every write in the library goes through write_file_atomically() or, for writers that
/// must open the file themselves (libpng, OpenImageIO), through a StagedFile: the data
/// goes to a temporary file beside the target, which is flushed to disk and renamed onto
/// the target; if anything fails the temporary file is removed and the target is left as
/// it was.

#include <string>

namespace framefield {

/// The whole content of `path` (binary; works for pipes and other unseekable files too).
/// \param what names the file in messages: "<path>: cannot open <what> (<reason>)".
/// \throw IoError naming the file if it cannot be opened or read.
std::string read_file(const std::string& path, const std::string& what);

/// A name for a temporary file beside `path` (same folder, so that renaming it onto
/// `path` is atomic): hidden, unique to this process and call, and ending in `path`'s
/// extension, so that writers which choose the format by extension choose the same one:
/// "dir/name.png" -> "dir/.name.tmp-<pid>-<n>.png".
std::string temporary_sibling(const std::string& path);

/// A temporary sibling of `target` for a writer to fill, then commit() onto `target`.
/// Destroyed without commit() (an error, an exception), it removes the temporary file.
/// Typical use: `StagedFile staged(path); write_somehow(staged.path()); staged.commit();`
class StagedFile {
 public:
  /// Picks the temporary name (temporary_sibling(target)); creates nothing.
  explicit StagedFile(std::string target);
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~StagedFile();

  /// Where the writer writes.
  const std::string& path() const { return temp_; }
  /// The file commit() replaces.
  const std::string& target() const { return target_; }

  /// Flushes the temporary file to disk and renames it onto target().
  /// \throw IoError "<target>: ..." if it is missing or cannot be flushed or renamed; the
  ///   temporary file is removed and the target left as it was.
  void commit();
  /// Removes the temporary file now (no-op if it does not exist or was committed).
  void discard() noexcept;

 private:
  std::string target_, temp_;
  bool committed_ = false;
};

/// Writes `bytes` to a temporary sibling of `path`, flushes it to disk and renames it to
/// `path`; on failure the temporary file is removed and `path` is left as it was.
/// \throw IoError naming the file.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace framefield
