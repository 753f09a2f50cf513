// The object associators on hand-made cases with a known answer: two objects far apart; two objects of different
// classes at one place, seen together; a false positive among many true detections; a split that corrected poses
// mend; the same answer for the same seed; and the semantic weight of a camera observation.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>

#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/semantics/dirichlet_process_associator.h"
#include "strata/semantics/nearest_neighbour_associator.h"
#include "strata/semantics/semantic_weight.h"

namespace strata {
namespace {

constexpr int kClasses = 8;

// A detection of class `label` (confidence 0.8, the rest spread) at `where` with noise sigma.
ObjectDetection detect(int keyframe, const Vector3& where, int label, double sigma, Rng& rng) {
  ObjectDetection d;
  d.keyframe = keyframe;
  d.position = where + rng.normal3(sigma);
  d.covariance = sigma * sigma * Matrix3::Identity();
  d.probabilities.assign(kClasses, 0.2 / (kClasses - 1));
  d.probabilities[static_cast<std::size_t>(label)] = 0.8;
  return d;
}

// Whether the assignments split the detections exactly as `truth` does (same clusters, whatever the ids).
bool sameClusters(const ObjectAssociator& a, const std::vector<int>& truth) {
  std::map<int, int> to, from;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int object = a.objectOf(static_cast<int>(i));
    if (to.emplace(truth[i], object).first->second != object) return false;
    if (from.emplace(object, truth[i]).first->second != truth[i]) return false;
  }
  return true;
}

std::vector<std::unique_ptr<ObjectAssociator>> bothAssociators() {
  std::vector<std::unique_ptr<ObjectAssociator>> out;
  out.push_back(std::make_unique<DirichletProcessAssociator>(kClasses));
  out.push_back(std::make_unique<NearestNeighbourAssociator>(kClasses));
  return out;
}

}  // namespace

TEST(ObjectAssociation, TwoObjectsFarApart) {
  {
    auto associator = std::make_unique<DirichletProcessAssociator>(kClasses);
    Rng rng(1);
    std::vector<int> truth;
    std::vector<ObjectDetection> all;
    for (int k = 0; k < 20; ++k) {
      const int which = k % 2;
      all.push_back(detect(k, which ? Vector3(3, 0, 0.5) : Vector3(0, 0, 0.5), 0, 0.1, rng));
      truth.push_back(which);
      associator->add(all.back());
    }
    associator->refine(all);
    EXPECT_TRUE(sameClusters(*associator, truth));
    EXPECT_EQ(associator->objects().size(), 2u);
  }
}

TEST(ObjectAssociation, TwoClassesAtOnePlaceSeenTogether) {
  // A plant (5) beside a cabinet (6), 10 cm apart, each keyframe seeing both: class tells them apart.
  for (auto& associator : bothAssociators()) {
    SCOPED_TRACE(dynamic_cast<DirichletProcessAssociator*>(associator.get()) ? "dp" : "nearest");
    Rng rng(2);
    std::vector<int> truth;
    std::vector<ObjectDetection> all;
    for (int k = 0; k < 15; ++k) {
      for (int which : {k % 2, 1 - k % 2}) {  // in either order
        all.push_back(detect(k, Vector3(2 + 0.1 * which, 1, 0.6), which ? 6 : 5, 0.08, rng));
        truth.push_back(which);
        associator->add(all.back());
      }
    }
    associator->refine(all);
    EXPECT_TRUE(sameClusters(*associator, truth));
    for (const ObjectBelief& o : associator->objects()) {
      EXPECT_EQ(o.detections.size(), 15u);
      EXPECT_EQ(o.label(), truth[static_cast<std::size_t>(o.detections.front())] ? 6 : 5);
    }
  }
}

TEST(ObjectAssociation, NearestNeighbourGatesByDistanceAndClass) {
  NearestNeighbourAssociator associator(kClasses);
  Rng rng(6);
  const int chair = associator.add(detect(0, Vector3(0, 0, 0.45), 0, 0.1, rng));
  EXPECT_EQ(associator.add(detect(1, Vector3(0.05, 0, 0.45), 0, 0.1, rng)), chair);  // well within the gate
  EXPECT_NE(associator.add(detect(2, Vector3(0.05, 0, 0.45), 1, 0.1, rng)), chair);  // a table there: another object
  EXPECT_NE(associator.add(detect(3, Vector3(1.5, 0, 0.45), 0, 0.1, rng)), chair);   // 1.5 m off: another chair
  EXPECT_EQ(associator.objects().size(), 3u);
  EXPECT_THROW(associator.refine({}), InvalidArgument);  // four detections to move, not none
}

