// SVG plots (svg_plot.hpp).
#include "cellmatrix/io/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace cellmatrix {
namespace {

// Colour-blind-safe palette (Okabe–Ito).
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#000000", "#F0E442"};
constexpr int kLeft = 62, kRight = 24, kTop = 26, kBottom = 44;

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

struct Range {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  bool empty() const { return !(low <= high); }
};

// Maps data to pixels inside the plot frame.
struct Axes {
  PlotSpec spec;
  Range x, y;

  double px(double v) const {
    const double a = spec.log_x ? std::log10(x.low) : x.low;
    const double b = spec.log_x ? std::log10(x.high) : x.high;
    const double t = spec.log_x ? std::log10(v) : v;
    return kLeft + (b > a ? (t - a) / (b - a) : 0.5) * (spec.width - kLeft - kRight);
  }
  double py(double v) const {
    const double span = y.high - y.low;
    return spec.height - kBottom -
           (span > 0 ? (v - y.low) / span : 0.5) * (spec.height - kTop - kBottom);
  }
};

bool usable_x(const PlotSpec& spec, double x) {
  return std::isfinite(x) && (!spec.log_x || x > 0);
}

Axes axes_for(const PlotSpec& spec, const std::vector<PlotSeries>& series) {
  Axes axes{spec, {}, {}};
  for (const PlotSeries& s : series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!usable_x(spec, s.x[i]) || !std::isfinite(s.y[i])) continue;
      axes.x.add(s.x[i]);
      const double d = i < s.spread.size() && std::isfinite(s.spread[i]) ? s.spread[i] : 0.0;
      axes.y.add(s.y[i] - d);
      axes.y.add(s.y[i] + d);
    }
  }
  if (!axes.x.empty()) {
    for (const PlotBand& b : spec.bands) {
      if (b.from_x > axes.x.high) continue;  // not drawn
      axes.y.add(b.low);
      axes.y.add(b.high);
    }
  }
  if (!axes.y.empty()) {
    const std::vector<double> ticks = nice_ticks(axes.y.low, axes.y.high);
    axes.y.low = std::min(axes.y.low, ticks.front());
    axes.y.high = std::max(axes.y.high, ticks.back());
  }
  return axes;
}

std::string text_at(double x, double y, const std::string& text, const char* anchor,
                    const std::string& extra = "") {
  char head[160];
  std::snprintf(head, sizeof head, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"%s\"%s>", x, y,
                anchor, extra.c_str());
  return head + html_escape(text) + "</text>";
}

std::string line(double x1, double y1, double x2, double y2, const char* style) {
  char text[200];
  std::snprintf(text, sizeof text, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" %s/>", x1,
                y1, x2, y2, style);
  return text;
}

std::string frame_and_ticks(const Axes& a) {
  const PlotSpec& s = a.spec;
  const double x0 = kLeft, x1 = s.width - kRight, y0 = s.height - kBottom, y1 = kTop;
  std::string out =
      line(x0, y0, x1, y0, "stroke=\"#444\"") + line(x0, y0, x0, y1, "stroke=\"#444\"");
  for (double t : nice_ticks(a.y.low, a.y.high)) {
    if (t < a.y.low - 1e-12 * std::abs(a.y.high - a.y.low)) continue;
    out += line(x0, a.py(t), x1, a.py(t), "stroke=\"#e4e4e4\"");
    out += text_at(x0 - 4, a.py(t) + 4, number_text(t), "end");
  }
  std::vector<double> x_ticks;
  if (s.log_x) {
    for (double d = std::floor(std::log10(a.x.low)); d <= std::ceil(std::log10(a.x.high)); ++d) {
      x_ticks.push_back(std::pow(10.0, d));
    }
  } else {
    x_ticks = nice_ticks(a.x.low, a.x.high);
  }
  for (double t : x_ticks) {
    if (t < a.x.low * (1 - 1e-9) - 1e-300 || t > a.x.high * (1 + 1e-9) + 1e-300) continue;
    out += line(a.px(t), y0, a.px(t), y0 + 4, "stroke=\"#444\"");
    out += text_at(a.px(t), y0 + 16, number_text(t), "middle");
  }
  out += text_at((x0 + x1) / 2, s.height - 8.0, s.x_label, "middle");
  char rotate[96];
  std::snprintf(rotate, sizeof rotate, " transform=\"rotate(-90 14 %.1f)\"", (y0 + y1) / 2);
  out += text_at(14, (y0 + y1) / 2, s.y_label, "middle", rotate);
  out += text_at(x0, 16, s.title, "start", " font-weight=\"bold\"");
  return out;
}

// One series: a polyline broken at NaN with a ±spread band, or points with error bars.
std::string draw_series(const Axes& a, const PlotSeries& s, const char* colour) {
  std::string out, path, band_top, band_bottom;
  char buffer[160];
  const auto flush = [&] {
    if (!band_top.empty()) {
      out += "<polygon points=\"" + band_top + band_bottom + "\" fill=\"" + colour +
             "\" fill-opacity=\"0.18\" stroke=\"none\"/>";
    }
    if (!path.empty()) {
      out += "<polyline points=\"" + path + "\" fill=\"none\" stroke=\"" + colour +
             "\" stroke-width=\"1.6\"/>";
    }
    path.clear();
    band_top.clear();
    band_bottom.clear();
  };
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (!usable_x(a.spec, s.x[i]) || !std::isfinite(s.y[i])) {
      flush();
      continue;
    }
    const double x = a.px(s.x[i]), y = a.py(s.y[i]);
    const double d = i < s.spread.size() && std::isfinite(s.spread[i]) ? s.spread[i] : 0.0;
    if (s.points) {
      out += line(x, a.py(s.y[i] - d), x, a.py(s.y[i] + d),
                  (std::string("stroke=\"") + colour + "\"").c_str());
      std::snprintf(buffer, sizeof buffer, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>",
                    x, y, colour);
      out += buffer;
      continue;
    }
    std::snprintf(buffer, sizeof buffer, "%.1f,%.1f ", x, y);
    path += buffer;
    if (!s.spread.empty()) {
      std::snprintf(buffer, sizeof buffer, "%.1f,%.1f ", x, a.py(s.y[i] + d));
      band_top += buffer;
      std::snprintf(buffer, sizeof buffer, "%.1f,%.1f ", x, a.py(s.y[i] - d));
      band_bottom.insert(0, buffer);
    }
  }
  flush();
  return out;
}

