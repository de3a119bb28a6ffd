#include "framefield/core/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <utility>

#include "framefield/core/error.h"

namespace framefield {
namespace {

std::string reason(int err) {
  return std::strerror(err);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// Flushes the file's data to disk (not its folder: the rename's durability is the file
// system's business). Returns 0 or the errno.
int sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // Some file systems (pipes, some FUSE mounts) cannot sync: nothing more can be done there.
  return rc == 0 || err == EINVAL || err == EROFS ? 0 : err;
}

}  // namespace

std::string read_file(const std::string& path, const std::string& what) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw IoError(path + ": cannot open " + what + " (" + reason(errno) + ")");
  std::string text;
  struct stat st {};
  if (::fstat(::fileno(f.get()), &st) == 0) {
    if (S_ISDIR(st.st_mode))
      throw IoError(path + ": cannot read " + what + " (" + reason(EISDIR) + ")");
    // Size it once when the file tells its size; grow as needed otherwise (pipes, /proc).
    if (S_ISREG(st.st_mode) && st.st_size > 0) text.reserve(static_cast<size_t>(st.st_size));
  }
  char chunk[1 << 16];
  for (;;) {
    const size_t got = std::fread(chunk, 1, sizeof chunk, f.get());
    text.append(chunk, got);
    if (got < sizeof chunk) break;
  }
  if (std::ferror(f.get()))
    throw IoError(path + ": cannot read " + what + " (" + reason(errno) + ")");
  return text;
}

std::string temporary_sibling(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.find_last_of('.');
  const bool has_ext = dot != std::string::npos && dot > 0;
  const std::string stem = has_ext ? name.substr(0, dot) : name;
  const std::string ext = has_ext ? name.substr(dot) : "";
  return dir + "." + stem + ".tmp-" + std::to_string(::getpid()) + "-" +
         std::to_string(counter.fetch_add(1)) + ext;
}

StagedFile::StagedFile(std::string target)
    : target_(std::move(target)), temp_(temporary_sibling(target_)) {}

StagedFile::~StagedFile() {
  discard();
}

void StagedFile::discard() noexcept {
  if (!committed_) std::remove(temp_.c_str());
}

void StagedFile::commit() {
  if (committed_) return;
  if (const int err = sync_file(temp_)) {
    discard();
    throw IoError(target_ + ": write failed (" + reason(err) + ")");
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    discard();
    throw IoError(target_ + ": cannot move the temporary file into place (" + reason(err) + ")");
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  StagedFile staged(path);
  File f(std::fopen(staged.path().c_str(), "wb"));
  if (!f) throw IoError(path + ": cannot open for writing (" + reason(errno) + ")");
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f.get()) == bytes.size();
  const int write_errno = errno;
  if (std::fclose(f.release()) != 0 || !written) {
    const int err = written ? errno : write_errno;
    throw IoError(path + ": write failed (" + reason(err) + ")");
  }
  staged.commit();
}

}  // namespace framefield
