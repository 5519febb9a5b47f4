// A small builder of inline SVG plots.
#include "svg.h"

#include "text_format.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clearstep::reports_detail {

namespace {

std::string f2(double v) { return formatFixed(v, 2); }

std::string attrs(const std::string& cls, const std::string& style) {
  std::string a;
  if (!cls.empty()) a += " class=\"" + escapeXml(cls) + "\"";
  if (!style.empty()) a += " style=\"" + escapeXml(style) + "\"";
  return a;
}

/** Tick label: as many decimals as the step needs to be exact (0.25 -> 2, 0.5 -> 1, 5 -> 0). */
std::string tickLabel(double v, double step) {
  int decimals = 0;
  double scaled = std::abs(step);
  while (decimals < 9 && std::abs(scaled - std::round(scaled)) > 1e-6 * std::max(1.0, scaled)) {
    scaled *= 10;
    ++decimals;
  }
  return formatFixed(v, decimals);
}

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + 1e-9 * step; v += step) {
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    if (ticks.size() > 100) break;
  }
  return ticks;
}

Eigen::Vector2d paddedRange(const std::vector<double>& values, double pad) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!std::isfinite(lo)) return {0, 1};
  double span = hi - lo;
  if (span <= 0) span = std::max(std::abs(lo), 1e-3);
  return {lo - pad * span, hi + pad * span};
}

Svg::Svg(double width, double height, const std::string& label) {
  out_ = "<svg class=\"plot\" width=\"" + f2(width) + "\" height=\"" + f2(height) +
         "\" viewBox=\"0 0 " + f2(width) + " " + f2(height) + "\" role=\"img\" aria-label=\"" +
         escapeXml(label) + "\">\n";
}

void Svg::line(double x1, double y1, double x2, double y2, const std::string& cls) {
  out_ += "<line x1=\"" + f2(x1) + "\" y1=\"" + f2(y1) + "\" x2=\"" + f2(x2) + "\" y2=\"" + f2(y2) +
          "\"" + attrs(cls, {}) + "/>\n";
}

void Svg::polyline(const std::vector<Eigen::Vector2d>& pixels, const std::string& cls,
                   const std::string& style) {
  if (pixels.size() < 2) return;
  out_ += "<polyline points=\"" + svgPoints(pixels) + "\"" + attrs(cls, style) + "/>\n";
}

void Svg::polygon(const std::vector<Eigen::Vector2d>& pixels, const std::string& cls,
                  const std::string& style) {
  if (pixels.size() < 3) return;
  out_ += "<polygon points=\"" + svgPoints(pixels) + "\"" + attrs(cls, style) + "/>\n";
}

void Svg::rect(double x, double y, double w, double h, const std::string& cls,
               const std::string& style) {
  if (w < 0) {
    x += w;
    w = -w;
  }
  if (h < 0) {
    y += h;
    h = -h;
  }
  out_ += "<rect x=\"" + f2(x) + "\" y=\"" + f2(y) + "\" width=\"" + f2(w) + "\" height=\"" +
          f2(h) + "\"" + attrs(cls, style) + "/>\n";
}

void Svg::circle(double x, double y, double r, const std::string& cls, const std::string& style) {
  out_ += "<circle cx=\"" + f2(x) + "\" cy=\"" + f2(y) + "\" r=\"" + f2(r) + "\"" +
          attrs(cls, style) + "/>\n";
}

void Svg::dots(const std::vector<Eigen::Vector2d>& pixels, const std::string& colour, double size) {
  std::string d;
  for (const Eigen::Vector2d& p : pixels)
    if (p.allFinite()) d += "M" + f2(p.x()) + " " + f2(p.y()) + "h0";
  if (d.empty()) return;
  out_ += "<path d=\"" + d + "\" class=\"dots\" style=\"stroke:" + escapeXml(colour) +
          ";stroke-width:" + f2(size) + "\"/>\n";
}

void Svg::text(double x, double y, const std::string& text, const std::string& cls,
               const char* anchor) {
  out_ += "<text x=\"" + f2(x) + "\" y=\"" + f2(y) + "\" text-anchor=\"" + anchor + "\"" +
          attrs(cls, {}) + ">" + escapeXml(text) + "</text>\n";
}

void Svg::beginGroup(const std::string& tooltip) {
  out_ += "<g><title>" + escapeXml(tooltip) + "</title>\n";
}

void Svg::endGroup() { out_ += "</g>\n"; }

void Svg::axes(const PlotFrame& f, const std::string& x_title, const std::string& y_title,
               int x_ticks, int y_ticks) {
  const std::vector<double> xt = niceTicks(f.x0, f.x1, x_ticks),
                            yt = niceTicks(f.y0, f.y1, y_ticks);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double x : xt) {
    line(f.px(x), f.top, f.px(x), f.top + f.height, "grid");
    text(f.px(x), f.top + f.height + 14, tickLabel(x, xs), "tick", "middle");
  }
  for (double y : yt) {
    line(f.left, f.py(y), f.left + f.width, f.py(y), "grid");
    text(f.left - 5, f.py(y) + 4, tickLabel(y, ys), "tick", "end");
  }
  rect(f.left, f.top, f.width, f.height, "frame");
  text(f.left + f.width / 2, f.top + f.height + 30, x_title, "axis-title", "middle");
  out_ += "<text class=\"axis-title\" text-anchor=\"middle\" transform=\"translate(" +
          f2(f.left - 44) + "," + f2(f.top + f.height / 2) + ") rotate(-90)\">" +
          escapeXml(y_title) + "</text>\n";
}

std::string Svg::str() const { return out_ + "</svg>\n"; }

std::string svgPoints(const std::vector<Eigen::Vector2d>& pixels) {
  std::string s;
  for (const Eigen::Vector2d& p : pixels) {
    if (!p.allFinite()) continue;
    if (!s.empty()) s += ' ';
    s += f2(p.x()) + "," + f2(p.y());
  }
  return s;
}

const char* paletteColour(std::size_t i) {
  static const char* const kPalette[8] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                          "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};
  return kPalette[i % 8];
}

}  // namespace clearstep::reports_detail
