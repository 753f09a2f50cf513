#include "place_commands.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "strata/core/errors.h"
#include "strata/place/bow_database.h"
#include "strata/place/image_folder.h"
#include "strata/place/loop_detector.h"
#include "strata/place/vocabulary_io.h"

namespace strata::cli {
namespace {

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace


int runVocabTrain(const VocabArguments& args) {
  std::vector<std::string> images;
  for (const std::string& input : args.inputs) {
    if (std::filesystem::is_directory(input)) {
      for (const std::string& f : imagesInNaturalOrder(input)) images.push_back(f);
    } else {
      images.push_back(input);
    }
  }
  if (images.empty()) throw InvalidArgument("vocab train: no images in the inputs");
  const bool tty = ::isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  const DescriptorKind kind = args.descriptor == "orb" ? DescriptorKind::Binary : DescriptorKind::Float;
  std::vector<ImageFeatures> features;
  for (std::size_t i = 0; i < images.size(); ++i) {
    features.push_back(extractFeatures(images[i], kind, args.max_features));
    if (tty) std::fprintf(stderr, "\r  features: image %zu/%zu", i + 1, images.size());
  }
  std::vector<const Descriptors*> parts;
  for (const ImageFeatures& f : features) parts.push_back(&f.descriptors);
  const Descriptors training = stackRows(parts);
  const Eigen::Index total = training.rows();
  KMeansOptions o;
  o.words = args.words;
  o.iterations = args.iterations;
  o.seed = args.seed;
  o.kind = kind;
  o.progress = [&](int it, int n, std::size_t changed) {
    if (tty) std::fprintf(stderr, "\r  k-means iteration %d/%d: %zu assignments changed     ", it, n, changed);
  };
  Vocabulary vocabulary = trainVocabulary(training, o);
  vocabulary.idf = inverseDocumentFrequency(vocabulary, features);  // over the training images
  saveVocabulary(vocabulary, args.output);
  if (tty) std::fprintf(stderr, "\r%70s\r", "");
  std::printf("strata vocab train: %zu images, %ld %s descriptors -> %ld words (%d iterations), %s, %.1f s\n",
              images.size(), static_cast<long>(total), args.descriptor.c_str(),
              static_cast<long>(vocabulary.words.rows()), args.iterations, args.output.c_str(), since(start));
  return 0;
}

int runLoops(const LoopsArguments& args) {
  const auto start = std::chrono::steady_clock::now();
  const Vocabulary vocabulary = loadVocabulary(args.vocabulary);
  const std::vector<std::string> images = imagesInNaturalOrder(args.images);
  if (images.empty()) throw InvalidArgument("loops: no images in " + args.images);
  LoopDetectorOptions o;
  o.exclude_recent = args.exclude_recent;
  o.consistency = args.consistency;
  o.verification.min_inliers = args.min_inliers;
  LoopDetector detector(vocabulary, o);
  const bool tty = ::isatty(STDERR_FILENO);
  int loops = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::optional<LoopClosure> loop = detector.addFrame(extractFeatures(images[i], vocabulary.kind));
    if (tty) std::fprintf(stderr, "\r  frame %zu/%zu", i + 1, images.size());
    if (!loop) continue;
    ++loops;
    const std::string query = std::filesystem::path(images[loop->query]).filename().string();
    const std::string match = std::filesystem::path(images[loop->match]).filename().string();
    if (tty) std::fprintf(stderr, "\r%40s\r", "");
    if (args.json) {
      std::cout << nlohmann::json{{"query", query},
                                  {"match", match},
                                  {"query_index", loop->query},
                                  {"match_index", loop->match},
                                  {"score", loop->score},
                                  {"inliers", loop->verification.inliers},
                                  {"matches", loop->verification.matches}}
                       .dump()
                << std::endl;
    } else {
      std::printf("loop: %s -> %s  score %.3f  inliers %d of %d matches\n", query.c_str(), match.c_str(), loop->score,
                  loop->verification.inliers, loop->verification.matches);
    }
  }
  if (tty) std::fprintf(stderr, "\r%40s\r", "");
  if (!args.json) {
    std::printf("strata loops: %zu images, %d loops, %.1f s\n", images.size(), loops, since(start));
  }
  return 0;
}

}  // namespace strata::cli
