// A simulated building with a vocabulary trained on another seed of it (its features never seen by the
// vocabulary), as the loop-closure tests use them.
#pragma once

#include <memory>
#include <string>

#include "strata/eval/vocabularies.h"
#include "strata/sim/simulator.h"

namespace strata::testing {

struct DatasetWithVocabulary {
  sim::Dataset dataset;
  std::shared_ptr<const Vocabulary> vocabulary;  // of `words` words, from the scene with seed + 500
};

inline DatasetWithVocabulary datasetWithForeignVocabulary(const std::string& scene_name, int words) {
  const sim::SceneDescription scene = sim::sceneByNameOrPath(scene_name);
  sim::SceneDescription other = scene;
  other.seed = scene.seed + 500;
  DatasetWithVocabulary out{sim::simulate(scene).dataset, nullptr};
  out.vocabulary = std::make_shared<const Vocabulary>(eval::vocabularyFromDataset(sim::simulate(other).dataset, words));
  return out;
}

}  // namespace strata::testing
