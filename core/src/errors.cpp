#include "strata/core/errors.h"

#include <utility>

namespace strata {
namespace {

std::string formatLocation(const std::string& path, std::size_t line, const std::string& message) {
  std::string out = path;
  if (line > 0) out += ":" + std::to_string(line);
  return out + ": " + message;
}

}  // namespace

ParseError::ParseError(std::string path, std::size_t line, std::string message)
    : Error(formatLocation(path, line, message)), path_(std::move(path)), line_(line), message_(std::move(message)) {}

}  // namespace strata
