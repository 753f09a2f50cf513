// The exceptions Strata throws on bad input: each says where (file and line, or key) and what is wrong.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace strata {

// Base of every error Strata reports on user data or arguments.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// A problem in an input file: what() reads "path:line: message" (line omitted when 0).
class ParseError : public Error {
 public:
  ParseError(std::string path, std::size_t line, std::string message);
  const std::string& path() const { return path_; }
  std::size_t line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string path_;
  std::size_t line_;
  std::string message_;
};

// An argument that cannot be accepted (for example a zero quaternion or an unknown key).
class InvalidArgument : public Error {
 public:
  explicit InvalidArgument(const std::string& message) : Error(message) {}
};

// Reading or writing a file failed at the operating-system level.
class IoError : public Error {
 public:
  explicit IoError(const std::string& message) : Error(message) {}
};

}  // namespace strata
