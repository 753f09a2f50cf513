// The names of an enum's values, for files and command lines: one table gives the name of a value, the value of a
// name, and the list of names for an error message.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

namespace strata {

template <class Enum>
struct NamedValue {
  Enum value;
  const char* name;
};

template <class Enum, std::size_t N>
using NameTable = std::array<NamedValue<Enum>, N>;

// The value's name; the first entry's for a value the table does not hold.
template <class Enum, std::size_t N>
const char* nameOf(const NameTable<Enum, N>& table, Enum value) {
  for (const NamedValue<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return table.front().name;
}

template <class Enum, std::size_t N>
std::optional<Enum> valueNamed(const NameTable<Enum, N>& table, const std::string& name) {
  for (const NamedValue<Enum>& entry : table) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

// "a, b or c", in the table's order.
template <class Enum, std::size_t N>
std::string namesOf(const NameTable<Enum, N>& table) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) out += std::string(i == 0 ? "" : i + 1 == N ? " or " : ", ") + table[i].name;
  return out;
}

}  // namespace strata
