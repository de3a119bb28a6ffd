#pragma once
/// \file error.h
/// Exceptions thrown by the library. Messages name the function or input, the
/// item (face, vertex, constraint index) and the field that is wrong.

#include <stdexcept>
#include <string>
#include <utility>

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

/// An option out of its documented range, thrown by the validate() member of every
/// options struct (DeformOptions, TriangulateOptions, ...). The message is
/// "<Struct>: options.<field> <requirement>, got <value>"; field() is the member's
/// name (nested structs joined by '.', "deform.lambda"), so that a front end can name
/// its own flag or widget instead.
class InvalidOption : public InvalidInput {
 public:
  InvalidOption(std::string owner, std::string field, std::string requirement, std::string got)
      : InvalidInput(owner + ": options." + field + " " + requirement + ", got " + got),
        owner_(std::move(owner)),
        field_(std::move(field)),
        requirement_(std::move(requirement)),
        got_(std::move(got)) {}
  const std::string& owner() const { return owner_; }              ///< "DeformOptions"
  const std::string& field() const { return field_; }              ///< "lambda"
  const std::string& requirement() const { return requirement_; }  ///< "must be finite and >= 0"
  const std::string& got() const { return got_; }                  ///< the value, as text

 private:
  std::string owner_, field_, requirement_, got_;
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
