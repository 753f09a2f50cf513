#include "strata/eval/vocabularies.h"

#include <algorithm>

#include "strata/eval/dataset_adapter.h"
#include "strata/place/bow_database.h"
#include "strata/sim/simulator.h"

namespace strata::eval {

Vocabulary vocabularyFromDataset(const sim::Dataset& dataset, int words, int keyframe_stride) {
  const std::vector<ImageFeatures> frames = cameraFrames(dataset);
  std::vector<const Descriptors*> parts;
  for (std::size_t k = 0; k < frames.size(); k += static_cast<std::size_t>(std::max(1, keyframe_stride))) {
    parts.push_back(&frames[k].descriptors);
  }
  KMeansOptions o;
  o.words = words;
  o.iterations = 3;
  Vocabulary vocabulary = trainVocabulary(stackRows(parts), o);
  vocabulary.idf = inverseDocumentFrequency(vocabulary, frames);
  return vocabulary;
}

Vocabulary simulatedVocabulary(int words) {
  sim::SceneDescription scene = sim::sceneByNameOrPath("office");
  scene.seed = 1001;
  // k-means on every third keyframe's features (about 40,000 descriptors, 13 per word): a third of the time, and
  // the idf still counts every keyframe.
  return vocabularyFromDataset(sim::simulate(scene).dataset, words, 3);
}

}  // namespace strata::eval
