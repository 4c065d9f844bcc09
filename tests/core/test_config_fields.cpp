#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>

#include "fdslam/core/config_fields.hpp"
#include "input_error.hpp"

namespace fdslam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNan = std::nan("");

// Each bound takes its closed ends and refuses its open ones, and no bound takes NaN or an infinity.
TEST(ConfigBounds, EachKindTakesItsBoundaryValues) {
  EXPECT_FALSE(positive.admits(0.0));
  EXPECT_TRUE(positive.admits(1e-300));
  EXPECT_FALSE(positive.admits(-1));
  EXPECT_TRUE(non_negative.admits(0.0));
  EXPECT_FALSE(non_negative.admits(-1e-300));
  EXPECT_TRUE(fraction.admits(0.0));
  EXPECT_TRUE(fraction.admits(1.0));
  EXPECT_FALSE(fraction.admits(1.0000001));
  EXPECT_FALSE(fraction.admits(-0.0000001));
  EXPECT_TRUE(finite.admits(-1e300));
  EXPECT_TRUE(at_least(3).admits(3));
  EXPECT_FALSE(at_least(3).admits(2));
  EXPECT_FALSE(above(1.0).admits(1.0f));
  EXPECT_TRUE(above(1.0).admits(1.0000001));
  EXPECT_TRUE(at_most(2.0).admits(2.0));
  EXPECT_FALSE(at_most(2.0).admits(2.0000001));
  EXPECT_FALSE(below(90.0).admits(90.0));
  EXPECT_TRUE(below(90.0).admits(89.999));
  EXPECT_TRUE(in_range(1, 4).admits(1));
  EXPECT_TRUE(in_range(1, 4).admits(4));
  EXPECT_FALSE(in_range(1, 4).admits(5));
  EXPECT_FALSE(in_range(above(0.0), 1.0).admits(0.0));
  EXPECT_TRUE(in_range(above(0.0), 1.0).admits(1.0));
  EXPECT_TRUE(in_range(0.0, below(1.0)).admits(0.0));
  EXPECT_FALSE(in_range(0.0, below(1.0)).admits(1.0));
  EXPECT_FALSE(in_range(above(0.0), below(90.0)).admits(0.0));
  EXPECT_FALSE(in_range(above(0.0), below(90.0)).admits(90.0));
  EXPECT_TRUE(in_range(above(0.0), below(90.0)).admits(45.0));
  EXPECT_TRUE(at_least(0).admits(std::size_t{0}));
  for (const Bound& b : {positive, non_negative, fraction, finite, at_least(3), above(1.0), at_most(2.0),
                         below(90.0), in_range(1, 4), in_range(above(0.0), 1.0)})
    for (const double v : {kNan, kInf, -kInf}) EXPECT_FALSE(b.admits(v)) << b.words() << " took " << v;
}

TEST(ConfigBounds, SayInWordsWhatTheyAsk) {
  EXPECT_EQ(positive.words(), "must be positive");
  EXPECT_EQ(non_negative.words(), "must be >= 0");
  EXPECT_EQ(fraction.words(), "must be in [0, 1]");
  EXPECT_EQ(finite.words(), "must be finite");
  EXPECT_EQ(at_least(3).words(), "must be at least 3");
  EXPECT_EQ(above(1.0).words(), "must be > 1");
  EXPECT_EQ(at_most(2.5).words(), "must be at most 2.5");
  EXPECT_EQ(below(90.0).words(), "must be < 90");
  EXPECT_EQ(in_range(above(0.0), 255.0).words(), "must be in (0, 255]");
  EXPECT_EQ(in_range(0.0, below(1.0)).words(), "must be in [0, 1)");
  EXPECT_EQ(in_range(above(0.0), below(90.0)).words(), "must be in (0, 90)");
}

struct Inner {
  int count = 2;
  std::array<int, 3> steps{1, 1, 1};
};
struct Outer {
  double size = 0.5;
  double low = 1.0, high = 2.0;
  std::optional<double> scale;
  std::string name = "x";
  Inner inner;
};

template <class Io>
void visit(Io& io, Inner& c) {
  io.field("count", c.count, at_least(1));
  io.array("steps", c.steps, static_cast<std::size_t>(c.count), at_least(1));
}

template <class Io>
void visit(Io& io, Outer& c) {
  io.comment("a comment");
  io.field("size", c.size, positive);
  io.field("low", c.low);
  io.field("high", c.high);
  io.check(c.low < c.high, "low", "must be below high");
  io.optional("scale", c.scale, positive);
  io.field("name", c.name);
  io.section("inner", [&](auto& s) { visit(s, c.inner); });
}

// The message names the config, the section path, the key, what the bound asks and the value.
TEST(ConfigValidator, NamesThePathTheKeyTheBoundAndTheValue) {
  EXPECT_NO_THROW(validate_fields("outer", Outer{}));
  Outer c;
  c.size = -1.0;
  EXPECT_INPUT_ERROR(validate_fields("outer", c), "outer: size must be positive (got -1)");
  c = {};
  c.high = 0.5;
  EXPECT_INPUT_ERROR(validate_fields("outer", c), "outer: low must be below high");
  c = {};
  c.scale = 0.0;
  EXPECT_INPUT_ERROR(validate_fields("outer", c), "outer: scale must be positive (got 0)");
  c.scale.reset();  // unset: no bound to keep
  EXPECT_NO_THROW(validate_fields("outer", c));
  c.inner.count = 0;
  EXPECT_INPUT_ERROR(validate_fields("outer", c), "outer.inner: count must be at least 1 (got 0)");
  c = {};
  c.inner.steps[1] = 0;
  EXPECT_INPUT_ERROR(validate_fields("outer", c), "outer.inner: steps[1] must be at least 1 (got 0)");
  c.inner.count = 1;  // only the used entries are checked
  EXPECT_NO_THROW(validate_fields("outer", c));
}

TEST(ConfigValidator, ChecksASectionUsedOnlyWhenUsed) {
  Inner bad;
  bad.count = 0;
  const auto check = [&](bool used) {
    Validator v("outer");
    section_used_if(v, used, "inner", [&](auto& s) { visit(s, bad); });
  };
  EXPECT_NO_THROW(check(false));
  EXPECT_INPUT_ERROR(check(true), "outer.inner: count");
}

}  // namespace
}  // namespace fdslam