TEST(ObjectAssociation, OneFalsePositiveAmongManyTrueDetections) {
  DirichletProcessAssociator associator(kClasses);
  Rng rng(3);
  std::vector<ObjectDetection> all;
  for (int k = 0; k < 30; ++k) {
    all.push_back(detect(k, Vector3(1, 1, 0.45), 0, 0.1, rng));
    if (k == 12) all.push_back(detect(k, Vector3(4, -2, 1.0), 3, 0.3, rng));  // a bed where there is none
    associator.add(all.back());
    if (k == 12) associator.add(all[all.size() - 2]);
  }
  associator.refine(all);
  std::map<int, int> sizes;
  for (const ObjectBelief& o : associator.objects()) sizes[o.label()] = static_cast<int>(o.detections.size());
  EXPECT_EQ(sizes.size(), 2u);
  EXPECT_EQ(sizes[0], 30);
  EXPECT_EQ(sizes[3], 1);
}

TEST(ObjectAssociation, RefineMergesWhatBadPosesSplit) {
  // One chair seen 20 times; the first 6 views came from poses 1.5 m off, which made a second chair online. Once
  // the poses are corrected, the Gibbs sweeps join them.
  DirichletProcessAssociator associator(kClasses);
  Rng rng(7);
  std::vector<ObjectDetection> seen, corrected;
  for (int k = 0; k < 20; ++k) {
    corrected.push_back(detect(k, Vector3(2, 1, 0.45), 0, 0.08, rng));
    seen.push_back(corrected.back());
    if (k < 6) seen.back().position += Vector3(1.5, 0, 0);
  }
  for (int k = 19; k >= 0; --k) associator.add(seen[static_cast<std::size_t>(k)]);  // the good views first
  EXPECT_EQ(associator.objects().size(), 2u);
  const std::vector<int> changed = associator.refine(corrected);
  ASSERT_EQ(associator.objects().size(), 1u);
  EXPECT_EQ(associator.objects().front().detections.size(), 20u);
  EXPECT_GE(changed.size(), 6u);  // at least the six; the merged object may keep either id
}

TEST(ObjectAssociation, SameSeedSameAssignments) {
  Rng rng(4);
  std::vector<ObjectDetection> all;
  for (int k = 0; k < 40; ++k) {  // chairs 0.5 m apart around a table: close enough for the draws to matter
    for (int c = 0; c < 4; ++c) all.push_back(detect(k, Vector3(0.5 * c, 0, 0.45), 0, 0.15, rng));
  }
  std::vector<std::vector<int>> runs;
  for (int run = 0; run < 2; ++run) {
    DirichletProcessAssociator associator(kClasses);
    for (const ObjectDetection& d : all) associator.add(d);
    associator.refine(all);
    runs.emplace_back();
    for (std::size_t i = 0; i < all.size(); ++i) runs.back().push_back(associator.objectOf(static_cast<int>(i)));
  }
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(ObjectAssociation, RejectsMalformedDetections) {
  DirichletProcessAssociator associator(kClasses);
  Rng rng(5);
  ObjectDetection d = detect(0, Vector3::Zero(), 0, 0.1, rng);
  d.probabilities.pop_back();
  EXPECT_THROW(associator.add(d), InvalidArgument);
  d = detect(0, Vector3::Zero(), 0, 0.1, rng);
  d.covariance = -Matrix3::Identity();
  EXPECT_THROW(associator.add(d), InvalidArgument);
  EXPECT_TRUE(associator.objects().empty());  // nothing half-added
  EXPECT_THROW(DirichletProcessAssociator(kClasses,
                                          [] {
                                            DirichletProcessOptions o;
                                            o.alpha = 0;
                                            return o;
                                          }()),
               InvalidArgument);
}

}  // namespace strata

namespace strata {

TEST(SemanticWeight, StaticCountsFullyAndAPersonAlmostNot) {
  EXPECT_DOUBLE_EQ(semanticWeight(0.0), 1.0);
  EXPECT_DOUBLE_EQ(semanticWeight(0.5), 0.25);
  EXPECT_DOUBLE_EQ(semanticWeight(1.0), 0.01);  // the floor: never nothing at all
  EXPECT_DOUBLE_EQ(semanticWeight(0.99, 0.05), 0.05);
  EXPECT_DOUBLE_EQ(semanticWeight(-0.2), 1.0);  // probabilities outside [0, 1] are clamped
  EXPECT_DOUBLE_EQ(semanticWeight(1.7), 0.01);
  EXPECT_GT(semanticWeight(0.3), semanticWeight(0.6));
}

}  // namespace strata
