#include "map_plan.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "strata/core/errors.h"
#include "strata/sim/render.h"

namespace strata::cli {
namespace {

class MapPlan {
 public:
  MapPlan(const SceneGraph& scene, Key floor) : scene_(scene), floor_(floor) {
    const AlignedBox3 box = scene.boundingBox(floor);
    min_ = box.min().head<2>() - Vector2::Constant(1);
    max_ = box.max().head<2>() + Vector2::Constant(1);
    scale_ = std::min(1600.0 / (max_.x() - min_.x()), 1000.0 / (max_.y() - min_.y()));
    width_ = static_cast<int>((max_.x() - min_.x()) * scale_) + 2 * kMargin;
    height_ = static_cast<int>((max_.y() - min_.y()) * scale_) + 2 * kMargin + kHeader;
  }

  void write(const std::string& path) {
    const std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> image(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_), cairo_surface_destroy);
    cairo_surface_t* surface = image.get();
    cr_ = cairo_create(surface);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    rooms();
    walls();
    trajectory();
    doors();
    header();
    cairo_destroy(cr_);
    cairo_surface_flush(surface);
    sim::writePngAtomically(path, cairo_image_surface_get_data(surface), cairo_image_surface_get_width(surface),
                            cairo_image_surface_get_height(surface), cairo_image_surface_get_stride(surface));
  }

 private:
  static constexpr int kMargin = 30, kHeader = 40;
  double px(double x) const { return kMargin + (x - min_.x()) * scale_; }
  double py(double y) const { return kHeader + kMargin + (max_.y() - y) * scale_; }

  void rooms() {
    for (Key room : scene_.children(floor_)) {
      if (room.layer() != Layer::Room) continue;
      const RoomKind kind = scene_.get<RoomNode>(room).kind;
      const std::optional<std::vector<Vector2>> footprint = scene_.findFootprint(room);
      if (!footprint) continue;  // walls that cut out no polygon (a loaded map): nothing to draw
      const std::vector<Vector2>& fp = *footprint;
      for (std::size_t i = 0; i < fp.size(); ++i) {
        if (i == 0) cairo_move_to(cr_, px(fp[i].x()), py(fp[i].y()));
        else cairo_line_to(cr_, px(fp[i].x()), py(fp[i].y()));
      }
      cairo_close_path(cr_);
      switch (kind) {
        case RoomKind::Corridor: cairo_set_source_rgba(cr_, 0.85, 0.85, 0.85, 0.6); break;
        case RoomKind::Stairwell: cairo_set_source_rgba(cr_, 0.98, 0.90, 0.60, 0.6); break;
        case RoomKind::Room: cairo_set_source_rgba(cr_, 0.75, 0.87, 0.97, 0.6); break;
      }
      cairo_fill_preserve(cr_);
      cairo_set_source_rgb(cr_, 0.3, 0.4, 0.6);
      cairo_set_line_width(cr_, 1);
      cairo_stroke(cr_);
      const Vector3 c = scene_.position(room);
      char text[96];
      std::snprintf(text, sizeof text, "%s %s %.0f m2", room.toString().c_str(), toString(kind), scene_.area(room));
      cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
      cairo_set_font_size(cr_, 11);
      cairo_move_to(cr_, px(c.x()) - 30, py(c.y()));
      cairo_show_text(cr_, text);
    }
  }

  // Each wall plane under this floor (directly or through a room) as the segment its patch covers.
  void walls() {
    cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr_, 3);
    for (Key p : scene_.nodes(Layer::Plane)) {
      const PlaneNode& wall = scene_.get<PlaneNode>(p);
      if (wall.kind != PlaneKind::Wall || scene_.floorOf(p) != floor_ || wall.extent.isEmpty()) continue;
      const Plane3 plane = scene_.graph().plane3(p);
      const Vector2 n = plane.normal().head<2>().normalized(), u(-n.y(), n.x());
      const AlignedBox3& box = wall.extent;
      double lo = 1e300, hi = -1e300;
      for (int c = 0; c < 4; ++c) {
        const Vector2 q(c & 1 ? box.max().x() : box.min().x(), c & 2 ? box.max().y() : box.min().y());
        lo = std::min(lo, u.dot(q));
        hi = std::max(hi, u.dot(q));
      }
      const Vector2 base = -plane.distance() / plane.normal().head<2>().norm() * n;
      const Vector2 a = base + (lo - u.dot(base)) * u, b = base + (hi - u.dot(base)) * u;
      cairo_move_to(cr_, px(a.x()), py(a.y()));
      cairo_line_to(cr_, px(b.x()), py(b.y()));
      cairo_stroke(cr_);
    }
  }

  void trajectory() {
    cairo_set_source_rgba(cr_, 0.1, 0.3, 0.95, 0.7);
    cairo_set_line_width(cr_, 1.2);
    bool drawing = false;
    for (Key k : scene_.nodes(Layer::Pose)) {
      if (scene_.floorOf(k) != floor_) {
        if (drawing) cairo_stroke(cr_);
        drawing = false;
        continue;
      }
      const Vector3 p = scene_.position(k);
      if (drawing) cairo_line_to(cr_, px(p.x()), py(p.y()));
      else cairo_move_to(cr_, px(p.x()), py(p.y()));
      drawing = true;
    }
    if (drawing) cairo_stroke(cr_);
  }

  void doors() {
    cairo_set_source_rgb(cr_, 0.85, 0.2, 0.1);
    for (const Door& d : scene_.doors()) {
      if (scene_.floorOf(d.a) != floor_ && scene_.floorOf(d.b) != floor_) continue;
      cairo_arc(cr_, px(d.position.x()), py(d.position.y()), 4, 0, 2 * M_PI);
      cairo_fill(cr_);
    }
  }

  void header() {
    int rooms = 0;
    for (Key c : scene_.children(floor_)) rooms += c.layer() == Layer::Room;
    char line[160];
    std::snprintf(line, sizeof line,
                  "estimated map, floor %s: %d rooms, corridors and stairwells (blue: trajectory, red: doors)",
                  floor_.toString().c_str(), rooms);
    cairo_set_source_rgb(cr_, 0, 0, 0);
    cairo_set_font_size(cr_, 16);
    cairo_move_to(cr_, kMargin, 28);
    cairo_show_text(cr_, line);
  }

  const SceneGraph& scene_;
  Key floor_;
  Vector2 min_, max_;
  double scale_ = 1;
  int width_ = 0, height_ = 0;
  cairo_t* cr_ = nullptr;
};

}  // namespace

std::vector<std::string> writeMapPlans(const SceneGraph& scene, const std::string& directory) {
  std::vector<std::string> paths;
  for (Key floor : scene.nodes(Layer::Floor)) {
    if (scene.boundingBox(floor).isEmpty()) continue;
    const std::string path = directory + "/map_floor_" + std::to_string(floor.index()) + ".png";
    MapPlan(scene, floor).write(path);
    paths.push_back(path);
  }
  return paths;
}

}  // namespace strata::cli
