// Bag-of-words: an image as tf-idf weights over the vocabulary's words, and a database of images with an inverted
// index (word -> images) that scores a query against every image sharing a word with it, DBoW2's way:
// s(a, b) = 1 - |a / |a|_1 - b / |b|_1|_1 / 2, in [0, 1] (1: the same distribution of words).
#pragma once

#include <map>
#include <vector>

#include "strata/place/image_features.h"
#include "strata/place/vocabulary.h"

namespace strata {

// word -> weight, L1-normalized (weights sum to 1).
using BowVector = std::map<int, float>;

// tf-idf of the given words (a word may repeat): tf = count / total, times the vocabulary's idf (1 where the idf is
// 0, i.e. not computed); then L1-normalized. Words outside [0, vocabulary size) throw InvalidArgument.
BowVector bowVector(const std::vector<int>& words, const std::vector<float>& idf);

// DBoW2's L1 score of two normalized vectors.
double l1Score(const BowVector& a, const BowVector& b);

// idf from training images' words: log(N / n_w), n_w the images containing w (words never seen get log(N)).
std::vector<float> inverseDocumentFrequency(const std::vector<std::vector<int>>& image_words, int vocabulary_size);
// The same over images given by their features, each descriptor taking its nearest word (exact assignment).
std::vector<float> inverseDocumentFrequency(const Vocabulary& vocabulary, const std::vector<ImageFeatures>& images);

struct BowMatch {
  int image = -1;
  double score = 0;
};

class BowDatabase {
 public:
  // Adds the next image (its id is the number of images added before it).
  int add(const BowVector& v);
  std::size_t size() const { return images_.size(); }
  const BowVector& vector(int image) const { return images_.at(image); }
  // The best `max_results` images by score among those with id < `before` (so the frames just seen can be left out),
  // best first, ties by lower id.
  std::vector<BowMatch> query(const BowVector& v, std::size_t max_results, int before) const;

 private:
  std::vector<BowVector> images_;
  std::map<int, std::vector<std::pair<int, float>>> inverted_;  // word -> (image, weight)
};

}  // namespace strata
