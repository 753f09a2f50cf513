// Generated floor plans of every style, over several seeds: rooms that tile the building without overlapping, every
// room reached through doors and visited by the route, which never walks through a wall; each style has its mark
// (suites behind other rooms, no corridor in an enfilade, an open hall, a corridor that turns); closets are small.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <deque>

#include "strata/core/angles.h"
#include "strata/core/errors.h"
#include "strata/sim/metrics.h"
#include "strata/sim/trajectory.h"

namespace strata::sim {
namespace {

SceneDescription scene(const std::string& style, std::uint64_t seed, int floors = 2) {
  std::string yaml = "name: plan\nseed: " + std::to_string(seed) + "\nfloors:\n";
  for (int k = 0; k < floors; ++k) {
    yaml += "  - height: 3.0\n    generate: {style: " + style +
            ", length: 30, corridor_width: 2.2, depth: [5.0, 5.0], rooms: [4, 4], room_width: [3.5, 9], "
            "inner_doors: 0.3, closets: 0.5}\n";
  }
  return parseScene(yaml, style + ".yaml");
}

struct Plan {
  World world;
  std::vector<Keyframe> keyframes;
};

Plan plan(const SceneDescription& s) {
  Rng rng(s.seed);
  Plan p{buildWorld(s, rng), {}};
  const std::vector<Waypoint> route = planRoute(p.world, s.trajectory, rng);
  p.keyframes = sampleKeyframes(p.world, route, s.trajectory);
  placeObjects(p.world, route, s.objects, rng);
  return p;
}

// Whether the segment a-b (at sensor height on `floor`) passes through a wall solid.
bool throughWall(const World& w, int floor, const Vector2& a, const Vector2& b, double z) {
  for (const Solid& s : w.solids) {
    if (s.kind != SurfaceKind::Wall || s.floor != floor || z < s.box.min.z() || z > s.box.max.z()) continue;
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.02));
    for (int i = 0; i <= n; ++i) {
      const Vector2 p = a + (b - a) * (static_cast<double>(i) / n);
      const Vector2 q = w.frames[s.frame].fromBuilding(p);
      if (s.box.contains(Vector3(q.x(), q.y(), z), -1e-6)) return true;
    }
  }
  return false;
}

const char* kStyles[] = {"corridor", "suites", "enfilade", "hall", "turning", "mixed"};

}  // namespace

TEST(FloorPlans, EveryStyleTilesItsFloorAndTheRouteVisitsEveryRoomThroughDoors) {
  for (const char* style : kStyles) {
    for (std::uint64_t seed : {1, 2, 3, 4}) {
      SCOPED_TRACE(std::string(style) + " seed " + std::to_string(seed));
      const Plan p = plan(scene(style, seed));
      const World& w = p.world;
      double total = 0;
      for (const Room& r : w.rooms) {
        const std::vector<Vector2> a = outline(r.parts);
        total += polygonArea(a);
        for (const Room& o : w.rooms) {
          if (o.id > r.id && o.floor == r.floor) {
            EXPECT_NEAR(intersectionArea(a, outline(o.parts)), 0, 1e-9);
          }
        }
        if (r.type == RoomType::Room && area(r.parts) < 4.0) {
          EXPECT_EQ(r.use, RoomUse::Storage) << r.name;
        }
      }
      EXPECT_LE(total, 2 * 30 * 12.2 + 1e-6);  // two floors of 30 x 12.2 m
      EXPECT_GE(total, 0.8 * 2 * 30 * 12.2);
      std::vector<bool> visited(w.rooms.size(), false);
      for (const Keyframe& k : p.keyframes) {
        if (k.room >= 0) visited[k.room] = true;
      }
      for (const Room& r : w.rooms) EXPECT_TRUE(visited[r.id]) << r.name << " is never visited";
      const double z = [&](int floor) { return w.floors[floor].elevation + 1.2; }(0);
      for (std::size_t i = 1; i < p.keyframes.size(); ++i) {
        const Keyframe &a = p.keyframes[i - 1], &b = p.keyframes[i];
        if (a.floor != b.floor || a.floor != 0) continue;
        EXPECT_FALSE(throughWall(w, 0, a.pose.translation().head<2>(), b.pose.translation().head<2>(), z))
            << "keyframes " << i - 1 << "-" << i;
      }
    }
  }
}

// A building with a wing turned by `angle` degrees.
SceneDescription wingScene(double angle, std::uint64_t seed, int floors = 2) {
  SceneDescription s = scene(floors > 1 ? "mixed" : "corridor", seed, floors);
  s.building.wing = WingSpec{};
  s.building.wing->angle_deg = angle;
  return s;
}

