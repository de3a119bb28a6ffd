#pragma once
/// \file error.h
/// Exceptions thrown by the library. Messages name the function or input, the
/// item (face, vertex, constraint index) and the field that is wrong.

#include <stdexcept>
#include <string>

namespace framefield {

/// Base of every framefield exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Input that violates a documented precondition (sizes, ranges, NaN, topology).
class InvalidInput : public Error {
 public:
  using Error::Error;
};

/// A linear solve or factorisation failed, or an iteration could not proceed.
class SolverError : public Error {
 public:
  using Error::Error;
};

/// A file could not be read, parsed or written.
class IoError : public Error {
 public:
  using Error::Error;
};

}  // namespace framefield
