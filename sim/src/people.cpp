// People: walkers going back and forth along the corridors (the first kind, kept as it was), and people who stand
// still long enough to be mapped and then move: stop-and-go walkers, groups gathered in the largest rooms, sitters at
// their desks. Every schedule is drawn from the scene's seed.
#include <algorithm>
#include <cmath>

#include "strata/sim/trajectory.h"

namespace strata::sim {
namespace {

constexpr double kGroupRadius = 0.6;  // [m] from a group's centre to its members
constexpr double kSitterHeight = 1.3;  // [m] a seated person's box

double exponential(Rng& rng, double mean) { return -mean * std::log(1 - rng.uniform()); }

const Rect& largestPart(const Room& r) {
  return *std::max_element(r.parts.begin(), r.parts.end(), [](const Rect& a, const Rect& b) {
    return a.width() * a.depth() < b.width() * b.depth();
  });
}

Vector2 centreOf(const Rect& q) { return {0.5 * (q.min_x + q.max_x), 0.5 * (q.min_y + q.max_y)}; }

// Clamped into the rectangle, `margin` in from its walls.
Vector2 inside(const Rect& q, const Vector2& p, double margin) {
  const double mx = std::min(margin, 0.5 * q.width()), my = std::min(margin, 0.5 * q.depth());
  return {std::clamp(p.x(), q.min_x + mx, q.max_x - mx), std::clamp(p.y(), q.min_y + my, q.max_y - my)};
}

// A schedule under construction: legs back to back from t = 0 until the horizon.
class Schedule {
 public:
  Schedule(Vector2 start, double speed, double horizon) : at_(start), speed_(speed), horizon_(horizon) {}
  bool open() const { return t_ < horizon_; }
  void stand(double seconds) { add(at_, std::max(1.0, seconds)); }
  void walkTo(const Vector2& p) { add(p, (p - at_).norm() / speed_); }
  std::vector<PersonLeg> legs() && {
    if (legs_.empty()) stand(0);
    return std::move(legs_);
  }

 private:
  void add(const Vector2& to, double seconds) {
    legs_.push_back({t_, t_ + seconds, at_, to});
    t_ += seconds;
    at_ = to;
  }
  Vector2 at_;
  double speed_, horizon_, t_ = 0;
  std::vector<PersonLeg> legs_;
};

class PeoplePlacer {
 public:
  PeoplePlacer(World& world, const PeopleSpec& spec, double horizon, Rng& rng)
      : w_(world), spec_(spec), horizon_(horizon), rng_(rng) {
    for (const Room& r : world.rooms) {
      if (r.type == RoomType::Corridor) corridors_.push_back(&r);
      if (r.type == RoomType::Room) rooms_.push_back(&r);
    }
    if (corridors_.empty()) corridors_ = rooms_;
    // The largest rooms first (open halls, meeting rooms): where people gather.
    halls_ = rooms_;
    std::stable_sort(halls_.begin(), halls_.end(), [](const Room* a, const Room* b) {
      const Rect &x = largestPart(*a), &y = largestPart(*b);
      return x.width() * x.depth() > y.width() * y.depth();
    });
  }

  void place() {
    if (corridors_.empty()) return;
    for (int i = 0; i < spec_.count; ++i) w_.people.push_back(walker(i));
    for (int i = 0; i < spec_.stop_and_go; ++i) w_.people.push_back(stopAndGo(spec_.count + i));
    if (halls_.empty()) return;
    for (int g = 0; g < spec_.groups; ++g) group(*halls_[static_cast<std::size_t>(g) % halls_.size()]);
    for (int i = 0; i < spec_.sitters; ++i) sitter(*rooms_[static_cast<std::size_t>(i) % rooms_.size()]);
  }

 private:
  Person started(const Room& r, PersonKind kind) {
    Person p;
    p.id = static_cast<int>(w_.people.size());
    p.floor = r.floor;
    p.kind = kind;
    p.speed = spec_.speed * rng_.uniform(0.8, 1.2);
    return p;
  }

  // Walk the long axis of the corridor's largest part, off its centre line so that the robot passes them.
  Person walker(int i) {
    const Room& r = *corridors_[static_cast<std::size_t>(i) % corridors_.size()];
    Person p;
    p.id = static_cast<int>(w_.people.size());
    p.floor = r.floor;
    const Rect& q = largestPart(r);
    const bool along_x = q.width() >= q.depth();
    const double offset = (rng_.uniform() < 0.5 ? -1 : 1) * std::min(0.6, 0.25 * std::min(q.width(), q.depth()));
    const Vector2 c = centreOf(q);
    const double half = 0.5 * (along_x ? q.width() : q.depth()) - 1.0;
    const Vector2 axis = along_x ? Vector2(1, 0) : Vector2(0, 1), side = along_x ? Vector2(0, 1) : Vector2(1, 0);
    const Frame& frame = w_.frames[r.frame];
    p.path = {frame.toBuilding(Vector2(c - half * axis + offset * side)),
              frame.toBuilding(Vector2(c + half * axis + offset * side))};
    p.speed = spec_.speed * rng_.uniform(0.8, 1.2);
    p.phase = rng_.uniform(0, 4 * half);
    return p;
  }

