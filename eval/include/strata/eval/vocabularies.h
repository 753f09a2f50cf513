// Vocabularies for mapping simulated datasets: trained on the camera features of other buildings, as a real
// vocabulary comes from other images than the ones it indexes.
#pragma once

#include "strata/place/vocabulary.h"
#include "strata/sim/dataset.h"

namespace strata::eval {

// k-means (3 Lloyd iterations) on the camera features of every keyframe_stride-th keyframe, idf over all of them.
Vocabulary vocabularyFromDataset(const sim::Dataset& dataset, int words, int keyframe_stride = 1);

// A vocabulary for simulated datasets, trained on the camera features of a building no built-in scene drives (the
// office layout at seed 1001; its appearance prototypes are that seed's), idf over its keyframes. Deterministic.
Vocabulary simulatedVocabulary(int words = 3000);

}  // namespace strata::eval
