#pragma once
/// \file batch.h
/// framewarp over many images: output names from patterns, the plan checked before anything
/// runs (no two inputs writing one file), and the jobs run on a pool of threads with at most
/// one image per thread in flight, failures reported by name.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace framefield::app {

/// True if `pattern` holds one of the fields {stem}, {name}, {dir}, {index}.
bool has_fields(const std::string& pattern);

/// `pattern` with its fields filled in for `input`, the `index`-th input (from 0):
/// {stem} the file name without its last extension, {name} the file name, {dir} the
/// folder ("." if none), {index} the index (from 0). "{{" and "}}" stand for braces.
/// \throw InvalidInput naming `flag` for an unknown field or an unclosed brace.
std::string expand_fields(const std::string& pattern, const std::string& input, std::size_t index,
                          const std::string& flag);

/// The paths of a list file, one a line; blank lines and lines starting with '#' are skipped,
/// surrounding spaces and a trailing '\r' removed. \throw IoError naming the file if it cannot
/// be read, or holds no path.
std::vector<std::string> read_list(const std::string& path);

/// One image's files: the input, and every output with the flag that names it.
struct BatchItem {
  std::string input;
  std::vector<std::pair<std::string, std::string>> outputs;  ///< (flag, path)
};

/// Refuses a plan in which two images write the same file, or an image's output is some
/// image's input (the same path, symbolic links resolved as far as they exist).
/// \throw InvalidInput naming both inputs, the flag and the file.
void check_plan(const std::vector<BatchItem>& items);

struct BatchOptions {
  int jobs = 1;             ///< threads, one image each
  bool keep_going = false;  ///< go on after a failure (else: finish what runs, start nothing)
  bool progress = false;    ///< a progress line on stderr (a terminal)
  bool quiet = false;       ///< no summary
  const char* app = "framewarp";
};

struct BatchSummary {
  std::size_t done = 0, failed = 0, skipped = 0;
  int exit_code = 0;  ///< 0, or the exit code of the failure that stopped the batch (2 with
                      ///< keep_going)
  double seconds = 0.0;
};

/// Runs `job(i)` for i in [0, count) on options.jobs threads; `job` returns 0 on success,
/// -1 for a skipped image, or throws (mapped to exit codes as main_guarded does, one line
/// "<app>: '<input>': <message>" on stderr). Without keep_going, the first failure stops the
/// batch: the jobs already running finish, none starts, and the images done are named.
BatchSummary run_batch(const std::vector<BatchItem>& items,
                       const std::function<int(std::size_t)>& job, const BatchOptions& options);

}  // namespace framefield::app
