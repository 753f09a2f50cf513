// People who stand still and then move: stop-and-go walkers, groups and sitters, their schedules in the world and in
// the ground truth, and the scene file's limits on them.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/sim/simulator.h"

namespace strata::sim {
namespace {

SceneDescription officeWith(const std::string& people) {
  return parseScene(builtinSceneYaml("office") + people, "office with people");
}

const Simulation& crowded() {
  static const Simulation s = simulate(officeWith(
      "people: {count: 2, speed: 1.0, stop_and_go: 3, stand_seconds: 15, groups: 2, group_size: 3, sitters: 3, "
      "sit_seconds: 60}\n"));
  return s;
}

std::vector<const Person*> ofKind(const World& w, PersonKind kind) {
  std::vector<const Person*> out;
  for (const Person& p : w.people) {
    if (p.kind == kind) out.push_back(&p);
  }
  return out;
}

double duration(const Simulation& s) { return s.keyframes.back().time; }

}  // namespace

TEST(People, EveryKindIsPlacedWithItsOwnIdAndScheduleToTheEnd) {
  const World& w = crowded().world;
  ASSERT_EQ(w.people.size(), 2u + 3u + 6u + 3u);
  for (std::size_t i = 0; i < w.people.size(); ++i) EXPECT_EQ(w.people[i].id, static_cast<int>(i));
  EXPECT_EQ(ofKind(w, PersonKind::Walker).size(), 2u);
  EXPECT_EQ(ofKind(w, PersonKind::StopAndGo).size(), 3u);
  EXPECT_EQ(ofKind(w, PersonKind::Group).size(), 6u);
  EXPECT_EQ(ofKind(w, PersonKind::Sitter).size(), 3u);
  for (const Person& p : w.people) {
    if (p.kind == PersonKind::Walker) {
      EXPECT_TRUE(p.legs.empty());
      continue;
    }
    ASSERT_FALSE(p.legs.empty());
    EXPECT_EQ(p.legs.front().t0, 0);
    EXPECT_GE(p.legs.back().t1, duration(crowded()));
    for (std::size_t i = 1; i < p.legs.size(); ++i) {
      EXPECT_DOUBLE_EQ(p.legs[i].t0, p.legs[i - 1].t1);
      EXPECT_EQ(p.legs[i].from, p.legs[i - 1].to);  // no jumps
    }
  }
}

TEST(People, AStopAndGoWalkerStandsStillThenWalksOn) {
  for (const Person* p : ofKind(crowded().world, PersonKind::StopAndGo)) {
    const PersonLeg& stand = p->legs.front();
    ASSERT_FALSE(stand.moving());
    ASSERT_GT(stand.t1, stand.t0);
    const double mid = 0.5 * (stand.t0 + stand.t1);
    EXPECT_FALSE(p->movingAt(mid));
    EXPECT_EQ(p->positionAt(stand.t0), p->positionAt(stand.t1));
    const PersonLeg& walk = p->legs[1];
    ASSERT_TRUE(walk.moving());
    const double t = 0.5 * (walk.t0 + walk.t1);
    EXPECT_TRUE(p->movingAt(t));
    // At its walking speed, on its corridor's line.
    EXPECT_NEAR((walk.to - walk.from).norm() / (walk.t1 - walk.t0), p->speed, 1e-9);
    const Vector2 a = p->path.front(), b = p->path.back(), x = p->positionAt(t);
    const Vector2 u = (b - a).normalized();
    EXPECT_NEAR(std::abs((x - a).x() * u.y() - (x - a).y() * u.x()), 0, 1e-9);
  }
}

TEST(People, AGroupStandsTogetherThenDisperses) {
  const std::vector<const Person*> members = ofKind(crowded().world, PersonKind::Group);
  // The first group: ids in a row, together (within the ring's diameter) until they leave, farther apart after.
  const std::vector<const Person*> first(members.begin(), members.begin() + 3);
  const double leave = first.front()->legs.front().t1;
  for (const Person* p : first) {
    EXPECT_DOUBLE_EQ(p->legs.front().t1, leave);
    for (const Person* q : first) {
      EXPECT_LE((p->positionAt(0) - q->positionAt(0)).norm(), 1.2 + 1e-9);
      EXPECT_EQ(p->floor, q->floor);
    }
    EXPECT_FALSE(p->movingAt(0.5 * leave));
    EXPECT_TRUE(p->movingAt(leave + 0.1));
  }
  double spread = 0;
  const double apart = first.front()->legs[1].t1;  // the first member has arrived out
  for (const Person* p : first) spread = std::max(spread, (p->positionAt(apart) - first[0]->positionAt(apart)).norm());
  EXPECT_GT(spread, 1.2);
}

TEST(People, ASitterIsSeatedAtItsDeskThenComesBack) {
  for (const Person* p : ofKind(crowded().world, PersonKind::Sitter)) {
    EXPECT_NEAR(p->size.z(), 1.3, 1e-12);
    const Vector2 seat = p->positionAt(0);
    EXPECT_FALSE(p->movingAt(0.5 * p->legs.front().t1));
    ASSERT_GE(p->legs.size(), 4u);
    EXPECT_GE((p->legs[1].to - seat).norm(), 0.5);  // out
    EXPECT_EQ(p->legs[3].to, seat);                 // and back
  }
}

TEST(People, TheGroundTruthRecordsWhenEachPersonMoves) {
  const Simulation& s = crowded();
  const GroundTruth& g = *s.dataset.truth;
  ASSERT_EQ(g.people.size(), s.world.people.size());
  for (std::size_t i = 0; i < g.people.size(); ++i) {
    const Person& p = s.world.people[i];
    const GroundTruth::Person& t = g.people[i];
    EXPECT_EQ(t.kind, p.kind);
    ASSERT_EQ(t.legs.size(), p.legs.size());
    for (double time = 0; time < duration(s); time += 7.3) EXPECT_EQ(t.movingAt(time), p.movingAt(time)) << i;
  }
  // And back from disk.
  const std::string dir = ::testing::TempDir() + "strata_people_truth";
  writeDataset(dir, s.dataset);
  const Dataset back = readDataset(dir);
  ASSERT_EQ(back.truth->people.size(), g.people.size());
  for (std::size_t i = 0; i < g.people.size(); ++i) {
    EXPECT_EQ(back.truth->people[i].kind, g.people[i].kind);
    ASSERT_EQ(back.truth->people[i].legs.size(), g.people[i].legs.size());
    for (std::size_t k = 0; k < g.people[i].legs.size(); ++k) {
      EXPECT_EQ(back.truth->people[i].legs[k].from, g.people[i].legs[k].from);
      EXPECT_EQ(back.truth->people[i].legs[k].t1, g.people[i].legs[k].t1);
    }
  }
}

TEST(People, SchedulesFollowTheSeed) {
  const Simulation again = simulate(officeWith(
      "people: {count: 2, speed: 1.0, stop_and_go: 3, stand_seconds: 15, groups: 2, group_size: 3, sitters: 3, "
      "sit_seconds: 60}\n"));
  ASSERT_EQ(again.world.people.size(), crowded().world.people.size());
  for (std::size_t i = 0; i < again.world.people.size(); ++i) {
    EXPECT_EQ(again.world.people[i].legs.size(), crowded().world.people[i].legs.size());
    EXPECT_EQ(again.world.people[i].positionAt(100), crowded().world.people[i].positionAt(100));
  }
}

TEST(People, TheSceneFileBoundsThem) {
  EXPECT_NO_THROW(officeWith("people: {count: 60}\n"));  // two floors: 30 each
  try {
    officeWith("people: {count: 20, groups: 10, group_size: 5}\n");
    FAIL() << "70 people on two floors";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 30 people per floor"), std::string::npos) << e.what();
  }
  EXPECT_THROW(officeWith("people: {group_size: 0}\n"), ParseError);
  EXPECT_THROW(officeWith("people: {stand_seconds: -1}\n"), ParseError);
  EXPECT_THROW(officeWith("people: {dancers: 3}\n"), ParseError);
}

TEST(People, DamagedSchedulesNameTheFileAndProblem) {
  const std::string dir = ::testing::TempDir() + "strata_people_damaged";
  writeDataset(dir, crowded().dataset);
  const std::string world = dir + "/groundtruth/world.json";
  std::stringstream text;
  text << std::ifstream(world).rdbuf();
  const nlohmann::json good = nlohmann::json::parse(text.str());
  const std::size_t sitter = crowded().world.people.size() - 1;
  const auto expectRefused = [&](const std::function<void(nlohmann::json&)>& damage, const std::string& problem) {
    nlohmann::json j = good;
    damage(j);
    std::ofstream(world, std::ios::trunc) << j.dump();
    try {
      readDataset(dir);
      ADD_FAILURE() << "accepted: " << problem;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("world.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  };
  expectRefused([&](nlohmann::json& j) { j["people"][sitter]["kind"] = "dancer"; }, "kind");
  expectRefused([&](nlohmann::json& j) { j["people"][sitter]["legs"][0] = {1, 2, 3}; }, "leg is [t0, t1");
  expectRefused([&](nlohmann::json& j) { j["people"][sitter]["legs"][0][1] = -5.0; }, "follow each other");
  expectRefused([&](nlohmann::json& j) { j["people"][sitter]["legs"][1][0] = 1e9; }, "follow each other");
  expectRefused([&](nlohmann::json& j) { j["people"][sitter]["legs"] = nlohmann::json::array(); }, "needs a path");
  // Older datasets (no kind, no legs) have walkers.
  nlohmann::json old = good;
  for (auto& p : old["people"]) p.erase("kind"), p.erase("legs");
  for (std::size_t i = old["people"].size(); i-- > 2;) old["people"].erase(i);
  std::ofstream(world, std::ios::trunc) << old.dump();
  const Dataset back = readDataset(dir);
  ASSERT_EQ(back.truth->people.size(), 2u);
  EXPECT_EQ(back.truth->people[0].kind, PersonKind::Walker);
  EXPECT_TRUE(back.truth->people[0].movingAt(10));
}

}  // namespace strata::sim
