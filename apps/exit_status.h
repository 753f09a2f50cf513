// How a subcommand's errors become the program's exit status: 1 with "strata: <message>" for errors in the input
// or the environment (strata::Error), 3 for internal errors. Shared by `strata` and its mapping module.
#pragma once

#include <exception>
#include <iostream>

#include "strata/core/errors.h"

namespace strata::cli {

template <class Command>
int exitStatusOf(Command&& command) {
  try {
    return command();
  } catch (const Error& e) {
    std::cerr << "strata: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "strata: internal error: " << e.what() << '\n';
    return 3;
  }
}

}  // namespace strata::cli
