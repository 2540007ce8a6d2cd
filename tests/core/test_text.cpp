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

#include "uneven/core/stats.hpp"

namespace uneven {

TEST(Random, DerivedSeedsAreSplitmix64Streams) {
  // The first splitmix64 output from state 0 is 0xE220A8397B1DCDAF (Steele, Lea and Flood 2014;
  // the reference value of Vigna's splitmix64.c): salt 0 of seed 0 is exactly that.
  EXPECT_EQ(derive_seed(0, 0), 0xE220A8397B1DCDAFULL);
  // Nearby seeds and salts give unrelated values (about half the bits differ).
  for (std::uint64_t seed : {1ULL, 2ULL, 1000003ULL})
    for (std::uint64_t salt : {1ULL, 2ULL, 3ULL}) {
      const int differing =
          __builtin_popcountll(derive_seed(seed, salt) ^ derive_seed(seed + 1, salt));
      EXPECT_GT(differing, 12) << seed << " " << salt;
      EXPECT_NE(derive_seed(seed, salt), derive_seed(seed, salt + 1));
    }
}

TEST(Stats, MeanAndQuantiles) {
  EXPECT_EQ(mean_of({}), 0.0);
  EXPECT_EQ(quantile_of({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(mean_of({1, 2, 6}), 3.0);
  EXPECT_DOUBLE_EQ(quantile_of({5, 1, 3}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(quantile_of({1, 2, 3, 4}, 0.5), 2.5);
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(quantile_of(v, 0.95), 95.0);
  EXPECT_DOUBLE_EQ(quantile_of(v, 1.0), 100.0);
}

}  // namespace uneven
