// Bag-of-words vectors, DBoW2's L1 score and the database's ranking on hand-made cases.
#include "strata/place/bow_database.h"

#include <cmath>

#include <gtest/gtest.h>

#include "strata/core/errors.h"

namespace strata {

TEST(BowVector, TfIdfWeightsSumToOne) {
  const BowVector v = bowVector({1, 1, 2}, {1, 2, 1});  // word 1: 2 x idf 2 = 4; word 2: 1 x 1 = 1
  ASSERT_EQ(v.size(), 2u);
  EXPECT_FLOAT_EQ(v.at(1), 0.8f);
  EXPECT_FLOAT_EQ(v.at(2), 0.2f);
  EXPECT_THROW(bowVector({3}, {1, 1, 1}), InvalidArgument);
  EXPECT_TRUE(bowVector({}, {1, 1}).empty());
}

TEST(BowScore, IdenticalDisjointAndHalfShared) {
  const BowVector a{{1, 0.5f}, {2, 0.5f}}, b{{2, 0.5f}, {3, 0.5f}}, c{{7, 1.0f}};
  EXPECT_DOUBLE_EQ(l1Score(a, a), 1.0);
  EXPECT_DOUBLE_EQ(l1Score(a, c), 0.0);
  EXPECT_DOUBLE_EQ(l1Score(a, b), 0.5);  // 1 - |a - b|_1 / 2 = 1 - (0.5 + 0 + 0.5) / 2
  EXPECT_DOUBLE_EQ(l1Score(a, b), l1Score(b, a));
}

TEST(InverseDocumentFrequency, RareWordsWeighMore) {
  const std::vector<float> idf = inverseDocumentFrequency({{0, 1}, {0, 0}, {0, 2}}, 4);
  EXPECT_FLOAT_EQ(idf[0], 0.0f);            // in every image
  EXPECT_FLOAT_EQ(idf[1], std::log(3.0f));  // in one of three
  EXPECT_FLOAT_EQ(idf[3], std::log(3.0f));  // never seen: as rare as can be
  EXPECT_THROW(inverseDocumentFrequency({{5}}, 4), InvalidArgument);
}

TEST(BowDatabase, RanksByScoreAndLeavesOutRecentImages) {
  BowDatabase db;
  db.add({{1, 1.0f}});             // 0
  db.add({{1, 0.5f}, {2, 0.5f}});  // 1
  db.add({{3, 1.0f}});             // 2: shares nothing with the query
  db.add({{1, 0.5f}, {2, 0.5f}});  // 3: the same as 1
  const BowVector query{{1, 0.5f}, {2, 0.5f}};
  const std::vector<BowMatch> all = db.query(query, 10, 4);
  ASSERT_EQ(all.size(), 3u);   // image 2 shares no word
  EXPECT_EQ(all[0].image, 1);  // a tie with 3: the lower id first
  EXPECT_DOUBLE_EQ(all[0].score, 1.0);
  EXPECT_EQ(all[1].image, 3);
  EXPECT_EQ(all[2].image, 0);
  EXPECT_DOUBLE_EQ(all[2].score, 0.5);
  const std::vector<BowMatch> older = db.query(query, 1, 3);  // image 3 is too recent
  ASSERT_EQ(older.size(), 1u);
  EXPECT_EQ(older[0].image, 1);
  EXPECT_TRUE(db.query(query, 5, 0).empty());
}

}  // namespace strata

#include <filesystem>
#include <fstream>

#include "strata/place/image_folder.h"

namespace strata {

TEST(ImageFolder, NaturalNameOrder) {
  EXPECT_TRUE(naturalLess("image2.png", "image10.png"));
  EXPECT_FALSE(naturalLess("image10.png", "image2.png"));
  EXPECT_TRUE(naturalLess("frame_000101.jpg", "frame_000102.jpg"));
  EXPECT_TRUE(naturalLess("a9", "b1"));
  EXPECT_FALSE(naturalLess("x007", "x7"));  // the same number: neither is less
  EXPECT_FALSE(naturalLess("x7", "x007"));
  EXPECT_TRUE(naturalLess("1.png", "10.png"));
  EXPECT_TRUE(naturalLess("img", "img1"));
}

TEST(ImageFolder, ListsImagesOnlyInNaturalOrder) {
  const auto dir = std::filesystem::temp_directory_path() / "strata_image_folder_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* name : {"10.png", "2.PNG", "1.jpg", "notes.txt", "3.pgm"}) std::ofstream(dir / name) << "x";
  std::vector<std::string> names;
  for (const std::string& path : imagesInNaturalOrder(dir.string()))
    names.push_back(std::filesystem::path(path).filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"1.jpg", "2.PNG", "3.pgm", "10.png"}));
  EXPECT_THROW(imagesInNaturalOrder((dir / "missing").string()), IoError);
}

}  // namespace strata
