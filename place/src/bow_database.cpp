#include "strata/place/bow_database.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "strata/core/errors.h"
#include "strata/place/batched_search.h"

namespace strata {

BowVector bowVector(const std::vector<int>& words, const std::vector<float>& idf) {
  BowVector v;
  for (int w : words) {
    if (w < 0 || static_cast<std::size_t>(w) >= idf.size()) {
      throw InvalidArgument("bag of words: word " + std::to_string(w) + " is outside the vocabulary");
    }
    v[w] += 1.0f;
  }
  double total = 0;
  for (auto& [w, x] : v) {
    x *= idf[w] > 0 ? idf[w] : 1.0f;
    total += x;
  }
  if (total > 0) {
    for (auto& [w, x] : v) x = static_cast<float>(x / total);
  }
  return v;
}

// With both vectors summing to 1: |a - b|_1 = 2 - sum over shared words of (a + b - |a - b|).
double l1Score(const BowVector& a, const BowVector& b) {
  double shared = 0;
  auto i = a.begin();
  auto j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (i->first < j->first) ++i;
    else if (j->first < i->first) ++j;
    else {
      shared += std::abs(i->second) + std::abs(j->second) - std::abs(i->second - j->second);
      ++i;
      ++j;
    }
  }
  return 0.5 * shared;
}

std::vector<float> inverseDocumentFrequency(const std::vector<std::vector<int>>& image_words, int vocabulary_size) {
  std::vector<int> containing(vocabulary_size, 0);
  for (const auto& words : image_words) {
    std::vector<int> unique = words;
    std::sort(unique.begin(), unique.end());
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    for (int w : unique) {
      if (w < 0 || w >= vocabulary_size)
        throw InvalidArgument("idf: word " + std::to_string(w) + " is outside the vocabulary");
      ++containing[w];
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, image_words.size()));
  std::vector<float> idf(vocabulary_size);
  for (int w = 0; w < vocabulary_size; ++w) idf[w] = static_cast<float>(std::log(n / std::max(1, containing[w])));
  return idf;
}

int BowDatabase::add(const BowVector& v) {
  const int id = static_cast<int>(images_.size());
  images_.push_back(v);
  for (const auto& [w, x] : v) inverted_[w].emplace_back(id, x);
  return id;
}

std::vector<BowMatch> BowDatabase::query(const BowVector& v, std::size_t max_results, int before) const {
  // Accumulate the shared-word terms of l1Score per image through the inverted index, into a dense array (the
  // images are numbered 0 .. n - 1; a hash map cost more than the sums themselves once the database is large).
  const std::size_t images = static_cast<std::size_t>(std::clamp(before, 0, static_cast<int>(size())));
  std::vector<double> shared(images, 0.0);
  std::vector<char> seen(images, 0);
  std::vector<int> touched;
  for (const auto& [w, x] : v) {
    const auto it = inverted_.find(w);
    if (it == inverted_.end()) continue;
    for (const auto& [image, y] : it->second) {
      if (image >= before) continue;
      const auto i = static_cast<std::size_t>(image);
      if (!seen[i]) {
        seen[i] = 1;
        touched.push_back(image);
      }
      shared[i] += std::abs(x) + std::abs(y) - std::abs(x - y);
    }
  }
  std::vector<BowMatch> out;
  out.reserve(touched.size());
  for (int image : touched) out.push_back({image, 0.5 * shared[static_cast<std::size_t>(image)]});
  // Only the best max_results are ordered (by score, then image).
  const auto better = [](const BowMatch& a, const BowMatch& b) {
    return a.score != b.score ? a.score > b.score : a.image < b.image;
  };
  const std::size_t kept = std::min(max_results, out.size());
  std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(kept), out.end(), better);
  out.resize(kept);
  return out;
}

std::vector<float> inverseDocumentFrequency(const Vocabulary& vocabulary, const std::vector<ImageFeatures>& images) {
  std::vector<std::vector<int>> image_words;
  for (const ImageFeatures& f : images)
    image_words.push_back(nearestWordsBatched(f.descriptors, vocabulary.words).word);
  return inverseDocumentFrequency(image_words, static_cast<int>(vocabulary.words.rows()));
}

}  // namespace strata
