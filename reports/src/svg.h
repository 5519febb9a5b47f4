#pragma once
// Private to clearstep::reports: a small builder of inline SVG plots (no plotting library).
// Styles are fixed class names of the report's CSS; every text is escaped.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace clearstep::reports_detail {

/** A data rectangle [x0, x1] x [y0, y1] mapped onto a pixel rectangle (y up in data). */
struct PlotFrame {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;            ///< data range
  double left = 0, top = 0, width = 1, height = 1;  ///< pixels
  double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double py(double y) const { return top + (y1 - y) / (y1 - y0) * height; }
};

/** Round tick values covering [lo, hi] (about `target` of them). */
std::vector<double> niceTicks(double lo, double hi, int target);

/** Range [lo, hi] of the finite values, widened by `pad` of its span (and to a non-zero span). */
Eigen::Vector2d paddedRange(const std::vector<double>& values, double pad);

/** Builds one <svg> element. */
class Svg {
 public:
  /** `label` becomes the aria-label (escaped). */
  Svg(double width, double height, const std::string& label);

  void line(double x1, double y1, double x2, double y2, const std::string& cls);
  void polyline(const std::vector<Eigen::Vector2d>& pixels, const std::string& cls,
                const std::string& style = {});
  void polygon(const std::vector<Eigen::Vector2d>& pixels, const std::string& cls,
               const std::string& style = {});
  void rect(double x, double y, double w, double h, const std::string& cls,
            const std::string& style = {});
  void circle(double x, double y, double r, const std::string& cls, const std::string& style = {});
  /** Round dots of diameter `size` px in one colour, as a single path. */
  void dots(const std::vector<Eigen::Vector2d>& pixels, const std::string& colour, double size);
  /** anchor: "start", "middle" or "end". */
  void text(double x, double y, const std::string& text, const std::string& cls,
            const char* anchor = "start");
  /** A <title> tooltip for the next shapes is not supported; this adds a group with one. */
  void beginGroup(const std::string& tooltip);
  void endGroup();

  /** Frame, grid and tick labels of a plot, with axis titles. */
  void axes(const PlotFrame& f, const std::string& x_title, const std::string& y_title,
            int x_ticks = 8, int y_ticks = 6);

  /** The finished element. */
  std::string str() const;

 private:
  std::string out_;
};

/** Pixel coordinates as an SVG points list ("x,y x,y ..."), 2 decimals. */
std::string svgPoints(const std::vector<Eigen::Vector2d>& pixels);

/** Colour i of a fixed palette of 8 distinguishable colours (hex). */
const char* paletteColour(std::size_t i);

}  // namespace clearstep::reports_detail