constexpr const char* kBandColour = "#2a9d3a";

// The expected ranges as shaded bands with dashed edges (class "expected", which tests and
// style sheets find), clipped to the x range of the data.
std::string draw_bands(const Axes& a) {
  std::string out;
  char buffer[320];
  for (const PlotBand& b : a.spec.bands) {
    if (!std::isfinite(b.low) || !std::isfinite(b.high)) continue;
    const double from = std::max(b.from_x, a.x.low);
    if (from > a.x.high) continue;
    const double x0 = a.px(from), x1 = a.spec.width - kRight;
    const double top = a.py(std::max(b.low, b.high)), bottom = a.py(std::min(b.low, b.high));
    std::snprintf(buffer, sizeof buffer,
                  "<rect class=\"expected\" x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
                  "height=\"%.1f\" fill=\"%s\" fill-opacity=\"0.14\" stroke=\"%s\" "
                  "stroke-dasharray=\"4 3\" stroke-width=\"0.8\"><title>",
                  x0, top, std::max(x1 - x0, 1.0), std::max(bottom - top, 1.0), kBandColour,
                  kBandColour);
    out += buffer + html_escape(b.label) + "</title></rect>";
  }
  return out;
}

std::string legend(const Axes& a, const std::vector<PlotSeries>& series) {
  const PlotSpec& spec = a.spec;
  std::string out;
  double y = kTop + 10.0;
  if (series.size() >= 2) {
    for (std::size_t i = 0; i < series.size(); ++i, y += 14) {
      const char* colour = kColours[i % std::size(kColours)];
      out += line(spec.width - 150.0, y - 4, spec.width - 136.0, y - 4,
                  (std::string("stroke=\"") + colour + "\" stroke-width=\"2\"").c_str());
      out += text_at(spec.width - 132.0, y, series[i].label, "start");
    }
  }
  // Band labels go under the plot's title, left-aligned (they are longer than series names).
  double band_y = kTop + 10.0;
  for (const PlotBand& b : spec.bands) {
    if (b.from_x > a.x.high || !std::isfinite(b.low) || !std::isfinite(b.high)) continue;
    char swatch[200];
    std::snprintf(swatch, sizeof swatch,
                  "<rect x=\"%d\" y=\"%.1f\" width=\"12\" height=\"8\" fill=\"%s\" "
                  "fill-opacity=\"0.3\"/>",
                  kLeft + 4, band_y - 8, kBandColour);
    out += swatch + text_at(kLeft + 20.0, band_y, b.label, "start", " font-size=\"10\"");
    band_y += 13;
  }
  return out;
}

}  // namespace

std::vector<double> nice_ticks(double low, double high, int target) {
  if (!std::isfinite(low) || !std::isfinite(high)) return {0.0};
  if (high < low) std::swap(low, high);
  if (high == low) {
    const double pad = low == 0.0 ? 1.0 : std::abs(low) * 0.1;
    low -= pad;
    high += pad;
  }
  const double raw = (high - low) / std::max(target, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double multiple = 1.0;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    multiple = m;
    if (m * magnitude >= raw) break;
  }
  const double step = multiple * magnitude;
  // k·step as (k·multiple) / 10^n for a magnitude 10^-n, so that 3 × 0.2 reads 0.6 exactly.
  const double inverse = magnitude < 1.0 ? std::round(1.0 / magnitude) : 0.0;
  const auto tick = [&](double k) {
    return inverse > 0 ? k * multiple / inverse : k * multiple * magnitude;
  };
  // From the last multiple of the step at or below `low` to the first at or above `high`.
  const double first = std::floor(low / step);
  std::vector<double> ticks;
  for (int k = 0; k <= 4 * target + 4; ++k) {
    const double t = tick(first + k);
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    if (t >= high - step * 1e-9) break;
  }
  return ticks;
}

std::string svg_plot(const PlotSpec& spec, const std::vector<PlotSeries>& series) {
  char head[256];
  std::snprintf(head, sizeof head,
                "<svg width=\"%d\" height=\"%d\" "
                "viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" font-size=\"11\" "
                "role=\"img\">",
                spec.width, spec.height, spec.width, spec.height);
  std::string out = head;
  out += "<title>" + html_escape(spec.title) + "</title>";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>";
  const Axes axes = axes_for(spec, series);
  if (axes.x.empty() || axes.y.empty()) {
    out += text_at(spec.width / 2.0, spec.height / 2.0, spec.title + ": no data", "middle");
    return out + "</svg>";
  }
  out += draw_bands(axes) + frame_and_ticks(axes);
  for (std::size_t i = 0; i < series.size(); ++i) {
    out += draw_series(axes, series[i], kColours[i % std::size(kColours)]);
  }
  out += legend(axes, series);
  return out + "</svg>";
}

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace cellmatrix
