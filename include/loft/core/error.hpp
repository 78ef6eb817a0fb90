/// \file
/// \brief The exception types that loft throws for bad input, I/O and numerical failure.
#ifndef LOFT_CORE_ERROR_HPP
#define LOFT_CORE_ERROR_HPP

#include <stdexcept>
#include <string>
#include <utility>

#include "loft/core/info.hpp"

namespace loft {

/// Base of every exception loft throws.
///
/// `what()` is one line of the form `"<where>: <message>"` so that a tool can print it as it is.
/// `where()` names the function, parameter, file and line, or element the error is about;
/// `message()` says what was wrong.
class Error : public std::runtime_error {
 public:
  /// \param where what the error is about (function, parameter, file:line, element indices)
  /// \param message what was wrong
  Error(std::string where, std::string message)
      : std::runtime_error(compose(where, message)),
        m_where(std::move(where)),
        m_message(std::move(message)) {}

  /// What the error is about: a function, parameter, file and line, or element.
  const std::string& where() const noexcept { return m_where; }
  /// What was wrong, without the location.
  const std::string& message() const noexcept { return m_message; }

 private:
  static std::string compose(const std::string& where, const std::string& message) {
    return where.empty() ? message : where + ": " + message;
  }
  std::string m_where;
  std::string m_message;
};

/// Input that loft cannot accept: NaN/Inf, too few or duplicate points, degenerate geometry,
/// mismatched sizes or labels, a parameter out of range (`where()` then names the parameter).
class InvalidInput : public Error {
 public:
  using Error::Error;
};

/// A file that cannot be opened, read or written, or whose contents are malformed.
/// `where()` is `"file:line"` (or `"file: element k"` for binary formats).
class IoError : public Error {
 public:
  using Error::Error;
  /// \param file the path of the file
  /// \param line the 1-based line (0 if not applicable)
  /// \param message what was wrong
  IoError(const std::string& file, long line, std::string message)
      : Error(line > 0 ? file + ":" + std::to_string(line) : file, std::move(message)) {}
};

/// A numerical method failed on input that was valid (for example a factorisation that broke
/// down). `info()` gives the status.
class NumericalError : public Error {
 public:
  /// \param where the function or stage that failed
  /// \param message what failed
  /// \param info the status of the failure
  NumericalError(std::string where, std::string message, Info info = Info::NumericalIssue)
      : Error(std::move(where), std::move(message)), m_info(info) {}
  /// The status of the failure (`NumericalIssue` or `NoConvergence`).
  Info info() const noexcept { return m_info; }

 private:
  Info m_info;
};

/// The user's progress callback asked to cancel. The computation stopped cleanly; objects that
/// were being computed are left in the state `NotComputed`.
class Cancelled : public Error {
 public:
  /// \param stage the stage that was running when the cancel request arrived
  explicit Cancelled(const std::string& stage)
      : Error(stage, "cancelled by the progress callback") {}
};

/// A member was called before the object was computed, or with arguments that violate its
/// documented preconditions (API misuse rather than bad data).
class LogicError : public Error {
 public:
  using Error::Error;
};

}  // namespace loft

#endif  // LOFT_CORE_ERROR_HPP
