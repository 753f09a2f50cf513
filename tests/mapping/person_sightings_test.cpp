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
// What stands at the person's place reaches up to `top` (0.5: the person; -0.6: a chair's seat once they have left;
// -1.2: nothing); `screen_at` > 0 puts a screen across the view at that range, from y = -1 to `screen_end`, hiding
// the place (all of it with the default end).
struct PersonBeforeAWall {
  PersonSighting sighting;
  std::vector<Eigen::Vector3f> scan;
  std::vector<PlaneObservation> planes;
  explicit PersonBeforeAWall(double top = 0.5, double screen_at = 0, double screen_end = 1) {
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
        if (std::abs(hit.y()) <= 0.25 && hit.z() >= -1.2 && hit.z() <= top) range = std::min(range, at_person);
        const double screen_y = screen_at / ray.x() * ray.y();
        if (screen_at > 0 && screen_y >= -1 && screen_y <= screen_end) range = std::min(range, screen_at / ray.x());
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

// A person sighted at an earlier keyframe is still there while the lidar sees their upper half; gone once it sees
// the wall through that place; unknown while a screen hides it. A chair left where they stood is not a person.
TEST(PersonSightings, ThePersonIsPresentLeftOrUnseenByTheLidar) {
  const PersonBeforeAWall person, chair(-0.6), empty(-1.2), hidden(0.5, 2.0);
  EXPECT_EQ(personPresence(person.sighting, person.scan, SE3(), person.planes, 0.05), PersonPresence::Present);
  EXPECT_EQ(personPresence(empty.sighting, empty.scan, SE3(), empty.planes, 0.05), PersonPresence::Left);
  EXPECT_EQ(personPresence(chair.sighting, chair.scan, SE3(), chair.planes, 0.05), PersonPresence::Left);
  EXPECT_EQ(personPresence(hidden.sighting, hidden.scan, SE3(), hidden.planes, 0.05), PersonPresence::Unseen);
  // The place empty but mostly hidden (a wall's end at 2 m leaving its last 0.2 m of 0.4 on either side of the centre
  // open): the few rays past the wall's end tell nothing; half open, they do.
  const PersonBeforeAWall mostly_hidden(-1.2, 2.0, 0.1), half_hidden(-1.2, 2.0, -0.05);
  EXPECT_EQ(personPresence(mostly_hidden.sighting, mostly_hidden.scan, SE3(), mostly_hidden.planes, 0.05),
            PersonPresence::Unseen);
  EXPECT_EQ(personPresence(half_hidden.sighting, half_hidden.scan, SE3(), half_hidden.planes, 0.05),
            PersonPresence::Left);
  EXPECT_EQ(personPresence(person.sighting, {}, SE3(), person.planes, 0.05), PersonPresence::Unseen);  // no returns
  // The lidar inside the box (the robot passing the person closely, as the map has them): nothing can be told.
  const SE3 inside(SO3(), Vector3(3.9, 0, 0));
  EXPECT_EQ(personPresence(empty.sighting, empty.scan, inside, empty.planes, 0.05), PersonPresence::Unseen);
  // The returns collected are the person's, as addLidarReturns finds them.
  std::vector<Vector3> returns;
  personPresence(person.sighting, person.scan, SE3(), person.planes, 0.05, &returns);
  std::vector<PersonSighting> people{person.sighting};
  addLidarReturns(&people, person.scan, SE3(), person.planes, 0.05);
  EXPECT_EQ(returns.size(), people[0].returns.size());
  // Seen from 2 m to the side (the sensor at y = 2 looking along x), the same person is still present.
  const SE3 aside(SO3(), Vector3(0, 2, 0));
  std::vector<Eigen::Vector3f> shifted;
  for (const Eigen::Vector3f& p : person.scan)
    shifted.push_back((p.cast<double>() - aside.translation()).cast<float>());
  EXPECT_EQ(personPresence(person.sighting, shifted, aside, person.planes, 0.05), PersonPresence::Present);
}

// The last keyframe's confirmed people are carried into this one while present, for max_unseen keyframes while
// unseen, not once left, and not where this keyframe sights someone anew.
TEST(PersonSightings, StandingPeopleAreCarriedUntilTheLidarSeesThemGone) {
  const PersonBeforeAWall person, empty(-1.2), hidden(0.5, 2.0);
  PersonSighting before = person.sighting;
  before.confirmed = true;
  const SE3 here(SO3(), Vector3(0, 0, 0));
  auto carry = [&](const PersonBeforeAWall& scene, const PersonSighting& s, std::vector<PersonSighting> fresh = {}) {
    carryStandingPeople({s}, &fresh, scene.scan, here, SE3(), scene.planes, 0.05, 2);
    return fresh;
  };
  std::vector<PersonSighting> now = carry(person, before);
  ASSERT_EQ(now.size(), 1u);
  EXPECT_TRUE(now[0].carried);
  EXPECT_FALSE(now[0].confirmed);  // the layer confirms it (it continues a confirmed sighting)
  EXPECT_FALSE(now[0].returns.empty());
  EXPECT_TRUE(now[0].centre.isApprox(before.centre));
  EXPECT_DOUBLE_EQ(now[0].probability, before.probability);
  EXPECT_TRUE(carry(empty, before).empty());
  EXPECT_TRUE(carry(person, person.sighting).empty());  // not confirmed: perhaps a detector's false person
  // Hidden: carried without returns (what the box holds is not shown to be the person), twice, not a third time.
  PersonSighting s = before;
  for (int unseen = 1; unseen <= 2; ++unseen) {
    now = carry(hidden, s);
    ASSERT_EQ(now.size(), 1u) << unseen;
    EXPECT_EQ(now[0].unseen, unseen);
    EXPECT_TRUE(now[0].returns.empty());
    s = now[0];
    s.confirmed = true;
  }
  EXPECT_TRUE(carry(hidden, s).empty());
  EXPECT_EQ(carry(person, s).at(0).unseen, 0);  // seen again: the count starts anew
  // A sighting of this keyframe at the person's place: that one stands for them.
  PersonSighting anew = person.sighting;
  anew.centre += Vector3(0.1, 0.1, 0);
  now = carry(person, before, {anew});
  ASSERT_EQ(now.size(), 1u);
  EXPECT_FALSE(now[0].carried);
}

}  // namespace
}  // namespace strata
