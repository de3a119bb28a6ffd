#pragma once
/// \file app_main.h
/// What every framefield command line shares: the exit codes, the mapping of
/// parse errors and library exceptions to them with one line on stderr, and
/// the naming of derived output files.

#include <CLI/CLI.hpp>
#include <cctype>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "framefield/core/error.h"
#include "framefield/deform/frame_deformer.h"

namespace framefield::app {

constexpr int kExitOk = 0;
constexpr int kExitUsage = 1;   ///< bad flags or flag values
constexpr int kExitInput = 2;   ///< bad input or an I/O error
constexpr int kExitSolver = 3;  ///< a solver failed

#ifdef FRAMEFIELD_VERSION
/// The set-up every framefield command line shares, done before its flags are added: the
/// description "<name> <version>: <what>", the defaults shown in --help, and --version
/// printing "<name> <version>".
inline void init_app(CLI::App& app, const std::string& name, const std::string& what) {
  const std::string id = name + " " FRAMEFIELD_VERSION;
  app.description(id + ": " + what);
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", id);
}
#endif

/// Parses the command line with `validate` run after parsing (it throws
/// CLI::ValidationError for combinations CLI11 cannot express); then runs `run`,
/// mapping framefield::SolverError to 3 and every other error to 2, each with one
/// line "name: error: message" on stderr.
template <class Validate, class Run>
int main_guarded(CLI::App& app, int argc, char** argv, const char* name, Validate validate,
                 Run run) {
  try {
    app.parse(argc, argv);
    validate();
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  try {
    return run();
  } catch (const SolverError& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return kExitSolver;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return kExitInput;
  }
}

/// A number in [lo, hi]; unlike CLI::Range it also refuses NaN (for which every
/// comparison is false).
inline CLI::Validator finite_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& value) -> std::string {
        double x = 0.0;
        if (!CLI::detail::lexical_cast(value, x)) return "'" + value + "' is not a number";
        if (!(x >= lo && x <= hi))
          return "'" + value + "' is not in [" + CLI::detail::to_string(lo) + ", " +
                 CLI::detail::to_string(hi) + "]";
        return std::string();
      },
      "in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]",
      "finite_range");
}

/// A flag value chosen by name (case-insensitive) from `choices`; the value becomes
/// the enum's number for CLI11 to store, and a wrong name is a usage error that
/// lists the names.
template <class Enum>
CLI::Validator choice(const std::map<std::string, Enum>& choices) {
  std::string names;
  for (const auto& kv : choices) names += (names.empty() ? "" : ", ") + kv.first;
  return CLI::Validator(
      [choices, names](std::string& value) -> std::string {
        std::string key = value;
        for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        const auto it = choices.find(key);
        if (it == choices.end()) return "'" + value + "' is not one of " + names;
        value = std::to_string(static_cast<int>(it->second));
        return std::string();
      },
      "", "choice");
}

/// Runs `validate` (the validate() of the options the flags were written into) after
/// parsing, so that a command line refuses exactly what the library refuses: an
/// InvalidOption becomes the usage error of the flag that sets the field (`flags` maps
/// field names, as InvalidOption::field() gives them, to flags), e.g.
/// "--min-angle: must be in [0, 20.7], got 25". A field without a flag keeps its name.
template <class Validate>
void validate_options(const std::map<std::string, std::string>& flags, Validate&& validate) {
  try {
    validate();
  } catch (const InvalidOption& e) {
    const auto it = flags.find(e.field());
    throw CLI::ValidationError(it == flags.end() ? "options." + e.field() : it->second,
                               e.requirement() + ", got " + e.got());
  }
}

/// The flags of the frame-driven deformation that every app offers, written
/// straight into the library's options (the defaults shown are the struct's). Their
/// ranges are DeformOptions::validate()'s (see validate_options and deform_flag_names).
inline void add_deform_flags(CLI::App& app, DeformOptions& o) {
  app.add_option("--lambda", o.lambda, "Weight of the smoothness regulariser (paper Eq. 8)");
  app.add_option("--iterations", o.max_iterations, "Iteration cap of the deformation");
  app.add_option("--tolerance", o.tolerance,
                 "Stop when the relative energy decrease falls below this");
  app.add_option("--perturbation", o.perturbation,
                 "Seeded perturbation of the initial rotations, radians");
  app.add_option("--seed", o.seed, "Seed of the initial rotation perturbation");
  app.add_option("--barrier-threshold", o.barrier_threshold,
                 "Fold-free deformation: size fraction below which a face is pushed back");
  app.add_option("--barrier-weight", o.barrier_weight,
                 "Fold-free deformation: weight of the barrier against the data term");
}

/// DeformOptions field -> the flag of add_deform_flags (and --fidelity, which the apps
/// that offer it add themselves), each prefixed by `prefix` ("deform." inside WarpOptions).
inline std::map<std::string, std::string> deform_flag_names(const std::string& prefix = "") {
  return {{prefix + "lambda", "--lambda"},
          {prefix + "max_iterations", "--iterations"},
          {prefix + "tolerance", "--tolerance"},
          {prefix + "perturbation", "--perturbation"},
          {prefix + "barrier_threshold", "--barrier-threshold"},
          {prefix + "barrier_weight", "--barrier-weight"},
          {prefix + "fidelity", "--fidelity"}};
}

/// "dir/name.png" + "_warped" -> "dir/name_warped.png" (suffix appended when
/// there is no extension).
inline std::string with_suffix(const std::string& path, const std::string& suffix) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + suffix;
  return path.substr(0, dot) + suffix + path.substr(dot);
}

/// "dir/name.obj" + ".mtl" -> "dir/name.mtl" (appended when there is no extension).
inline std::string with_extension(const std::string& path, const std::string& extension) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return path + extension;
  }
  return path.substr(0, dot) + extension;
}

/// The extension of the file name with its dot, lower case ("" if none): "A/b.OBJ" -> ".obj".
inline std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.find_last_of('.');
  if (dot == std::string::npos || dot == 0) return "";
  std::string ext = name.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// Runs `f`, prefixing the message of any framefield error with the flag the user gave
/// ("--map-in: 'w.exr' has no ..."); the kind of error (and so the exit code) is kept.
template <class F>
decltype(auto) naming_flag(const std::string& flag, F&& f) {
  try {
    return f();
  } catch (const InvalidInput& e) {
    throw InvalidInput(flag + ": " + e.what());
  } catch (const SolverError& e) {
    throw SolverError(flag + ": " + e.what());
  } catch (const IoError& e) {
    throw IoError(flag + ": " + e.what());
  }
}

}  // namespace framefield::app
