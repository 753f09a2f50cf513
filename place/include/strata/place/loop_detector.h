// The loop-closure detector over a camera sequence: each frame's features are quantized (SGNNS: seeded with the
// word of the feature matched in the previous frame, or more weakly of the nearest one), turned into a tf-idf
// vector, scored against the database (leaving out the frames just seen), and the best candidates are checked
// geometrically; optionally a loop must be found again by the next frames (temporal consistency, DBoW2's
// "consecutive agreeing candidates").
//
// A loop is a return to a place the camera had lost sight of. Features are tracked from frame to frame (the same
// ratio-test matches that seed SGNNS); the frames from which at least `covisible_tracks` features of the current
// frame are still tracked are covisible with it, as in ORB-SLAM, and never loop candidates. A slow video then closes
// no loop along a continuous sweep, a sparse sequence (a robot's keyframes) only leaves out the previous frame.
// Tracks break where the ratio test drops a feature for one frame, so a second rule spans the gaps: frames whose
// features match the previous frame's at `continuity` or more (the fraction of the smaller frame) continue one sweep,
// and a sweep never closes a loop with itself.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "strata/place/batched_search.h"
#include "strata/place/bow_database.h"
#include "strata/place/geometric_verification.h"
#include "strata/place/quantizer.h"

namespace strata {

struct LoopDetectorOptions {
  int exclude_recent = 1;      // the last frames are never loop candidates, whatever the tracks say
  int covisible_tracks = 10;   // see above
  double continuity = 0.3;     // see above
  std::size_t candidates = 5;  // best BoW matches checked geometrically
  double min_score = 0.0;      // BoW score below which a candidate is not checked
  int consistency = 1;         // frames in a row that must close a loop to the same place (1: none required)
  int consistency_window = 3;  // frames apart their matches may be and still agree
  bool weak_seeds = true;      // features without a ratio-test match start SGNNS from their nearest one's word
  GnnsOptions quantizer = [] {
    GnnsOptions g;
    g.pool = 32;
    g.seeded_pool = 4;
    g.weak_seed_pool = 32;
    return g;
  }();
  VerificationOptions verification;
};

// A frame just added, with what the caller needs to verify its candidates itself (a mapper's metric check).
struct FrameLookup {
  int frame = -1;
  std::vector<int> previous_match;   // per feature, its ratio-test match in the previous frame or -1
  std::vector<BowMatch> candidates;  // best first, older than the covisible frames, not verified
};

struct LoopClosure {
  int query = -1, match = -1;
  double score = 0;
  Verification verification;
};

class LoopDetector {
 public:
  // The vocabulary must outlive the detector.
  LoopDetector(const Vocabulary& vocabulary, LoopDetectorOptions options = {});
  // Adds the next frame; returns the loop it closes, if one is accepted.
  std::optional<LoopClosure> addFrame(const ImageFeatures& frame);
  // Adds the next frame and returns its BoW candidates (min_score applied) without checking them.
  FrameLookup lookUp(const ImageFeatures& frame);
  std::size_t frames() const { return database_.size(); }
  const ImageFeatures& frame(int index) const { return *frames_.at(static_cast<std::size_t>(index)); }
  // The frame, shared: it never changes once added (a verification on another thread may hold it).
  std::shared_ptr<const ImageFeatures> sharedFrame(int index) const {
    return frames_.at(static_cast<std::size_t>(index));
  }

 private:
  // The frame's words; each feature's nearest feature in the previous frame seeds SGNNS (a weak seed when the
  // ratio test did not match them).
  std::vector<int> quantize(const ImageFeatures& frame, const RatioMatches& previous);
  // The first frame still covisible with the frame just quantized (tracks that started there or later).
  int firstCovisible(const std::vector<int>& origins) const;

  const Vocabulary& vocabulary_;
  LoopDetectorOptions options_;
  GnnsQuantizer quantizer_;
  BowDatabase database_;
  std::vector<std::shared_ptr<const ImageFeatures>> frames_;
  std::vector<int> previous_words_;
  std::vector<int> previous_origins_;   // per feature of the previous frame: the frame its track started in
  int sweep_start_ = 0;                 // the first frame of the current continuous sweep
  std::optional<LoopClosure> pending_;  // the last frame's verified loop, for consistency
  int agreeing_ = 0;
};

}  // namespace strata
