#pragma once
/// \file output_files.h
/// The files a command line writes: every one checked before any work is done, written
/// to a hidden staging folder beside its target, and all moved into place together at
/// the end. A run that fails leaves no output at all (and an older file of the same name
/// as it was); no output may replace an input or another output.

#include <unistd.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "framefield/core/error.h"

namespace framefield::app {

class OutputFiles {
 public:
  /// `app` names the staging folders (".<app>-XXXXXX").
  explicit OutputFiles(std::string app) : app_(std::move(app)) {}
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  /// Removes the staging folders with whatever was not committed.
  ~OutputFiles() { discard(); }

  /// An input file that no output may replace; `what` names it in messages
  /// ("the input image", "-c").
  void add_input(const std::string& what, const std::string& path) {
    inputs_.push_back({what, path, key_of(path)});
  }

  /// Declares an output given as `what` ("-o", "the .mtl of --mesh-out"); `check(path)`
  /// (e.g. a format check) runs too. Tries to create a staging folder beside it.
  /// \throw IoError "<what> '<path>': ..." if its folder is missing or cannot be written,
  ///   the path is a folder, it is an input or an output declared before, or `check` fails.
  template <class Check>
  void add(const std::string& what, const std::string& path, Check&& check) {
    namespace fs = std::filesystem;
    const auto fail = [&](const std::string& why) {
      return IoError(what + " '" + path + "'" + (why.rfind("is ", 0) == 0 ? " " : ": ") + why);
    };
    if (path.empty()) throw fail("the name is empty");
    const fs::path dir = folder_of(path);
    std::error_code ec;
    if (!fs::exists(dir, ec)) throw fail("the folder '" + dir.string() + "' does not exist");
    if (!fs::is_directory(dir, ec)) throw fail("'" + dir.string() + "' is not a folder");
    if (fs::is_directory(path, ec)) throw fail("is a folder");
    const std::string key = key_of(path);
    for (const Entry& in : inputs_)
      if (same_file(key, path, in)) throw fail("is " + in.what + " '" + in.path + "'");
    for (const Entry& out : outputs_)
      if (same_file(key, path, out)) throw fail("is also " + out.what + " '" + out.path + "'");
    // The real test of writability (permissions, read-only file systems, root): make and
    // remove a staging folder there.
    const std::string probe = make_staging(dir);
    if (probe.empty()) throw fail("the folder '" + dir.string() + "' cannot be written");
    fs::remove(probe, ec);
    try {
      check(path);
    } catch (const std::exception& e) {
      throw IoError(what + ": " + e.what());
    }
    outputs_.push_back({what, path, key});
  }
  void add(const std::string& what, const std::string& path) {
    add(what, path, [](const std::string&) {});
  }

  /// Runs `write(staged)` with `staged` the place of the declared output `path` in its
  /// staging folder (same file name, so names derived from it, such as an OBJ's .mtl, are
  /// staged beside it). Errors are rethrown as the same kind, naming `what` and `path`
  /// rather than the staging folder.
  template <class Write>
  void write(const std::string& path, Write&& write) {
    const Entry& out = find(path);
    const std::string staged = staged_path(out.path);
    const auto fix = [&](std::string message) {
      for (auto at = message.find(staged); at != std::string::npos; at = message.find(staged))
        message.replace(at, staged.size(), out.path);
      return out.what + ": " + message;
    };
    try {
      write(staged);
    } catch (const InvalidInput& e) {
      throw InvalidInput(fix(e.what()));
    } catch (const SolverError& e) {
      throw SolverError(fix(e.what()));
    } catch (const std::exception& e) {
      throw IoError(fix(e.what()));
    }
  }

  /// Moves every declared output from its staging folder into place, then removes the
  /// staging folders. \throw IoError if one is missing or cannot be moved; the outputs
  /// already moved are removed again, so that none remains.
  void commit() {
    namespace fs = std::filesystem;
    std::vector<std::string> done;
    for (const Entry& out : outputs_) {
      const std::string staged = staged_path(out.path);
      std::error_code ec;
      if (!fs::is_regular_file(staged, ec)) {
        undo(done);
        throw IoError(out.what + " '" + out.path + "': nothing was written");
      }
      fs::rename(staged, out.path, ec);
      if (ec) {
        undo(done);
        throw IoError(out.what + " '" + out.path + "': cannot move it into place: " + ec.message());
      }
      done.push_back(out.path);
    }
    discard();
  }

 private:
  struct Entry {
    std::string what, path, key;
  };

  static std::filesystem::path folder_of(const std::string& path) {
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    return dir.empty() ? std::filesystem::path(".") : dir;
  }

  /// The absolute path with symbolic links resolved as far as it exists.
  static std::string key_of(const std::string& path) {
    std::error_code ec;
    const auto key = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
    return ec ? path : key.string();
  }

  /// Same path, or (both existing) the same file under two names (hard links).
  static bool same_file(const std::string& key, const std::string& path, const Entry& other) {
    if (key == other.key) return true;
    std::error_code ec;
    return std::filesystem::equivalent(path, other.path, ec) && !ec;
  }

  const Entry& find(const std::string& path) const {
    for (const Entry& out : outputs_)
      if (out.path == path) return out;
    throw IoError("'" + path + "' is not a declared output");
  }

  /// A new empty staging folder in `dir`, or "" if none can be made there.
  std::string make_staging(const std::filesystem::path& dir) const {
    std::string pattern = (dir / ("." + app_ + "-XXXXXX")).string();
    return ::mkdtemp(pattern.data()) ? pattern : std::string();
  }

  std::string staged_path(const std::string& path) {
    const std::string dir = folder_of(path).string();
    auto it = staging_.find(dir);
    if (it == staging_.end()) {
      const std::string made = make_staging(dir);
      if (made.empty()) throw IoError("'" + path + "': its folder cannot be written");
      it = staging_.emplace(dir, made).first;
    }
    return (std::filesystem::path(it->second) / std::filesystem::path(path).filename()).string();
  }

  static void undo(const std::vector<std::string>& done) {
    std::error_code ec;
    for (const std::string& p : done) std::filesystem::remove(p, ec);
  }

  void discard() {
    std::error_code ec;
    for (const auto& kv : staging_) std::filesystem::remove_all(kv.second, ec);
    staging_.clear();
  }

  std::string app_;
  std::vector<Entry> inputs_, outputs_;
  std::map<std::string, std::string> staging_;  ///< target folder -> its staging folder
};

}  // namespace framefield::app