TEST(FloorPlans, AWingTurnedAgainstTheBuildingJoinsItThroughAPassage) {
  for (double angle : {30.0, -45.0, 60.0}) {
    for (std::uint64_t seed : {1, 2}) {
      SCOPED_TRACE("angle " + std::to_string(angle) + " seed " + std::to_string(seed));
      const Plan p = plan(wingScene(angle, seed));
      const World& w = p.world;
      ASSERT_EQ(w.frames.size(), 2u);
      EXPECT_NEAR(w.frames[1].yaw, deg2rad(angle), 1e-12);
      const WingSpec spec;
      int wing_rooms = 0;
      std::vector<bool> visited(w.rooms.size(), false);
      for (const Keyframe& k : p.keyframes) {
        if (k.room >= 0) visited[k.room] = true;
      }
      for (const Room& r : w.rooms) {
        EXPECT_TRUE(visited[r.id]) << r.name << " is never visited";
        if (r.frame != 1) continue;
        ++wing_rooms;
        // Its walls' planes stand at the wing's angle to the building's axes.
        for (int id : r.walls) {
          const Vector3& n = w.planes[id].plane.normal();
          EXPECT_NEAR(std::abs(n.x() * n.y()), std::abs(std::sin(deg2rad(angle)) * std::cos(deg2rad(angle))), 1e-9);
        }
        // The wing stands outside the building (x < 0), but for the end of the passage.
        if (r.type == RoomType::Room) {
          for (const Vector2& corner : outline(r.parts)) EXPECT_LT(w.frames[1].toBuilding(corner).x(), -0.3);
        }
      }
      EXPECT_EQ(wing_rooms, 2 * (spec.rooms + 1));  // rooms and corridor, on each floor
      const auto passages = std::count_if(w.doors.begin(), w.doors.end(), [](const Door& d) { return !d.lintel; });
      EXPECT_EQ(passages, 2);
      EXPECT_EQ(w.openings.size(), 2u);
      // The route never walks through a wall, in the building or in the wing.
      const double z = w.floors[0].elevation + 1.2;
      for (std::size_t i = 1; i < p.keyframes.size(); ++i) {
        const Keyframe &a = p.keyframes[i - 1], &b = p.keyframes[i];
        if (a.floor != b.floor || a.floor != 0) continue;
        EXPECT_FALSE(throughWall(w, 0, a.pose.translation().head<2>(), b.pose.translation().head<2>(), z))
            << "keyframes " << i - 1 << "-" << i;
      }
      // Objects in the wing stand in its frame, inside their rooms.
      for (const Object& o : w.objects) {
        if (w.rooms[o.room].frame != 1) continue;
        EXPECT_EQ(o.frame, 1);
        EXPECT_TRUE(contains(w.rooms[o.room].parts, o.box.center().head<2>()));
      }
    }
  }
  SceneDescription narrow = wingScene(60, 1, 1);
  narrow.building.wing->passage_width = 3.0;
  Rng rng(1);
  try {
    buildWorld(narrow, rng);
    FAIL() << "a passage wider than the wall it runs into was built";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("building.wing: its passage needs"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      parseScene("building: {wing: {angle_deg: 5}}\nfloors: [{height: 3, generate: {style: corridor}}]", "w.yaml"),
      ParseError);
}

TEST(FloorPlans, ARoomsFurnitureSaysItsUse) {
  // Labels as DatasetInfo::class_names has them: chair, table, sofa, bed, monitor, plant, cabinet.
  enum { kChair, kTable, kSofa, kBed };
  for (const char* style : kStyles) {
    for (std::uint64_t seed : {1, 2, 3}) {
      SCOPED_TRACE(std::string(style) + " seed " + std::to_string(seed));
      const Plan p = plan(scene(style, seed));
      std::vector<std::array<int, 4>> count(p.world.rooms.size(), {0, 0, 0, 0});
      for (const Object& o : p.world.objects) {
        if (o.label <= kBed) ++count[static_cast<std::size_t>(o.room)][static_cast<std::size_t>(o.label)];
      }
      for (const Room& r : p.world.rooms) {
        const auto& c = count[static_cast<std::size_t>(r.id)];
        if (r.type != RoomType::Room || area(r.parts) < 4.0 || area(r.parts) > 60.0) continue;
        const bool empty = std::all_of(p.world.objects.begin(), p.world.objects.end(),
                                       [&](const Object& o) { return o.room != r.id; });
        if (empty) continue;  // nothing fitted at all
        switch (r.use) {
          case RoomUse::Office: EXPECT_GE(c[kTable], 1) << r.name; break;
          case RoomUse::Meeting: EXPECT_TRUE(c[kTable] >= 1 && c[kChair] >= 2) << r.name; break;
          case RoomUse::Lounge: EXPECT_GE(c[kSofa], 1) << r.name; break;
          case RoomUse::Bedroom: EXPECT_GE(c[kBed], 1) << r.name; break;
          default: ADD_FAILURE() << r.name << " of use " << toString(r.use);
        }
      }
    }
  }
}

TEST(FloorPlans, EachStyleHasItsMark) {
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto count = [](const World& w, auto&& pred) { return std::count_if(w.rooms.begin(), w.rooms.end(), pred); };
    const World suites = plan(scene("suites", seed, 1)).world;
    int corridor = -1;
    for (const Room& r : suites.rooms) corridor = r.type == RoomType::Corridor ? r.id : corridor;
    std::vector<bool> opens(suites.rooms.size(), false);
    for (const Door& d : suites.doors) {
      if (d.room_a == corridor || d.room_b == corridor) opens[d.room_a == corridor ? d.room_b : d.room_a] = true;
    }
    const auto behind =
        count(suites, [&](const Room& r) { return r.type == RoomType::Room && area(r.parts) >= 4.0 && !opens[r.id]; });
    EXPECT_GE(behind, 2) << "suites: rooms reached only through other rooms";

    const World enfilade = plan(scene("enfilade", seed, 1)).world;
    EXPECT_EQ(count(enfilade, [](const Room& r) { return r.type == RoomType::Corridor; }), 0);

    const World hall = plan(scene("hall", seed, 1)).world;
    EXPECT_EQ(count(hall, [](const Room& r) { return r.type == RoomType::Room && area(r.parts) >= 80; }), 1);

    const World turning = plan(scene("turning", seed, 1)).world;
    for (const Room& r : turning.rooms) {
      if (r.type == RoomType::Corridor) {
        EXPECT_EQ(outline(r.parts).size(), r.parts.front().min_x > 0 ? 6u : 8u);
      }
    }
    const World closets = plan(scene("corridor", seed, 1)).world;
    EXPECT_GE(count(closets, [](const Room& r) { return r.parts.size() > 1; }), 1) << "L- or U-shaped rooms";
    EXPECT_GE(count(closets, [](const Room& r) { return area(r.parts) < 4.0; }), 1) << "closets";
  }
}

