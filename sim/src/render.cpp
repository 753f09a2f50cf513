#include "strata/sim/render.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "strata/core/angles.h"
#include "strata/core/atomic_file.h"
#include "strata/core/errors.h"

namespace strata::sim {
namespace {

struct Colour {
  double r, g, b;
};

Colour classColour(int label) {
  static const Colour colours[] = {{0.90, 0.49, 0.13}, {0.55, 0.34, 0.16}, {0.20, 0.50, 0.80}, {0.60, 0.30, 0.70},
                                   {0.15, 0.15, 0.15}, {0.20, 0.65, 0.25}, {0.50, 0.50, 0.55}, {0.85, 0.10, 0.10}};
  return colours[std::clamp(label, 0, 7)];
}

Colour roomColour(const Room& r) {
  if (r.type == RoomType::Corridor) return {0.90, 0.90, 0.90};
  if (r.type == RoomType::Stairs) return {0.98, 0.93, 0.70};
  static const Colour pastel[] = {{0.86, 0.93, 0.98}, {0.90, 0.97, 0.88}, {0.99, 0.91, 0.88},
                                  {0.95, 0.90, 0.98}, {0.99, 0.97, 0.86}, {0.88, 0.96, 0.95}};
  return pastel[r.id % 6];
}

class FloorPlan {
 public:
  FloorPlan(const Simulation& s, int floor) : s_(s), w_(s.world), floor_(floor) {
    min_ = Vector2(1e300, 1e300);
    max_ = -min_;
    for (const Room& r : w_.rooms) {
      const Rect b = r.bounds();
      for (const Vector2& corner : {Vector2(b.min_x, b.min_y), Vector2(b.max_x, b.min_y), Vector2(b.min_x, b.max_y),
                                    Vector2(b.max_x, b.max_y)}) {
        const Vector2 q = w_.frames[r.frame].toBuilding(corner);
        min_ = min_.cwiseMin(q);
        max_ = max_.cwiseMax(q);
      }
    }
    scale_ = std::min(1600.0 / (max_.x() - min_.x()), 1000.0 / (max_.y() - min_.y()));
    width_ = static_cast<int>((max_.x() - min_.x()) * scale_) + 2 * kMargin;
    height_ = static_cast<int>((max_.y() - min_.y()) * scale_) + 2 * kMargin + kHeader + kLegend;
  }

  void write(const std::string& path) {
    const std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> image(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_), cairo_surface_destroy);
    cairo_surface_t* surface = image.get();
    cr_ = cairo_create(surface);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    rooms();
    stairs();
    walls();
    objects();
    people();
    trajectory();
    labels();
    header();
    legend();
    cairo_destroy(cr_);
    cairo_surface_flush(surface);
    writePngAtomically(path, cairo_image_surface_get_data(surface), cairo_image_surface_get_width(surface),
                       cairo_image_surface_get_height(surface), cairo_image_surface_get_stride(surface));
  }

 private:
  static constexpr int kMargin = 40, kHeader = 50, kLegend = 60;

  // Building x to the right, y up.
  double px(double x) const { return kMargin + (x - min_.x()) * scale_; }
  double py(double y) const { return kHeader + kMargin + (max_.y() - y) * scale_; }

  void rect(double x0, double y0, double x1, double y1) {
    cairo_rectangle(cr_, px(x0), py(y1), (x1 - x0) * scale_, (y1 - y0) * scale_);
  }
  // A rectangle axis-aligned in a frame of the building (a path, to fill or stroke).
  void rect(int frame, double x0, double y0, double x1, double y1) {
    const Frame& f = w_.frames[frame];
    if (frame == 0) return rect(x0, y0, x1, y1);
    const Vector2 corners[] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    for (int i = 0; i < 4; ++i) {
      const Vector2 q = f.toBuilding(corners[i]);
      if (i == 0) cairo_move_to(cr_, px(q.x()), py(q.y()));
      else cairo_line_to(cr_, px(q.x()), py(q.y()));
    }
    cairo_close_path(cr_);
  }

