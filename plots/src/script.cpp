#include "script.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace locus::plots::detail {

Script& Script::operator<<(std::string_view line) {
  commands.append(line);
  commands.push_back('\n');
  return *this;
}

std::string Script::AddData(std::string name, std::vector<std::vector<double>> rows) {
  std::string ref = "$" + name;
  data.push_back({std::move(name), std::move(rows)});
  return ref;
}

std::string Quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '\\' || c == '"') out.push_back('\\');
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

std::string QuoteLiteral(std::string_view text) {
  std::string escaped;
  for (const char c : text) {
    // In a double-quoted string "\\" is one backslash, which enhanced text mode then reads as
    // "print the next character as it is".
    if (c == '^' || c == '_' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}') {
      escaped += "\\\\";
    }
    if (c == '\\' || c == '"') escaped.push_back('\\');
    if (c == '\n') {
      escaped += "\\n";
      continue;
    }
    escaped.push_back(c);
  }
  return "\"" + escaped + "\"";
}

std::string Num(double x) {
  if (!std::isfinite(x)) return "NaN";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string Short(double x, int digits) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "∞" : "−∞";
  char buf[64];
  const double ax = std::abs(x);
  if (ax != 0.0 && (ax < 1e-4 || ax >= 1e6)) {
    std::snprintf(buf, sizeof buf, "%.*e", std::max(digits - 1, 0), x);
  } else {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    // %g may still choose an exponent (e.g. 123456 with 3 digits): print fixed instead.
    if (std::string(buf).find('e') != std::string::npos) std::snprintf(buf, sizeof buf, "%.0f", x);
  }
  std::string s = buf;
  if (!s.empty() && s[0] == '-') s = "−" + s.substr(1);  // U+2212 minus sign
  if (s == "−0") s = "0";
  return s;
}

bool FiniteExtent(const std::vector<double>& values, double* min, double* max) {
  bool any = false;
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    if (!any) {
      *min = *max = v;
      any = true;
    } else {
      *min = std::min(*min, v);
      *max = std::max(*max, v);
    }
  }
  return any;
}

std::string RangeCommand(std::string_view axis, double min, double max) {
  return "set " + std::string(axis) + "range [" + Num(min) + ":" + Num(max) + "]";
}

double NiceStep(double span, int max_ticks) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(max_ticks, 1);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

double PhaseStep(double span_deg, int max_ticks) {
  for (double step : {15.0, 45.0, 90.0, 180.0}) {
    if (span_deg / step <= max_ticks) return step;
  }
  double step = 360.0;
  while (span_deg / step > max_ticks) step *= 2.0;
  return step;
}

std::string At(double x, double y) {
  return "first " + Num(x) + ", first " + Num(y);
}

double Layout::Aspect(const Canvas& canvas) const {
  return ((right - left) * canvas.width_px) / ((top - bottom) * canvas.height_px);
}

Layout MakeLayout(const Canvas& canvas, bool titled, const std::vector<std::string>& key_titles,
                  bool right_axis) {
  // Margins in pixels for the default style: 80 on the left for the tick labels and the axis
  // label (100 on the right for a second axis, else 30), 20 on top (50 with a title), 52 below
  // the axes for the tick labels and the axis label, then the key.
  const double w = canvas.width_px, h = canvas.height_px;
  Layout l;
  l.left = 80.0 / w;
  l.right = 1.0 - (right_axis ? 100.0 : 30.0) / w;
  l.top = 1.0 - (titled ? 50.0 : 20.0) / h;
  RefitKey(canvas, key_titles, &l);
  return l;
}

void RefitKey(const Canvas& canvas, const std::vector<std::string>& key_titles, Layout* l) {
  const double w = canvas.width_px, h = canvas.height_px;
  double bottom_px = 52.0;
  l->key_columns = 0;
  l->key_top = 0.0;
  if (!key_titles.empty()) {
    // gnuplot's key column: (longest title in bytes + sample length 2.5 + 4 + width 1) character
    // cells; as many columns as fit in the plotting area's width; rows 1.1 cells high (the
    // style's key spacing).
    std::size_t bytes = 0;
    for (const auto& t : key_titles) bytes = std::max(bytes, t.size());
    const double column_px = canvas.char_width_px * (static_cast<double>(bytes) + 7.5);
    const int entries = static_cast<int>(key_titles.size());
    l->key_columns = std::clamp(static_cast<int>((l->right - l->left) * w / column_px), 1, entries);
    const int rows = (entries + l->key_columns - 1) / l->key_columns;
    const double key_px = 1.1 * canvas.char_height_px * rows + 8.0;
    l->key_top = (key_px + 4.0) / h;  // the key's top edge, its bottom 4 px above the edge
    bottom_px += key_px + 8.0;
  }
  l->bottom = bottom_px / h;
}

