// The detector's people as boxes in the world (landmark_layer.h): what a landmark inside one is weighed by.
#include <gtest/gtest.h>

#include "landmark_layer.h"

namespace strata {
namespace {

ObjectLayerOptions classes() {
  ObjectLayerOptions o;
  o.class_names = {"chair", "table", "person"};  // dynamic_classes: person
  return o;
}

ObjectMeasurement detection(const Vector3& position, const Vector3& size, std::vector<double> probabilities,
                            double sigma) {
  ObjectMeasurement m;
  m.position = position;
  m.size = size;
  m.covariance = sigma * sigma * Matrix3::Identity();
  m.probabilities = std::move(probabilities);
  return m;
}

TEST(PersonSightings, APersonsBoxInTheWorldGrownByItsUncertainty) {
  // The body turned 90 degrees about z and 5 m along x: the box's x and y swap.
  const SE3 T_world_body(SO3::exp(Vector3(0, 0, M_PI / 2)), Vector3(5, 0, 0));
  const std::vector<PersonSighting> s = personSightings(
      {detection({2, 0, 0}, {0.4, 0.6, 1.8}, {0.1, 0.1, 0.8}, 0.05)}, T_world_body, classes());
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].centre.isApprox(Vector3(5, 2, 0), 1e-12));
  EXPECT_TRUE(s[0].half_extent.isApprox(Vector3(0.3 + 0.1, 0.2 + 0.1, 0.9 + 0.1), 1e-12));
  EXPECT_DOUBLE_EQ(s[0].probability, 0.8);
}

TEST(PersonSightings, OnlyDetectionsWhoseLikeliestClassIsDynamic) {
  const std::vector<PersonSighting> s =
      personSightings({detection({1, 0, 0}, {1, 1, 1}, {0.7, 0.29, 0.01}, 0.05),   // a chair
                       detection({2, 0, 0}, {0.5, 0.5, 1.7}, {0.5, 0.2, 0.3}, 0.05),  // taken for a chair
                       detection({3, 0, 0}, {0.5, 0.5, 1.7}, {0.3, 0.1, 0.6}, 0.05)},
                      SE3(), classes());
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].centre.isApprox(Vector3(3, 0, 0)));
  EXPECT_DOUBLE_EQ(s[0].probability, 0.6);
  EXPECT_FALSE(s[0].confirmed);  // the layer's to say
}

}  // namespace
}  // namespace strata