  void colour(const Colour& c, double alpha = 1) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha); }

  void rooms() {
    for (const Room& r : w_.rooms) {
      if (r.floor != floor_) continue;
      colour(roomColour(r));
      for (const Rect& q : r.parts) rect(r.frame, q.min_x, q.min_y, q.max_x, q.max_y);
      cairo_fill(cr_);
    }
  }

  void stairs() {
    cairo_set_line_width(cr_, 1);
    for (const Solid& s : w_.solids) {
      if (s.kind != SurfaceKind::Stairs || s.floor != floor_) continue;
      colour({0.6, 0.5, 0.2});
      rect(s.box.min.x(), s.box.min.y(), s.box.max.x(), s.box.max.y());
      cairo_stroke(cr_);
    }
  }

  void walls() {
    const double door_level = w_.floors[floor_].elevation + 0.5;
    colour({0.15, 0.15, 0.15});
    for (const Solid& s : w_.solids) {
      // Lintels start above the doors; leaving them out shows the openings.
      if (s.kind != SurfaceKind::Wall || s.floor != floor_ || s.box.min.z() > door_level) continue;
      rect(s.frame, s.box.min.x(), s.box.min.y(), s.box.max.x(), s.box.max.y());
      cairo_fill(cr_);
    }
    colour({0.55, 0.35, 0.15});
    cairo_set_line_width(cr_, 2);
    for (const Door& d : w_.doors) {
      if (d.floor != floor_) continue;
      // The door leaf as a quarter circle from one jamb.
      const Frame& f = w_.frames[d.frame];
      const Vector2 along = f.rotate(d.wall_along_x ? Vector2(1, 0) : Vector2(0, 1));
      const Vector2 hinge = f.toBuilding(d.center) - 0.5 * d.width * along;
      const double start = (d.wall_along_x ? 0.0 : M_PI / 2) + f.yaw;
      cairo_new_sub_path(cr_);
      cairo_arc_negative(cr_, px(hinge.x()), py(hinge.y()), d.width * scale_, -start, -start - M_PI / 2);
      cairo_stroke(cr_);
    }
  }

  void objects() {
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr_, 10);
    for (const Object& o : w_.objects) {
      if (o.floor != floor_) continue;
      colour(classColour(o.label), 0.8);
      rect(o.frame, o.box.min.x(), o.box.min.y(), o.box.max.x(), o.box.max.y());
      cairo_fill_preserve(cr_);
      cairo_set_source_rgb(cr_, 0, 0, 0);
      cairo_set_line_width(cr_, 0.8);
      cairo_stroke(cr_);
      const std::string letter(1, static_cast<char>(std::toupper(classNames()[o.label][0])));
      cairo_set_source_rgb(cr_, 1, 1, 1);
      const Vector3 c = w_.frames[o.frame].toBuilding(o.box.center());
      cairo_move_to(cr_, px(c.x()) - 3, py(c.y()) + 4);
      cairo_show_text(cr_, letter.c_str());
    }
  }

  void people() {
    const double dash[] = {6, 4};
    for (const Person& p : w_.people) {
      if (p.floor != floor_) continue;
      colour(classColour(kPersonClass));
      cairo_set_line_width(cr_, 2);
      cairo_set_dash(cr_, dash, 2, 0);
      // A walker's line, or where a person's schedule takes them (each leg from its start to its end).
      std::vector<Vector2> route = p.path;
      if (route.empty()) {
        for (const PersonLeg& l : p.legs) route.insert(route.end(), {l.from, l.to});
      }
      for (std::size_t i = 0; i < route.size(); ++i) {
        if (i == 0) cairo_move_to(cr_, px(route[i].x()), py(route[i].y()));
        else cairo_line_to(cr_, px(route[i].x()), py(route[i].y()));
      }
      cairo_stroke(cr_);
      cairo_set_dash(cr_, nullptr, 0, 0);
      const Box b = p.boxAt(0, 0);
      cairo_arc(cr_, px(b.center().x()), py(b.center().y()), 0.3 * scale_, 0, 2 * M_PI);
      cairo_fill(cr_);
    }
  }

  void trajectory() {
    colour({0.10, 0.30, 0.95}, 0.75);
    cairo_set_line_width(cr_, 1.5);
    bool drawing = false;
    for (const Keyframe& k : s_.keyframes) {
      const Vector3& p = k.pose.translation();
      if (k.floor != floor_) {
        if (drawing) cairo_stroke(cr_);
        drawing = false;
        continue;
      }
      if (!drawing) cairo_move_to(cr_, px(p.x()), py(p.y()));
      else cairo_line_to(cr_, px(p.x()), py(p.y()));
      drawing = true;
    }
    if (drawing) cairo_stroke(cr_);
    for (const Keyframe& k : s_.keyframes) {
      if (k.floor != floor_) continue;
      const Vector3& p = k.pose.translation();
      cairo_arc(cr_, px(p.x()), py(p.y()), 1.6, 0, 2 * M_PI);
      cairo_fill(cr_);
    }
  }

  void text(double x, double y, const std::string& t, double size, bool centred) {
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, t.c_str(), &e);
    cairo_move_to(cr_, centred ? x - e.width / 2 : x, y);
    cairo_show_text(cr_, t.c_str());
  }

  void labels() {
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_source_rgb(cr_, 0.2, 0.2, 0.2);
    for (const Room& r : w_.rooms) {
      if (r.floor != floor_) continue;
      const Rect& q = r.parts.front();
      const Vector2 at = w_.frames[r.frame].toBuilding(
          Vector2(0.5 * (q.min_x + q.max_x), r.type == RoomType::Corridor ? q.min_y + 0.25 : q.max_y - 0.6));
      text(px(at.x()), py(at.y()), r.name + (r.type == RoomType::Room ? std::string(" (") + toString(r.use) + ")" : ""),
           13, true);
    }
  }

  void header() {
    int keyframes = 0, objects = 0, rooms = 0;
    for (const Keyframe& k : s_.keyframes) keyframes += k.floor == floor_;
    for (const Object& o : w_.objects) objects += o.floor == floor_;
    for (const Room& r : w_.rooms) rooms += r.floor == floor_ && r.type == RoomType::Room;
    char line[256];
    std::snprintf(line, sizeof line, "%s - floor %d (elevation %.2f m): %d rooms, %d objects, %d keyframes",
                  w_.name.c_str(), floor_, w_.floors[floor_].elevation, rooms, objects, keyframes);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_source_rgb(cr_, 0, 0, 0);
    text(kMargin, 30, line, 18, false);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    std::snprintf(line, sizeof line, "building frame (the building stands yawed %.0f deg in the world)",
                  rad2deg(w_.T_world_building.rotation().log().z()));
    text(kMargin, 48, line, 12, false);
  }

  void legend() {
    const double y = height_ - kLegend / 2.0;
    double x = kMargin;
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    for (int c = 0; c < static_cast<int>(classNames().size()); ++c) {
      colour(classColour(c));
      cairo_rectangle(cr_, x, y - 10, 14, 14);
      cairo_fill(cr_);
      cairo_set_source_rgb(cr_, 0, 0, 0);
      text(x + 18, y + 2, classNames()[c], 12, false);
      x += 90;
    }
    colour({0.10, 0.30, 0.95});
    cairo_rectangle(cr_, x, y - 4, 20, 3);
    cairo_fill(cr_);
    cairo_set_source_rgb(cr_, 0, 0, 0);
    text(x + 26, y + 2, "keyframes", 12, false);
    x += 110;
    // Scale bar: 5 m.
    cairo_set_line_width(cr_, 3);
    cairo_move_to(cr_, x, y);
    cairo_line_to(cr_, x + 5 * scale_, y);
    cairo_stroke(cr_);
    text(x + 5 * scale_ + 6, y + 4, "5 m", 12, false);
  }

  const Simulation& s_;
  const World& w_;
  int floor_;
  Vector2 min_, max_;
  double scale_ = 1;
  int width_ = 0, height_ = 0;
  cairo_t* cr_ = nullptr;
};

}  // namespace

std::vector<std::string> renderFloorPlans(const Simulation& simulation, const std::string& directory) {
  std::vector<std::string> paths;
  for (const FloorInfo& f : simulation.world.floors) {
    const std::string path = directory + "/floor_" + std::to_string(f.index) + ".png";
    FloorPlan(simulation, f.index).write(path);
    paths.push_back(path);
  }
  return paths;
}

void writePngAtomically(const std::string& path, const unsigned char* pixels, int width, int height, int stride) {
  const std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> image(
      cairo_image_surface_create_for_data(const_cast<unsigned char*>(pixels), CAIRO_FORMAT_RGB24, width, height,
                                          stride),
      cairo_surface_destroy);
  cairo_surface_t* surface = image.get();
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  writeFileAtomically(path, [&](std::ostream& out) {
    status = cairo_surface_write_to_png_stream(
        surface,
        [](void* closure, const unsigned char* data, unsigned int length) {
          static_cast<std::ostream*>(closure)->write(reinterpret_cast<const char*>(data), length);
          return CAIRO_STATUS_SUCCESS;
        },
        &out);
    if (status != CAIRO_STATUS_SUCCESS) throw IoError(path + ": cannot write PNG: " + cairo_status_to_string(status));
  });
}

}  // namespace strata::sim