void ApplyLayout(Script& s, const Layout& l) {
  s << "set lmargin at screen " + Num(l.left) << "set rmargin at screen " + Num(l.right);
  s << "set bmargin at screen " + Num(l.bottom) << "set tmargin at screen " + Num(l.top);
  if (l.key_columns > 0) {
    s << "set key at screen 0.5, screen " + Num(l.key_top) +
             " center top horizontal Left reverse maxcols " + std::to_string(l.key_columns) +
             " maxrows auto";
  } else {
    s << "unset key";
  }
}

LabelPlacer::LabelPlacer(const Layout& layout, const Canvas& canvas, double x0, double x1,
                         double y0, double y1, bool log_x)
    : width_px_((layout.right - layout.left) * canvas.width_px),
      height_px_((layout.top - layout.bottom) * canvas.height_px),
      x0_(log_x ? std::log10(x0) : x0),
      y0_(y0),
      char_w_(canvas.char_width_px),
      char_h_(canvas.char_height_px),
      log_x_(log_x) {
  px_per_x_ = width_px_ / ((log_x ? std::log10(x1) : x1) - x0_);
  px_per_y_ = height_px_ / (y1 - y0);
}

double LabelPlacer::Px(double x) const {
  return ((log_x_ ? std::log10(x) : x) - x0_) * px_per_x_;
}

bool LabelPlacer::Free(double x, double y, double half_px) const {
  const double px = Px(x), py = (y - y0_) * px_per_y_;
  return std::none_of(taken_.begin(), taken_.end(), [&](const Box& o) {
    return px - half_px < o.x1 && o.x0 < px + half_px && py - half_px < o.y1 && o.y0 < py + half_px;
  });
}

void LabelPlacer::AddMarker(double x, double y, double half_px) {
  if (!std::isfinite(x) || !std::isfinite(y) || (log_x_ && !(x > 0.0))) return;
  const double px = Px(x), py = (y - y0_) * px_per_y_;
  taken_.push_back({px - half_px, px + half_px, py - half_px, py + half_px});
}

void LabelPlacer::AddPixelBox(double x0_px, double x1_px, double y0_px, double y1_px) {
  taken_.push_back({x0_px, x1_px, y0_px, y1_px});
}

void LabelPlacer::AddCurve(const std::vector<double>& x, const std::vector<double>& y,
                           double half_px) {
  const std::size_t n = std::min(x.size(), y.size());
  const auto ok = [&](std::size_t i) {
    return std::isfinite(x[i]) && std::isfinite(y[i]) && (!log_x_ || x[i] > 0.0);
  };
  const auto inside = [&](double px, double py) {
    return px >= -half_px && px <= width_px_ + half_px && py >= -half_px &&
           py <= height_px_ + half_px;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok(i)) continue;
    const double px1 = Px(x[i]), py1 = (y[i] - y0_) * px_per_y_;
    if (i == 0 || !ok(i - 1)) {
      if (inside(px1, py1))
        curves_.push_back({px1 - half_px, px1 + half_px, py1 - half_px, py1 + half_px});
      continue;
    }
    const double px0 = Px(x[i - 1]), py0 = (y[i - 1] - y0_) * px_per_y_;
    // A segment wholly on one side of the plotting area reserves nothing.
    if ((px0 < 0.0 && px1 < 0.0) || (px0 > width_px_ && px1 > width_px_) ||
        (py0 < 0.0 && py1 < 0.0) || (py0 > height_px_ && py1 > height_px_)) {
      continue;
    }
    const double length = std::hypot(px1 - px0, py1 - py0);
    // Steps of at most 2 half_px; a segment crossing the whole area has at most a few thousand.
    const int steps = static_cast<int>(std::min(std::ceil(length / (2.0 * half_px)), 4096.0));
    for (int k = 1; k <= std::max(steps, 1); ++k) {
      const double t = static_cast<double>(k) / std::max(steps, 1);
      const double px = px0 + t * (px1 - px0), py = py0 + t * (py1 - py0);
      if (inside(px, py))
        curves_.push_back({px - half_px, px + half_px, py - half_px, py + half_px});
    }
  }
}

