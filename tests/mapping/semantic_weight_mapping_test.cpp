// Semantic weights end to end: the `small` building with people strolling its corridor, mapped with loop closure
// and landmarks, with the weights and without; the ground truth says which features lie on people.
#include <gtest/gtest.h>

#include <map>

#include "strata/eval/mapper_scores.h"
#include "strata/eval/vocabularies.h"
#include "strata/graph/reprojection_factor.h"
#include "strata/sim/simulator.h"

namespace strata {
namespace {

struct ViewWeights {
  double on_people = 0, static_points = 0;  // mean weight of the landmark views
  int people_views = 0, static_views = 0;
};

// The map's reprojection factors, told apart by the ground truth of the feature each was made from.
ViewWeights viewWeights(const FactorGraph& graph, const sim::Dataset& d) {
  std::map<std::int64_t, bool> on_person;
  for (const sim::GroundTruth::Landmark& l : d.truth->landmarks) on_person[l.id] = l.person >= 0;
  std::map<std::tuple<std::uint64_t, float, float>, std::int64_t> feature_landmark;
  for (const sim::FeatureObservation& f : d.features) feature_landmark[{f.keyframe, f.u, f.v}] = f.landmark;
  ViewWeights w;
  for (const auto& [id, factor] : graph.factors()) {
    const auto* r = dynamic_cast<const ReprojectionFactor*>(factor.get());
    if (!r) continue;
    const auto it = feature_landmark.find(
        {r->keys()[0].index(), static_cast<float>(r->measured().x()), static_cast<float>(r->measured().y())});
    if (it == feature_landmark.end()) continue;
    if (on_person.at(it->second)) {
      w.on_people += r->weight();
      ++w.people_views;
    } else {
      w.static_points += r->weight();
      ++w.static_views;
    }
  }
  if (w.people_views > 0) w.on_people /= w.people_views;
  if (w.static_views > 0) w.static_points /= w.static_views;
  return w;
}

}  // namespace

TEST(SemanticWeights, PeoplesFeaturesCountLittleAndStaticOnesFully) {
  const sim::SceneDescription scene =
      sim::parseScene(sim::builtinSceneYaml("small") + "people: {count: 6, speed: 0.5}\n", "small with people");
  sim::SceneDescription other = sim::sceneByNameOrPath("small");
  other.seed += 500;
  const sim::Dataset d = sim::simulate(scene).dataset;
  MapperOptions options;
  options.layers = MapperLayers::Odometry;
  options.objects.association = ObjectAssociation::None;
  options.loops.vocabulary =
      std::make_shared<const Vocabulary>(eval::vocabularyFromDataset(sim::simulate(other).dataset, 1000));
  const eval::MapperRun weighted = eval::runMapper(d, options);
  options.semantic_weights = false;
  const eval::MapperRun unweighted = eval::runMapper(d, options);

  const ViewWeights with = viewWeights(weighted.scene.graph(), d), without = viewWeights(unweighted.scene.graph(), d);
  ASSERT_GT(with.people_views, 20) << "the scene should put people's features into the map";
  EXPECT_LT(with.on_people, 0.3);
  EXPECT_GT(with.static_points, 0.97);
  EXPECT_EQ(without.on_people, 1.0);
  EXPECT_EQ(without.static_points, 1.0);
  const double ate_with = eval::scoreMapperRun(weighted, d).truth->ate_rmse;
  const double ate_without = eval::scoreMapperRun(unweighted, d).truth->ate_rmse;
  // What people's features do to the map depends on where they walk; the weights must at least not cost the map
  // its accuracy (as weighing static features down would).
  EXPECT_LE(ate_with, 1.02 * ate_without) << "ATE with weights " << ate_with << " m, without " << ate_without << " m";
}

}  // namespace strata
