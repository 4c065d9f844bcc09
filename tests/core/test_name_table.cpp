// One name table per enum: each value's name one way, each name's value the other, and one message for a
// name that is none of them.
#include <gtest/gtest.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/name_table.hpp"

namespace fdslam {
namespace {

enum class Colour { Red, Green, Blue };
constexpr NameTable<Colour, 2> kNames{{{Colour::Red, "red"}, {Colour::Green, "green"}}};

TEST(NameTable, NamesAndValuesGoBothWays) {
  for (const auto& [value, name] : kNames) {
    EXPECT_EQ(name_of(kNames, value), name);
    EXPECT_EQ(value_of(kNames, name, "colour"), value);
  }
  EXPECT_EQ(names_in(kNames), "red, green");
}

TEST(NameTable, AValueTheTableLacksIsUnknownAndANameItLacksAnInputError) {
  EXPECT_EQ(name_of(kNames, Colour::Blue), "unknown");
  try {
    value_of(kNames, "blue", "colour");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "colour 'blue' is none of red, green");
  }
}

}  // namespace
}  // namespace fdslam
