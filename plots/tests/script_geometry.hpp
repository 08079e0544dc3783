// The geometry of a figure as its gnuplot script places it, read back from the script text
// (GnuplotScript): each plot command's plotting area (screen margins), view (x and y ranges,
// logarithmic x) and the labels set for it, with each label's box in pixels. The boxes use
// gnuplot's placement rules (anchor at the data point, `offset` in character cells of the
// terminal: 9 x 17 px for pngcairo, 7.69 x 16.5 px for svg at the style's 11-point font) and
// the width of the text as cairo draws Helvetica: 7.2 px per character at 11 points, 6 px at 9
// points, plus 3 px of padding each side; 15 or 12 px high plus 1 px each side.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace locus::plots::testing {

struct PixelBox {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  ///< pixels from the image's lower left corner
  bool Overlaps(const PixelBox& o) const {
    return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
};

struct ScriptLabel {
  std::string text;
  PixelBox box;
};

/// One plot command: where it draws and the labels drawn with it.
struct ScriptPanel {
  double left = 0, right = 1, bottom = 0, top = 1;  ///< screen fractions
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;            ///< the view
  bool log_x = false;
  std::vector<ScriptLabel> labels;
  std::string plot;  ///< the plot command
};

struct ScriptGeometry {
  double width_px = 0, height_px = 0, char_w = 9.0, char_h = 17.0;
  std::vector<ScriptPanel> panels;

  /// The pixel position of the data point (x, y) in `panel`.
  void ToPixels(const ScriptPanel& p, double x, double y, double* px, double* py) const {
    const double fx =
        p.log_x ? (std::log10(x) - std::log10(p.x0)) / (std::log10(p.x1) - std::log10(p.x0))
                : (x - p.x0) / (p.x1 - p.x0);
    *px = (p.left + fx * (p.right - p.left)) * width_px;
    *py = (p.bottom + (y - p.y0) / (p.y1 - p.y0) * (p.top - p.bottom)) * height_px;
  }
  std::vector<ScriptLabel> AllLabels() const {
    std::vector<ScriptLabel> out;
    for (const auto& p : panels) out.insert(out.end(), p.labels.begin(), p.labels.end());
    return out;
  }
};

namespace geometry_detail {

inline int PrintedChars(const std::string& text) {
  int n = 0;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if ((u & 0xC0) == 0x80 || c == '^' || c == '_' || c == '{' || c == '}') continue;
    ++n;
  }
  return n;
}

/// The number after `key` in `line`, or NaN.
inline double After(const std::string& line, const std::string& key) {
  const std::size_t at = line.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(line.c_str() + at + key.size(), nullptr);
}

}  // namespace geometry_detail

/// Reads the geometry of `script` (the output of GnuplotScript or LinePlotScript).
inline ScriptGeometry ReadGeometry(const std::string& script) {
  using geometry_detail::After;
  ScriptGeometry g;
  ScriptPanel state;
  std::vector<std::string> label_lines;
  std::istringstream in(script);
  std::string line;
  bool in_data = false;
  while (std::getline(in, line)) {
    if (in_data) {
      in_data = !(line == "e" || line == "EOD");
      continue;
    }
    if (line.rfind('$', 0) == 0 && line.find(" << ") != std::string::npos) {
      in_data = true;
      continue;
    }
    if (line.rfind("locus_width = ", 0) == 0) g.width_px = After(line, "= ");
    if (line.rfind("locus_height = ", 0) == 0) g.height_px = After(line, "= ");
    if (line == "locus_format = 'svg'") g.char_w = 7.69, g.char_h = 16.5;
    if (line.rfind("set lmargin at screen ", 0) == 0) state.left = After(line, "screen ");
    if (line.rfind("set rmargin at screen ", 0) == 0) state.right = After(line, "screen ");
    if (line.rfind("set bmargin at screen ", 0) == 0) state.bottom = After(line, "screen ");
    if (line.rfind("set tmargin at screen ", 0) == 0) state.top = After(line, "screen ");
    if (line.rfind("set xrange [", 0) == 0) {
      state.x0 = After(line, "[");
      state.x1 = After(line, ":");
    }
    if (line.rfind("set yrange [", 0) == 0) {
      state.y0 = After(line, "[");
      state.y1 = After(line, ":");
    }
    if (line.rfind("set logscale x", 0) == 0) state.log_x = true;
    if (line.rfind("unset logscale x", 0) == 0) state.log_x = false;
    if (line.rfind("set label ", 0) == 0) label_lines.push_back(line);
    if (line == "unset label") label_lines.clear();
    if (line.rfind("plot ", 0) == 0) {
      ScriptPanel panel = state;
      panel.plot = line;
      for (const std::string& l : label_lines) {
        // set label "TEXT" at first X, first Y ALIGN offset DX, DY [font locus_font_small] ...
        ScriptLabel label;
        const std::size_t q0 = l.find('"'), q1 = l.find("\" at ");
        label.text = l.substr(q0 + 1, q1 - q0 - 1);
        const double x = After(l, " at first ");
        const double y = After(l, ", first ");
        const bool small = l.find("font locus_font_small") != std::string::npos;
        const double dx = After(l, " offset ");
        const std::size_t off = l.find(" offset ");
        const double ody = std::strtod(l.c_str() + l.find(", ", off) + 2, nullptr);
        double px = 0, py = 0;
        g.ToPixels(panel, x, y, &px, &py);
        px += g.char_w * dx;
        py += g.char_h * ody;
        const double w = (small ? 6.0 : 7.2) * geometry_detail::PrintedChars(label.text) + 6.0;
        const double h = (small ? 12.0 : 15.0) + 2.0;
        const bool left = l.find(" left offset") != std::string::npos;
        const bool right = l.find(" right offset") != std::string::npos;
        const double cx = left ? px + w / 2.0 : right ? px - w / 2.0 : px;
        label.box = {cx - w / 2.0, cx + w / 2.0, py - h / 2.0, py + h / 2.0};
        panel.labels.push_back(label);
      }
      g.panels.push_back(panel);
    }
  }
  return g;
}

