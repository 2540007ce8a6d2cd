#include <gtest/gtest.h>

#include <cstdlib>

#include "uneven/core/error.hpp"
#include "uneven/core/hash.hpp"
#include "uneven/core/random.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/types.hpp"

namespace uneven {

TEST(Text, ParseDoubleIsStrict) {
  EXPECT_EQ(parse_double(" 1.5 ").value(), 1.5);
  EXPECT_EQ(parse_double("-2e-3").value(), -2e-3);
  EXPECT_FALSE(parse_double("1.5x").has_value());
  EXPECT_FALSE(parse_double("").has_value());
  EXPECT_FALSE(parse_double("abc").has_value());
}

TEST(Text, ParseIntRejectsFractions) {
  EXPECT_EQ(parse_int("42").value(), 42);
  EXPECT_EQ(parse_int("+7").value(), 7);
  EXPECT_FALSE(parse_int("4.2").has_value());
  EXPECT_FALSE(parse_int("99999999999999999999").has_value());
}

TEST(Text, SplitKeepsEmptyFields) {
  const auto v = split("a,,b,", ',');
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[1], "");
  EXPECT_EQ(v[3], "");
}

TEST(Text, ExpandEnvWithDefaults) {
  ::setenv("UNEVEN_TEST_VAR", "/data", 1);
  EXPECT_EQ(expand_env("${UNEVEN_TEST_VAR}/x.pcd", "t"), "/data/x.pcd");
  ::unsetenv("UNEVEN_TEST_VAR");
  EXPECT_EQ(expand_env("${UNEVEN_TEST_VAR:-../shared}/x.pcd", "t"), "../shared/x.pcd");
  EXPECT_THROW(expand_env("${UNEVEN_TEST_VAR}/x", "t"), InputError);
  EXPECT_THROW(expand_env("${UNTERMINATED", "t"), InputError);
}

TEST(Types, WrapAngleRange) {
  for (double a : {-10.0, -kPi, -1.0, 0.0, 1.0, kPi, 10.0}) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
  }
}

TEST(Hash, DetectsSingleBitChange) {
  std::string s(1000, 'a');
  const auto h0 = hash_bytes(s.data(), s.size());
  s[500] ^= 1;
  EXPECT_NE(h0, hash_bytes(s.data(), s.size()));
  Hasher h;
  h.update(s);
  Hasher h2;
  h2.update(s);
  EXPECT_EQ(h.digest(), h2.digest());
}

TEST(Random, SameSeedSameSequence) {
  Rng a(7), b(7), c(8);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
    differs |= x != c.uniform();
  }
  EXPECT_TRUE(differs);
}

}  // namespace uneven
