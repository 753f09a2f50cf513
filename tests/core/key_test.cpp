#include "strata/core/key.h"

#include <sstream>
#include <unordered_set>

#include <gtest/gtest.h>

#include "strata/core/errors.h"

namespace strata {

TEST(Key, PrintsLayerLetterAndIndex) {
  EXPECT_EQ(X(12).toString(), "x12");
  EXPECT_EQ(Key(Layer::Plane, 3).toString(), "p3");
  EXPECT_EQ(R(1).toString(), "r1");
  std::ostringstream os;
  os << F(0) << ' ' << O(7) << ' ' << L(900);
  EXPECT_EQ(os.str(), "f0 o7 l900");
}

TEST(Key, KeepsLayerAndIndexApart) {
  const Key k(Layer::Room, Key::kMaxIndex);
  EXPECT_EQ(k.layer(), Layer::Room);
  EXPECT_EQ(k.index(), Key::kMaxIndex);
  EXPECT_NE(X(5), P(5));
  EXPECT_LT(X(5), X(6));
}

TEST(Key, ParsesWhatItPrints) {
  for (Key k : {X(0), P(42), R(7), Key(Layer::Building, 1)}) EXPECT_EQ(Key::parse(k.toString()), k);
  EXPECT_EQ(Key::fromRaw(X(9).raw()), X(9));
}

TEST(Key, RejectsMalformedText) {
  for (const char* bad : {"", "x", "q3", "x-1", "x1a", "12"}) EXPECT_THROW(Key::parse(bad), InvalidArgument) << bad;
  EXPECT_THROW(Key(Layer::Pose, Key::kMaxIndex + 1), InvalidArgument);
  EXPECT_THROW(Key::fromRaw(0), InvalidArgument);
}

TEST(Key, HashesDistinctKeysApart) {
  std::unordered_set<Key> keys{X(1), X(2), P(1)};
  EXPECT_EQ(keys.size(), 3u);
  EXPECT_TRUE(keys.count(P(1)));
}

}  // namespace strata