namespace {
/// Printed characters of enhanced text: UTF-8 code points, without the markup ^ _ { }.
int PrintedChars(const std::string& text) {
  int n = 0;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if ((u & 0xC0) == 0x80 || c == '^' || c == '_' || c == '{' || c == '}') continue;
    ++n;
  }
  return n;
}
}  // namespace

bool LabelPlacer::Place(Script& s, const std::string& text, double x, double y, bool small,
                        const std::vector<Placement>& tries, const std::string& style, bool force) {
  return PlaceImpl(s, text, x, y, small, tries, style, force ? Fallback::kForce : Fallback::kNone);
}

bool LabelPlacer::PlaceOverMarkers(Script& s, const std::string& text, double x, double y,
                                   bool small, const std::vector<Placement>& tries,
                                   const std::string& style) {
  return PlaceImpl(s, text, x, y, small, tries, style, Fallback::kAvoidLabels);
}

bool LabelPlacer::PlaceImpl(Script& s, const std::string& text, double x, double y, bool small,
                            const std::vector<Placement>& tries, const std::string& style,
                            Fallback fallback) {
  const double char_w = small ? 6.0 : 7.2, char_h = small ? 12.0 : 15.0;
  const double w = char_w * PrintedChars(text) + 6.0, h = char_h + 2.0;
  const double px = Px(x), py = (y - y0_) * px_per_y_;
  auto emit = [&](const Placement& t) {
    s << "set label " + Quote(text) + " at " + At(x, y) + " " + t.align + " offset " +
             Num(t.dx_char) + ", " + Num(t.dy_char) + (small ? " font locus_font_small " : " ") +
             style;
  };
  const auto clashes = [](const Box& box, const std::vector<Box>& others) {
    return std::any_of(others.begin(), others.end(), [&](const Box& o) {
      return box.x0 < o.x1 && o.x0 < box.x1 && box.y0 < o.y1 && o.y0 < box.y1;
    });
  };
  // A forced label goes to the first placement inside the plotting area (overlapping what it
  // must), or to the first one when none is inside; kAvoidLabels takes the first inside one
  // that overlaps no other label, or none.
  const Placement* inside = nullptr;
  Box inside_box{};
  const Placement* clear_of_labels = nullptr;
  Box clear_box{};
  for (const auto& t : tries) {
    const double ax = px + char_w_ * t.dx_char, ay = py + char_h_ * t.dy_char;
    const double cx = t.align == "left" ? ax + w / 2.0 : t.align == "right" ? ax - w / 2.0 : ax;
    const Box box{cx - w / 2.0, cx + w / 2.0, ay - h / 2.0, ay + h / 2.0};
    if (box.x0 < 0.0 || box.x1 > width_px_ || box.y0 < 0.0 || box.y1 > height_px_) continue;
    if (inside == nullptr) {
      inside = &t;
      inside_box = box;
    }
    if (clear_of_labels == nullptr && !clashes(box, labels_)) {
      clear_of_labels = &t;
      clear_box = box;
    }
    if (clashes(box, taken_) || clashes(box, curves_)) continue;
    taken_.push_back(box);
    labels_.push_back(box);
    emit(t);
    return true;
  }
  if (fallback == Fallback::kForce && !tries.empty()) {
    emit(inside != nullptr ? *inside : tries.front());
    if (inside != nullptr) labels_.push_back(inside_box);
  }
  if (fallback == Fallback::kAvoidLabels && clear_of_labels != nullptr) {
    emit(*clear_of_labels);
    taken_.push_back(clear_box);
    labels_.push_back(clear_box);
    return true;
  }
  return false;
}

void FitAspect(double aspect, double* x0, double* x1, double* y0, double* y1) {
  const double xs = *x1 - *x0;
  const double ys = *y1 - *y0;
  if (xs / ys < aspect) {
    const double grow = (aspect * ys - xs) / 2.0;
    *x0 -= grow;
    *x1 += grow;
  } else {
    const double grow = (xs / aspect - ys) / 2.0;
    *y0 -= grow;
    *y1 += grow;
  }
}

}  // namespace locus::plots::detail
