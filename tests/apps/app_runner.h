#pragma once
// Running a framefield command line from a test: its exit code and stderr, with
// file names private to the running test so that ctest can run tests in parallel.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace framefield::test {

/// A file name private to the running test.
inline std::string unique_name(const std::string& what) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  return name + "_" + what;
}

struct Outcome {
  int code = -1;    ///< exit code, -1 if the program did not exit normally (a crash)
  std::string err;  ///< everything it wrote to stderr
};

/// Writes `text` to the file `name` and returns the name.
inline std::string write_text_file(const std::string& name, const std::string& text) {
  std::ofstream(name) << text;
  return name;
}

/// The whole content of a text file ("" if it cannot be read).
inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `FRAMEFIELD_BIN_DIR/app args`, stdout discarded.
inline Outcome run_app(const std::string& app, const std::string& args) {
  const std::string err_file = unique_name("stderr.txt");
  const std::string cmd =
      std::string(FRAMEFIELD_BIN_DIR) + "/" + app + " " + args + " 2> " + err_file + " > /dev/null";
  const int status = std::system(cmd.c_str());
  Outcome r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

}  // namespace framefield::test