/// No two labels of `g` overlap.
inline void ExpectNoLabelOverlaps(const ScriptGeometry& g) {
  const auto labels = g.AllLabels();
  for (std::size_t i = 0; i < labels.size(); ++i) {
    for (std::size_t j = i + 1; j < labels.size(); ++j) {
      EXPECT_FALSE(labels[i].box.Overlaps(labels[j].box))
          << "'" << labels[i].text << "' overlaps '" << labels[j].text << "'";
    }
  }
}

/// Every label of `g` lies inside the plotting area of its panel.
inline void ExpectLabelsInside(const ScriptGeometry& g) {
  for (const auto& p : g.panels) {
    for (const auto& l : p.labels) {
      EXPECT_GE(l.box.x0, p.left * g.width_px - 0.5) << l.text;
      EXPECT_LE(l.box.x1, p.right * g.width_px + 0.5) << l.text;
      EXPECT_GE(l.box.y0, p.bottom * g.height_px - 0.5) << l.text;
      EXPECT_LE(l.box.y1, p.top * g.height_px + 0.5) << l.text;
    }
  }
}

/// Whether the segment (ax, ay)-(bx, by) passes through `box` (Liang-Barsky clipping).
inline bool SegmentHits(double ax, double ay, double bx, double by, const PixelBox& box) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = bx - ax, dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {ax - box.x0, box.x1 - ax, ay - box.y0, box.y1 - ay};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  return true;
}

/// The number of labels of panel `panel` that the polyline (x[i], y[i]) (data coordinates of
/// that panel; NaN: a gap) passes through; each is reported.
inline int LabelsOnCurve(const ScriptGeometry& g, std::size_t panel, const std::vector<double>& x,
                         const std::vector<double>& y, const std::string& curve) {
  int hits = 0;
  const ScriptPanel& p = g.panels.at(panel);
  for (const auto& l : p.labels) {
    // 1 px inside the box: a line grazing its edge does not cover the text.
    const PixelBox inner{l.box.x0 + 1.0, l.box.x1 - 1.0, l.box.y0 + 1.0, l.box.y1 - 1.0};
    for (std::size_t i = 1; i < x.size(); ++i) {
      if (!std::isfinite(x[i - 1] + y[i - 1] + x[i] + y[i])) continue;
      if (p.log_x && !(x[i - 1] > 0.0 && x[i] > 0.0)) continue;
      double ax, ay, bx, by;
      g.ToPixels(p, x[i - 1], y[i - 1], &ax, &ay);
      g.ToPixels(p, x[i], y[i], &bx, &by);
      if (SegmentHits(ax, ay, bx, by, inner)) {
        ADD_FAILURE() << "label '" << l.text << "' lies on " << curve << " between points " << i - 1
                      << " and " << i;
        ++hits;
        break;
      }
    }
  }
  return hits;
}

}  // namespace locus::plots::testing
