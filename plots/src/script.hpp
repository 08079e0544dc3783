// A figure as gnuplot sees it: named datablocks plus the commands that draw them (private).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "locus/plots/figure.hpp"

namespace locus::plots::detail {

/// `$name << e` followed by the rows (sent with gnuplot-iostream's send1d, which ends the block
/// with its "e" line). Non-finite values are sent as NaN, which gnuplot treats as a gap.
struct DataBlock {
  std::string name;  ///< without the '$'
  std::vector<std::vector<double>> rows;
};

struct Script {
  std::string kind;  ///< the style's figure kind: bode, nyquist, nichols, rlocus, time
  std::vector<DataBlock> data;
  std::string commands;  ///< run after the style and the datablocks

  /// Appends one command line.
  Script& operator<<(std::string_view line);
  /// Adds a datablock and returns "$name" for the plot commands.
  std::string AddData(std::string name, std::vector<std::vector<double>> rows);
};

/// The size of the image being drawn, for views that must match its aspect ratio, and the
/// character cell gnuplot assumes for the style's 11-point font on its terminal (measured as
/// GPVAL_TERM_HCHAR and GPVAL_TERM_VCHAR over GPVAL_TERM_SCALE: pngcairo 9 x 17 px, svg
/// 7.69 x 16.5 px). gnuplot sizes key columns with it, one cell per byte of text.
struct Canvas {
  double width_px = 800.0;
  double height_px = 600.0;
  double char_width_px = 9.0;
  double char_height_px = 17.0;
  /// A root locus drawn with its overview panel (root_locus_views.hpp; decided by CanvasFor,
  /// which widens the canvas for it).
  bool root_locus_overview = false;
};

/// A gnuplot double-quoted string literal of `text`, with \ and " escaped.
std::string Quote(std::string_view text);
/// `text` as a gnuplot string in enhanced-text mode, its markup characters (^ _ @ & ~ { })
/// escaped so they print as themselves.
std::string QuoteLiteral(std::string_view text);
/// A number as gnuplot reads it back exactly (%.17g).
std::string Num(double x);
/// A number for a label: `digits` significant digits, no exponent between 1e-4 and 1e6, a
/// Unicode minus sign.
std::string Short(double x, int digits = 3);

/// min and max of the finite values; false when there are none.
bool FiniteExtent(const std::vector<double>& values, double* min, double* max);
/// The "set xrange [a:b]" style command for `axis` (x, y, x2, y2).
std::string RangeCommand(std::string_view axis, double min, double max);
/// The smallest step among 15, 45, 90, 180, 360, 720, ... degrees giving at most `max_ticks`
/// intervals over `span_deg`.
double PhaseStep(double span_deg, int max_ticks);
/// "first x, first y": a position in data coordinates for set arrow / set label.
std::string At(double x, double y);
/// The smallest tick step of 1, 2 or 5 times a power of ten that gives at most `max_ticks`
/// intervals over `span`.
double NiceStep(double span, int max_ticks);

// One builder per figure kind (the figure is valid).
Script BuildBode(const BodePlot& plot, const Canvas& canvas);
Script BuildNyquist(const NyquistPlot& plot, const Canvas& canvas);
Script BuildNichols(const NicholsPlot& plot, const Canvas& canvas);
Script BuildRootLocus(const RootLocusPlot& plot, const Canvas& canvas);
Script BuildTime(const TimePlot& plot, const Canvas& canvas);

/// Where a single-panel figure's axes and key go on the canvas, in screen fractions: fixed
/// margins (so that an equally scaled view can be fitted to the exact plotting area) and the
/// key centred below the axes, its entries in as many columns as the width allows.
struct Layout {
  double left = 0.0, right = 1.0, bottom = 0.0, top = 1.0;  ///< the plotting area
  int key_columns = 0;                                      ///< 0: no key
  double key_top = 0.0;
  /// Width / height of the plotting area in pixels.
  double Aspect(const Canvas& canvas) const;
};

/// The layout for a key with the entries `key_titles`; `titled` leaves room for a title,
/// `right_axis` for a second y axis.
Layout MakeLayout(const Canvas& canvas, bool titled, const std::vector<std::string>& key_titles,
                  bool right_axis = false);
/// Fits the key of `key_titles` to the plotting area's width once a caller has narrowed it
/// (l->left, l->right): its columns and top, and the area's bottom above it, as MakeLayout does.
void RefitKey(const Canvas& canvas, const std::vector<std::string>& key_titles, Layout* l);
/// The margin and key commands of `layout`.
void ApplyLayout(Script& s, const Layout& layout);

/// Places text labels on a plot so that they neither overlap each other nor the markers, nor
/// stick out of the plotting area: each label and marker is a box in pixels (estimated from
/// the style's font sizes: 7.2 x 15 px per character of the 11-point font, 6 x 12 px of the
/// 9-point one, as cairo draws them).
class LabelPlacer {
 public:
  /// The plotting area of `layout` on `canvas` shows [x0, x1] x [y0, y1] (x logarithmic when
  /// log_x, then x0 > 0).
  LabelPlacer(const Layout& layout, const Canvas& canvas, double x0, double x1, double y0,
              double y1, bool log_x = false);
  /// Reserves a square of +-half_px around the data point (x, y).
  void AddMarker(double x, double y, double half_px = 7.0);
  /// Reserves a box given in pixels from the plotting area's lower left corner (an inset).
  void AddPixelBox(double x0_px, double x1_px, double y0_px, double y1_px);
  /// Reserves the polyline through the points (x[i], y[i]) inside the plotting area, as squares
  /// of +-half_px at most 2 half_px apart along each segment (a NaN ends a piece).
  void AddCurve(const std::vector<double>& x, const std::vector<double>& y, double half_px = 2.0);
  /// Whether the square of +-half_px around (x, y) touches no marker or label (curves are not
  /// counted: a point on a curve, a gain tick, is free when no marker or label is there).
  bool Free(double x, double y, double half_px) const;

