#include "plot.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "strata/core/errors.h"

namespace strata::bench {
namespace {

// A white canvas on the surface, sans-serif 12 pt.
cairo_t* blankCanvas(cairo_surface_t* surface) {
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12);
  return cr;
}

// Writes the surface as PNG and frees both; throws IoError when the file cannot be written.
void writePng(cairo_surface_t* surface, cairo_t* cr, const std::string& path) {
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw IoError(path + ": cannot write PNG: " + cairo_status_to_string(status));
}

// Tenths of [y_min, y_max] as grey lines from x0 to x1, labelled at label_x.
template <class ToPixel>
void drawYGrid(cairo_t* cr, double y_min, double y_max, double x0, double x1, double label_x, const ToPixel& py) {
  for (int i = 0; i <= 10; ++i) {
    const double y = y_min + (y_max - y_min) * i / 10;
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, x0, py(y));
    cairo_line_to(cr, x1, py(y));
    cairo_stroke(cr);
    char label[32];
    std::snprintf(label, sizeof label, "%.3g", y);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, label_x, py(y) + 4);
    cairo_show_text(cr, label);
  }
}

// A line plot's canvas: its size and the margins around the axes.
struct PlotFrame {
  int W = 900, H = 600, L = 80, R = 220, T = 50, B = 60;
};

// The series as lines (with a dot per point when `dots`) and a legend at legend_x, then the title and the axis
// labels.
template <class ToX, class ToY>
void drawSeriesAndLabels(cairo_t* cr, const std::vector<Series>& series, bool dots, const ToX& px, const ToY& py,
                         const PlotFrame& f, const std::string& title, const std::string& x_label,
                         const std::string& y_label) {
  const double colours[][3] = {{0.85, 0.1, 0.1}, {0.1, 0.3, 0.9}, {0.1, 0.6, 0.2},
                               {0.6, 0.3, 0.7},  {0.9, 0.5, 0.1}, {0.3, 0.3, 0.3}};
  for (std::size_t s = 0; s < series.size(); ++s) {
    const double* c = colours[s % 6];
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_set_line_width(cr, dots ? 2 : 1);
    std::vector<std::pair<double, double>> points = series[s].points;
    std::sort(points.begin(), points.end());
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (i == 0) cairo_move_to(cr, px(points[i].first), py(points[i].second));
      else cairo_line_to(cr, px(points[i].first), py(points[i].second));
    }
    cairo_stroke(cr);
    for (const auto& [x, y] : points) {
      if (!dots) break;
      cairo_arc(cr, px(x), py(y), 3, 0, 2 * M_PI);
      cairo_fill(cr);
    }
    cairo_rectangle(cr, f.W - f.R + 15, f.T + 20 * s, 14, 10);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, f.W - f.R + 35, f.T + 20 * s + 10);
    cairo_show_text(cr, series[s].name.c_str());
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 15);
  cairo_move_to(cr, f.L, 30);
  cairo_show_text(cr, title.c_str());
  cairo_set_font_size(cr, 12);
  cairo_move_to(cr, (f.L + f.W - f.R) / 2.0 - 60, f.H - 15);
  cairo_show_text(cr, x_label.c_str());
  cairo_move_to(cr, 10, f.T - 10);
  cairo_show_text(cr, y_label.c_str());
}

}  // namespace