  // A walker's line, walked 2-8 m at a time with a stand (exponential, mean stand_seconds) between.
  Person stopAndGo(int i) {
    Person p = walker(i);
    p.kind = PersonKind::StopAndGo;
    const Vector2 a = p.path.front(), b = p.path.back();
    const double length = (b - a).norm();
    double s = std::fmod(p.phase, 2 * std::max(length, 1e-9));
    bool forward = s <= length;
    s = forward ? s : 2 * length - s;
    const auto at = [&](double x) { return a + (length > 0 ? x / length : 0.0) * (b - a); };
    Schedule schedule(at(s), p.speed, horizon_);
    while (schedule.open()) {
      schedule.stand(exponential(rng_, spec_.stand_seconds));
      double step = rng_.uniform(2, 8);
      while (step > 0 && length > 0) {  // back and forth along the line, turning at its ends
        const double room = forward ? length - s : s;
        const double go = std::min(step, room);
        s += forward ? go : -go;
        step -= go;
        schedule.walkTo(at(s));
        if (go >= room) forward = !forward;
      }
    }
    p.legs = std::move(schedule).legs();
    return p;
  }

  // group_size people in a ring around the room's centre, standing for a drawn time (mean stand_seconds), then
  // each walking a few metres out, standing there a while and coming back, together.
  void group(const Room& r) {
    const Rect& q = largestPart(r);
    const Frame& frame = w_.frames[r.frame];
    const Vector2 c = centreOf(q);
    const double turn = rng_.uniform(0, 2 * M_PI);
    std::vector<Schedule> members;
    std::vector<Person> people;
    std::vector<Vector2> spots, away;
    for (int j = 0; j < spec_.group_size; ++j) {
      const double a = turn + 2 * M_PI * j / spec_.group_size;
      const Vector2 u(std::cos(a), std::sin(a));
      people.push_back(started(r, PersonKind::Group));
      w_.people.push_back(people.back());  // reserve its id
      spots.push_back(frame.toBuilding(inside(q, c + kGroupRadius * u, 0.4)));
      away.push_back(frame.toBuilding(inside(q, c + rng_.uniform(2.0, 4.0) * u, 0.4)));
      members.emplace_back(spots.back(), people.back().speed, horizon_);
    }
    while (members.front().open()) {
      const double together = exponential(rng_, spec_.stand_seconds), apart = rng_.uniform(5, 20);
      for (std::size_t j = 0; j < members.size(); ++j) {
        members[j].stand(together);
        members[j].walkTo(away[j]);
        members[j].stand(apart);
        members[j].walkTo(spots[j]);
      }
    }
    for (std::size_t j = 0; j < members.size(); ++j) {
      people[j].legs = std::move(members[j]).legs();
      w_.people[static_cast<std::size_t>(people[j].id)] = people[j];
    }
  }

  // Seated at a desk (a quarter of the room in from a corner) for a drawn time (mean sit_seconds), then walking
  // 2-4 m away, standing there a while and coming back.
  void sitter(const Room& r) {
    Person p = started(r, PersonKind::Sitter);
    p.size.z() = kSitterHeight;
    const Rect& q = largestPart(r);
    const Frame& frame = w_.frames[r.frame];
    const Vector2 c = centreOf(q);
    const double sx = rng_.uniform() < 0.5 ? -0.25 : 0.25, sy = rng_.uniform() < 0.5 ? -0.25 : 0.25;
    const Vector2 seat = inside(q, c + Vector2(sx * q.width(), sy * q.depth()), 0.5);  // in the room's frame
    Schedule schedule(frame.toBuilding(seat), p.speed, horizon_);
    while (schedule.open()) {
      schedule.stand(exponential(rng_, spec_.sit_seconds));
      const double a = rng_.uniform(0, 2 * M_PI), out = rng_.uniform(2, 4);
      schedule.walkTo(frame.toBuilding(inside(q, seat + out * Vector2(std::cos(a), std::sin(a)), 0.4)));
      schedule.stand(rng_.uniform(3, 15));
      schedule.walkTo(frame.toBuilding(seat));
    }
    p.legs = std::move(schedule).legs();
    w_.people.push_back(p);
  }

  World& w_;
  const PeopleSpec& spec_;
  double horizon_;
  Rng& rng_;
  std::vector<const Room*> corridors_, rooms_, halls_;
};

}  // namespace

void placePeople(World& world, const PeopleSpec& spec, double horizon, Rng& rng) {
  PeoplePlacer(world, spec, horizon, rng).place();
}

}  // namespace strata::sim