  /// A label's alignment ("left", "right", "center") and offset in characters of the normal
  /// font (gnuplot's `offset` unit: the canvas's character cell).
  struct Placement {
    std::string align;
    double dx_char = 0.0;
    double dy_char = 0.0;
  };
  /// Emits `set label` for `text` (unquoted, enhanced-text markup allowed) at (x, y) with the
  /// first of `tries` whose box is free; `small` selects locus_font_small. `style` is appended
  /// (colour, "boxed", ...). Returns false, emitting nothing, when none is free, unless
  /// `force`: then the first placement inside the plotting area is used anyway (the first of
  /// all when none is inside).
  bool Place(Script& s, const std::string& text, double x, double y, bool small,
             const std::vector<Placement>& tries, const std::string& style, bool force = false);
  /// Like Place, but when no placement is free it takes the first one inside the plotting area
  /// that overlaps no other label (markers and curves may be under it: use a boxed style);
  /// returns false, emitting nothing, when there is none.
  bool PlaceOverMarkers(Script& s, const std::string& text, double x, double y, bool small,
                        const std::vector<Placement>& tries, const std::string& style);

 private:
  struct Box {
    double x0, x1, y0, y1;
  };
  enum class Fallback { kNone, kForce, kAvoidLabels };
  bool PlaceImpl(Script& s, const std::string& text, double x, double y, bool small,
                 const std::vector<Placement>& tries, const std::string& style, Fallback fallback);
  double Px(double x) const;
  double px_per_x_, px_per_y_, width_px_, height_px_, x0_, y0_;
  double char_w_, char_h_;  ///< gnuplot's `offset` unit: the terminal's character cell
  bool log_x_ = false;
  std::vector<Box> taken_;
  std::vector<Box> labels_;  ///< the labels among taken_ (and forced ones)
  std::vector<Box> curves_;  ///< AddCurve's squares: labels keep off them, Free ignores them
};

/// Expands [x0, x1] x [y0, y1] about its centre so that its aspect (x span / y span) is
/// `aspect`, keeping both spans at least what they were.
void FitAspect(double aspect, double* x0, double* x1, double* y0, double* y1);

}  // namespace locus::plots::detail
