// Command-line arguments of the benchmarks: "--name value" pairs read in order, with errors that name the
// argument and say where the options are described.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "strata/core/errors.h"

namespace strata::bench {

// "a,b,c" -> {"a", "b", "c"}.
inline std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

//   ArgumentReader in(argc, argv, "bench/x.cpp");
//   while (in.next()) { if (in.is("--n")) n = in.integer(); else in.unknown(); }
class ArgumentReader {
 public:
  ArgumentReader(int argc, char** argv, std::string help) : argc_(argc), argv_(argv), help_(std::move(help)) {}

  bool next() { return ++i_ < argc_ && (arg_ = argv_[i_], true); }
  bool is(const char* name) const { return arg_ == name; }
  std::string value() {
    if (i_ + 1 >= argc_) throw InvalidArgument(arg_ + " needs a value");
    return argv_[++i_];
  }
  int integer() { return std::stoi(value()); }
  double number() { return std::stod(value()); }
  [[noreturn]] void unknown() const {
    throw InvalidArgument("unknown argument " + arg_ + " (see the comment at the top of " + help_ + ")");
  }

 private:
  int argc_;
  char** argv_;
  std::string help_;
  int i_ = 0;
  std::string arg_;
};

}  // namespace strata::bench