TEST(FloorPlans, TheSameSeedGivesTheSameBuilding) {
  const Plan a = plan(scene("mixed", 9)), b = plan(scene("mixed", 9));
  ASSERT_EQ(a.world.rooms.size(), b.world.rooms.size());
  for (std::size_t i = 0; i < a.world.rooms.size(); ++i) {
    EXPECT_EQ(outline(a.world.rooms[i].parts), outline(b.world.rooms[i].parts));
  }
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  EXPECT_TRUE(a.keyframes.back().pose.translation() == b.keyframes.back().pose.translation());
}

TEST(FloorPlans, ExplicitPolygonRoomsBuildWithAWallPerSide) {
  const SceneDescription s = parseScene(R"(
name: polygon
floors:
  - height: 3
    rooms:
      - {name: L, polygon: [[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]}
      - {name: B, min: [3, 3], size: [3, 3]}
    doors:
      - {rooms: [L, B]}
)",
                                        "polygon.yaml");
  Rng rng(1);
  const World w = buildWorld(s, rng);
  ASSERT_EQ(w.rooms.size(), 2u);
  EXPECT_EQ(w.rooms[0].parts.size(), 2u);
  EXPECT_EQ(w.rooms[0].walls.size(), 6u);
  EXPECT_NEAR(area(w.rooms[0].parts), 27.0, 1e-12);
  // The door is on the longer of the two walls the rooms share (they are equal: the first line in order).
  ASSERT_EQ(w.doors.size(), 1u);
  EXPECT_THROW(parseScene("floors: [{height: 3, rooms: [{name: A, polygon: [[0, 0], [2, 1], [0, 2]]}]}]", "bad.yaml"),
               ParseError);
  try {
    parseScene("floors: [{height: 3, rooms: [{name: A, polygon: [[0, 0], [4, 1], [4, 4], [0, 4]]}]}]", "bad.yaml");
    FAIL() << "a slanted edge was taken";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("floors[0].rooms[0].polygon: edge 0 is neither along x nor along y"),
              std::string::npos)
        << e.what();
  }
  try {
    parseScene("floors: [{height: 3, generate: {style: spiral}}]", "bad.yaml");
    FAIL() << "an unknown style was taken";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("'spiral' is not a style (corridor, suites"), std::string::npos) << e.what();
  }
}

TEST(FloorPlans, ACorridorRowOfMoreRoomsThanItsLengthHoldsIsRefusedAtItsLine) {
  const std::string floor = "    generate: {style: STYLE, length: 30, rooms: [2, 1000000], room_width: [3.5, 9]}\n";
  const auto scene = [&](const std::string& style) {
    std::string f = floor;
    f.replace(f.find("STYLE"), 5, style);
    return "name: many\nfloors:\n  - height: 3\n" + f;
  };
  for (const char* style : {"corridor", "mixed"}) {
    try {
      parseScene(scene(style), "many.yaml");
      FAIL() << style << ": 10^6 rooms 3.5 m wide were taken for a 30 m row";
    } catch (const ParseError& e) {
      EXPECT_EQ(e.line(), 4u);
      EXPECT_EQ(e.message(),
                "floors[0].generate.rooms: 1000000 rooms at least 3.5 m wide do not fit in the length, 30 m (the " +
                    std::string(style) + " style lays them all along it)");
    }
  }
  // The other styles fit the count to the length: the same row is a building.
  Rng rng(1);
  const World w = buildWorld(parseScene(scene("suites"), "many.yaml"), rng);
  EXPECT_GT(w.rooms.size(), 4u);
}

}  // namespace strata::sim
