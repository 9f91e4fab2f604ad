#pragma once
// Exceptions thrown by kinerr. All derive from standard exception types so that callers can
// catch them generically; the CLI turns each into a one-line message and exit code 2.
#include <stdexcept>
#include <string>

namespace kinerr {

/// A parameter or input value that violates a documented rule (negative deviation, NaN,
/// impossible grid, ...). The message names the offending field and the rule.
class InvalidInput : public std::invalid_argument {
 public:
  InvalidInput(const std::string& field, const std::string& rule)
      : std::invalid_argument(field + ": " + rule), field_(field) {}
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

/// A configuration file that cannot be used: malformed YAML, unknown key, wrong type, bad value.
/// what() reads "FILE: FIELD: problem".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& field, const std::string& problem)
      : std::runtime_error(file + ": " + (field.empty() ? std::string() : field + ": ") + problem),
        file_(file),
        field_(field) {}
  const std::string& file() const noexcept { return file_; }
  const std::string& field() const noexcept { return field_; }

 private:
  std::string file_;
  std::string field_;
};

/// A request that would need more memory or time than kinerr allows (see docs).
class ResourceLimit : public std::length_error {
 public:
  using std::length_error::length_error;
};

/// An output file that could not be written.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace kinerr
