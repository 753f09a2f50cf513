// The detector's people as boxes in the world (landmark_layer.h): what a landmark inside one is weighed by.
#include <gtest/gtest.h>

#include <cmath>

#include "landmark_layer.h"
#include "strata/core/angles.h"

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
  const std::vector<PersonSighting> s =
      personSightings({detection({2, 0, 0}, {0.4, 0.6, 1.8}, {0.1, 0.1, 0.8}, 0.05)}, T_world_body, classes());
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].centre.isApprox(Vector3(5, 2, 0), 1e-12));
  EXPECT_TRUE(s[0].half_extent.isApprox(Vector3(0.3 + 0.1, 0.2 + 0.1, 0.9 + 0.1), 1e-12));
  EXPECT_DOUBLE_EQ(s[0].probability, 0.8);
}

TEST(PersonSightings, OnlyDetectionsWhoseLikeliestClassIsDynamic) {
  const std::vector<PersonSighting> s =
      personSightings({detection({1, 0, 0}, {1, 1, 1}, {0.7, 0.29, 0.01}, 0.05),      // a chair
                       detection({2, 0, 0}, {0.5, 0.5, 1.7}, {0.5, 0.2, 0.3}, 0.05),  // taken for a chair
                       detection({3, 0, 0}, {0.5, 0.5, 1.7}, {0.3, 0.1, 0.6}, 0.05)},
                      SE3(), classes());
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].centre.isApprox(Vector3(3, 0, 0)));
  EXPECT_DOUBLE_EQ(s[0].probability, 0.6);
  EXPECT_FALSE(s[0].confirmed);  // the layer's to say
}

// A person 4 m ahead of the sensor (x), 0.5 m wide (y), 1.7 m tall, in front of a wall at x = 4.5 that the grown
// box reaches, standing on the floor at z = -1.2 (the sensor 1.2 m up): a lidar with 2-degree columns and rings.
struct PersonBeforeAWall {
  PersonSighting sighting;
  std::vector<Eigen::Vector3f> scan;
  std::vector<PlaneObservation> planes;
  PersonBeforeAWall() {
    sighting.centre = Vector3(4, 0, -0.35);
    sighting.half_extent = Vector3(0.6, 0.5, 0.95);  // grown by 0.1 and more: reaches the wall and the floor
    sighting.growth = 0.1;
    sighting.probability = 0.9;
    for (double azimuth = -20; azimuth <= 20; azimuth += 2) {
      for (double elevation = -15; elevation <= 15; elevation += 2) {
        const Vector3 ray(std::cos(deg2rad(elevation)) * std::cos(deg2rad(azimuth)),
                          std::cos(deg2rad(elevation)) * std::sin(deg2rad(azimuth)), std::sin(deg2rad(elevation)));
        double range = 4.5 / ray.x();                              // the wall
        if (ray.z() < 0) range = std::min(range, -1.2 / ray.z());  // the floor
        const double at_person = 3.9 / ray.x();                    // the person's front
        const Vector3 hit = at_person * ray;
        if (std::abs(hit.y()) <= 0.25 && hit.z() >= -1.2 && hit.z() <= 0.5) range = std::min(range, at_person);
        scan.push_back((range * ray).cast<float>());
      }
    }
    PlaneObservation wall, floor;
    wall.plane = Plane3(Vector3(-1, 0, 0), 4.5);
    wall.extent_min = Vector3(4.5, -2, -1.2), wall.extent_max = Vector3(4.5, 2, 1.8);
    floor.plane = Plane3(Vector3(0, 0, 1), 1.2);
    floor.extent_min = Vector3(4.4, -2, -1.2), floor.extent_max = Vector3(8, 2, -1.2);
    planes = {wall, floor};
  }
};

TEST(PersonSightings, TheLidarsReturnsOnThePersonNotOnTheWallOrFloorBehind) {
  PersonBeforeAWall scene;
  std::vector<PersonSighting> people{scene.sighting};
  addLidarReturns(&people, scene.scan, SE3(), scene.planes, 0.05);
  ASSERT_FALSE(people[0].returns.empty());
  for (const Vector3& r : people[0].returns) {
    EXPECT_NEAR(r.x(), 3.9, 1e-6);  // the person's front only
    EXPECT_LE(std::abs(r.y()), 0.25 + 1e-9);
  }
  // Without the planes, the wall's points in the grown box count too (the floor's are below the lowest growth).
  std::vector<PersonSighting> unfiltered{scene.sighting};
  addLidarReturns(&unfiltered, scene.scan, SE3(), {}, 0.05);
  EXPECT_GT(unfiltered[0].returns.size(), people[0].returns.size());
}

TEST(PersonSightings, ARayMeetsThePersonWithinTheLidarsColumnsAndTheirHeight) {
  PersonBeforeAWall scene;
  std::vector<PersonSighting> people{scene.sighting};
  addLidarReturns(&people, scene.scan, SE3(), scene.planes, 0.05);
  const PersonSighting& person = people[0];
  const Vector3 origin = Vector3::Zero();
  const double tolerance = deg2rad(1.0);
  auto towards = [](double y, double z) { return Vector3(3.9, y, z).normalized(); };
  EXPECT_TRUE(person.meets(origin, towards(0, 0), tolerance));
  EXPECT_TRUE(person.meets(origin, towards(0.2, 0.3), tolerance));   // past the outer column, near the head
  EXPECT_TRUE(person.meets(origin, towards(0, -1.1), tolerance));    // the feet, below the lidar's rings
  EXPECT_FALSE(person.meets(origin, towards(0.45, 0), tolerance));   // the wall beside the person
  EXPECT_FALSE(person.meets(origin, towards(-0.45, 0), tolerance));  // and on the other side
  EXPECT_FALSE(person.meets(origin, towards(0, 1.0), tolerance));    // above the head: the wall
  EXPECT_FALSE(person.meets(origin, Vector3(0, 0, 1), tolerance));   // straight up: no bearing
  EXPECT_FALSE(person.meets(origin, -towards(0, 0), tolerance));     // behind the sensor
}

}  // namespace
}  // namespace strata
