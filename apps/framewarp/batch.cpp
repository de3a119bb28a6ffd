#include "batch.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "app_main.h"
#include "framefield/core/error.h"

namespace framefield::app {
namespace {

namespace fs = std::filesystem;

const char* const kFields[] = {"{stem}", "{name}", "{dir}", "{index}"};

std::string key_of(const std::string& path) {
  std::error_code ec;
  const fs::path key = fs::weakly_canonical(fs::absolute(path), ec);
  return ec ? path : key.string();
}

std::string trimmed(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

}  // namespace

bool has_fields(const std::string& pattern) {
  for (const char* f : kFields)
    if (pattern.find(f) != std::string::npos) return true;
  return false;
}

std::string expand_fields(const std::string& pattern, const std::string& input, std::size_t index,
                          const std::string& flag) {
  const fs::path p(input);
  const std::string dir = p.parent_path().empty() ? "." : p.parent_path().string();
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if ((c == '{' || c == '}') && i + 1 < pattern.size() && pattern[i + 1] == c) {
      out += c;
      ++i;
      continue;
    }
    if (c == '}')
      throw InvalidInput(flag + " '" + pattern + "': a '}' without its '{' (write '}}' for one)");
    if (c != '{') {
      out += c;
      continue;
    }
    const auto close = pattern.find('}', i);
    if (close == std::string::npos)
      throw InvalidInput(flag + " '" + pattern + "': a '{' without its '}' (write '{{' for one)");
    const std::string field = pattern.substr(i, close - i + 1);
    if (field == "{stem}") out += p.stem().string();
    else if (field == "{name}") out += p.filename().string();
    else if (field == "{dir}") out += dir;
    else if (field == "{index}") out += std::to_string(index);
    else
      throw InvalidInput(flag + " '" + pattern + "': unknown field " + field +
                         " (fields: {stem}, {name}, {dir}, {index})");
    i = close;
  }
  return out;
}

std::vector<std::string> read_list(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("--list '" + path + "': cannot be read");
  std::vector<std::string> paths;
  std::string line;
  while (std::getline(in, line)) {
    line = trimmed(line);
    if (line.empty() || line[0] == '#') continue;
    paths.push_back(line);
  }
  if (in.bad()) throw IoError("--list '" + path + "': cannot be read");
  if (paths.empty()) throw IoError("--list '" + path + "': holds no path");
  return paths;
}

void check_plan(const std::vector<BatchItem>& items) {
  struct Owner {
    std::size_t item;
    std::string flag;
  };
  std::unordered_map<std::string, Owner> written;
  std::unordered_map<std::string, std::size_t> inputs;
  for (std::size_t i = 0; i < items.size(); ++i) inputs.emplace(key_of(items[i].input), i);
  for (std::size_t i = 0; i < items.size(); ++i) {
    for (const auto& [flag, path] : items[i].outputs) {
      const std::string key = key_of(path);
      if (const auto in = inputs.find(key); in != inputs.end()) {
        throw InvalidInput(flag + " '" + path + "' of '" + items[i].input + "' is the input '" +
                           items[in->second].input + "'");
      }
      const auto [at, fresh] = written.emplace(key, Owner{i, flag});
      if (!fresh) {
        const Owner& o = at->second;
        throw InvalidInput("'" + items[o.item].input + "' (" + o.flag + ") and '" +
                           items[i].input + "' (" + flag + ") would both write '" + path +
                           "': put {stem}, {name} or {index} in the output names");
      }
    }
  }
}

BatchSummary run_batch(const std::vector<BatchItem>& items,
                       const std::function<int(std::size_t)>& job, const BatchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards the summary, the lists and stderr
  BatchSummary summary;
  std::vector<std::size_t> done_items;
  std::string stopped_by;
  bool drawn = false;

  const auto draw_progress = [&] {
    if (!options.progress) return;
    std::fprintf(stderr, "\r\033[K%s: %zu/%zu images, %zu failed", options.app,
                 summary.done + summary.failed + summary.skipped, items.size(), summary.failed);
    std::fflush(stderr);
    drawn = true;
  };
  const auto clear_progress = [&] {
    if (drawn) std::fprintf(stderr, "\r\033[K");
    drawn = false;
  };
  const auto fail = [&](std::size_t i, int code, const char* message) {
    std::lock_guard<std::mutex> lock(mutex);
    clear_progress();
    std::fprintf(stderr, "%s: error: '%s': %s\n", options.app, items[i].input.c_str(), message);
    ++summary.failed;
    if (!options.keep_going && !stop.exchange(true)) {
      summary.exit_code = code;
      stopped_by = items[i].input;
    }
    draw_progress();
  };
  const auto worker = [&] {
    for (;;) {
      if (stop) return;
      const std::size_t i = next++;
      if (i >= items.size()) return;
      try {
        const int result = job(i);
        std::lock_guard<std::mutex> lock(mutex);
        if (result < 0) {
          ++summary.skipped;
        } else {
          ++summary.done;
          done_items.push_back(i);
        }
        draw_progress();
      } catch (const SolverError& e) {
        fail(i, kExitSolver, e.what());
      } catch (const std::exception& e) {
        fail(i, kExitInput, e.what());
      }
    }
  };
  const int threads = std::max(1, std::min<int>(options.jobs, static_cast<int>(items.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  clear_progress();

  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (summary.failed > 0 && summary.exit_code == 0) summary.exit_code = kExitInput;
  if (!stopped_by.empty()) {
    std::sort(done_items.begin(), done_items.end());
    std::string names;
    const std::size_t shown = std::min<std::size_t>(done_items.size(), 10);
    for (std::size_t k = 0; k < shown; ++k)
      names += (k ? ", " : "") + std::string("'") + items[done_items[k]].input + "'";
    if (done_items.size() > shown)
      names += " and " + std::to_string(done_items.size() - shown) + " more";
    std::fprintf(stderr,
                 "%s: stopped after '%s' failed (--keep-going goes on); %zu of %zu images done%s%s\n",
                 options.app, stopped_by.c_str(), summary.done, items.size(),
                 done_items.empty() ? "" : ": ", names.c_str());
  } else if (!options.quiet) {
    std::fprintf(stderr, "%s: %zu images, %zu done, %zu failed, %zu skipped, %.2f s, %.2f images/s\n",
                 options.app, items.size(), summary.done, summary.failed, summary.skipped,
                 summary.seconds,
                 summary.seconds > 0.0 ? static_cast<double>(summary.done) / summary.seconds : 0.0);
  }
  return summary;
}

}  // namespace framefield::app