void writeLogXPlot(const std::string& path, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<Series>& series, double y_min, double y_max) {
  const PlotFrame f;
  const int W = f.W, H = f.H, L = f.L, R = f.R, T = f.T, B = f.B;
  double x_lo = 1e300, x_hi = 0;
  for (const Series& s : series) {
    for (const auto& [x, y] : s.points) {
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
    }
  }
  x_lo = std::pow(10, std::floor(std::log10(x_lo)));
  x_hi = std::pow(10, std::ceil(std::log10(x_hi)));
  auto px = [&](double x) {
    return L + (std::log10(x) - std::log10(x_lo)) / (std::log10(x_hi) - std::log10(x_lo)) * (W - L - R);
  };
  auto py = [&](double y) { return T + (y_max - std::clamp(y, y_min, y_max)) / (y_max - y_min) * (H - T - B); };
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  cairo_t* cr = blankCanvas(surface);
  // Grid: decades on x, tenths on y.
  cairo_set_line_width(cr, 1);
  for (double x = x_lo; x <= x_hi * 1.0001; x *= 10) {
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, px(x), T);
    cairo_line_to(cr, px(x), H - B);
    cairo_stroke(cr);
    char label[32];
    std::snprintf(label, sizeof label, "%g", x);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, px(x) - 10, H - B + 18);
    cairo_show_text(cr, label);
  }
  drawYGrid(cr, y_min, y_max, L, W - R, L - 45, py);
  drawSeriesAndLabels(cr, series, true, px, py, f, title, x_label, y_label);
  writePng(surface, cr, path);
}

void writeLinePlot(const std::string& path, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<Series>& series, double y_min, double y_max) {
  const PlotFrame f;
  double x_hi = 1;
  for (const Series& s : series) {
    for (const auto& p : s.points) x_hi = std::max(x_hi, p.first);
  }
  auto px = [&](double x) { return f.L + x / x_hi * (f.W - f.L - f.R); };
  auto py = [&](double y) { return f.T + (y_max - std::clamp(y, y_min, y_max)) / (y_max - y_min) * (f.H - f.T - f.B); };
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, f.W, f.H);
  cairo_t* cr = blankCanvas(surface);
  cairo_set_line_width(cr, 1);
  for (int i = 0; i <= 10; ++i) {  // tenths of the x range
    const double x = x_hi * i / 10;
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, px(x), f.T);
    cairo_line_to(cr, px(x), f.H - f.B);
    cairo_stroke(cr);
    char label[32];
    std::snprintf(label, sizeof label, "%.4g", x);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, px(x) - 10, f.H - f.B + 18);
    cairo_show_text(cr, label);
  }
  drawYGrid(cr, y_min, y_max, f.L, f.W - f.R, f.L - 45, py);
  drawSeriesAndLabels(cr, series, false, px, py, f, title, x_label, y_label);
  writePng(surface, cr, path);
}

void writeStripPlot(const std::string& path, const std::string& title, const std::vector<StripGroup>& groups,
                    double y_min, double y_max) {
  constexpr int L = 70, R = 20, T = 50, B = 70, kColumn = 120;
  const int W = L + R + kColumn * static_cast<int>(std::max<std::size_t>(groups.size(), 1)), H = 520;
  auto py = [&](double y) { return T + (y_max - std::clamp(y, y_min, y_max)) / (y_max - y_min) * (H - T - B); };
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  cairo_t* cr = blankCanvas(surface);
  cairo_set_line_width(cr, 1);
  drawYGrid(cr, y_min, y_max, L, W - R, L - 40, py);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double x0 = L + kColumn * (g + 0.5);
    double mean = 0;
    for (std::size_t i = 0; i < groups[g].values.size(); ++i) {
      const double y = groups[g].values[i];
      mean += y / static_cast<double>(groups[g].values.size());
      const double jitter = ((i * 37) % 41) / 40.0 - 0.5;  // deterministic spread, so dots do not hide each other
      cairo_set_source_rgba(cr, 0.1, 0.3, 0.9, 0.6);
      cairo_arc(cr, x0 + 0.6 * kColumn * jitter, py(y), 3.5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    cairo_set_line_width(cr, 3);
    cairo_move_to(cr, x0 - 0.4 * kColumn, py(mean));
    cairo_line_to(cr, x0 + 0.4 * kColumn, py(mean));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_text_extents_t e;
    cairo_text_extents(cr, groups[g].name.c_str(), &e);
    cairo_move_to(cr, x0 - e.width / 2, H - B + 20);
    cairo_show_text(cr, groups[g].name.c_str());
  }
  cairo_set_font_size(cr, 15);
  cairo_move_to(cr, L, 30);
  cairo_show_text(cr, title.c_str());
  writePng(surface, cr, path);
}

}  // namespace strata::bench
