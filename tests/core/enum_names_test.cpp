#include "strata/core/enum_names.h"

#include <gtest/gtest.h>

namespace strata {
namespace {

enum class Colour { Red, Green, Blue };
constexpr NameTable<Colour, 3> kColours{{{Colour::Red, "red"}, {Colour::Green, "green"}, {Colour::Blue, "blue"}}};

}  // namespace

TEST(EnumNames, NamesValuesBothWaysAndListsThem) {
  EXPECT_STREQ(nameOf(kColours, Colour::Green), "green");
  EXPECT_EQ(valueNamed(kColours, "blue"), Colour::Blue);
  EXPECT_EQ(valueNamed(kColours, "Blue"), std::nullopt);  // names are exact
  EXPECT_EQ(valueNamed(kColours, ""), std::nullopt);
  EXPECT_EQ(namesOf(kColours), "red, green or blue");
  constexpr NameTable<Colour, 1> one{{{Colour::Red, "red"}}};
  EXPECT_EQ(namesOf(one), "red");
}

}  // namespace strata
