// SVG rendering of bar and line charts for the case-study figures.
#include "plot_svg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace twtlkit::cli {
namespace {

constexpr double kWidth = 720;
constexpr double kHeight = 420;
constexpr double kLeft = 70;
constexpr double kRight = 180;  // room for the legend
constexpr double kTop = 40;
constexpr double kBottom = 60;
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                    "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

const char* color(std::size_t i) { return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))]; }

/// A "nice" tick step (1, 2 or 5 × 10^k) giving about `target` ticks over [lo, hi].
double tick_step(double lo, double hi, int target) {
  const double span = std::max(hi - lo, 1e-12);
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

struct Frame {
  double x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  double lo = 0, hi = 1;
  [[nodiscard]] double y(double v) const { return y0 - (v - lo) / (hi - lo) * (y0 - y1); }
};

void header(std::string& out, const std::string& title) {
  out += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n<text x=\"{2}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">{3}</text>\n",
      kWidth, kHeight, (kLeft + kWidth - kRight) / 2, escape(title));
}

void y_axis(std::string& out, const Frame& f, const std::string& label) {
  const double step = tick_step(f.lo, f.hi, 6);
  for (double v = std::ceil(f.lo / step - 1e-9) * step; v <= f.hi + 1e-9 * step; v += step) {
    out += fmt::format(
        "<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.2f}\" y2=\"{2:.2f}\" stroke=\"#ddd\"/>"
        "<text x=\"{3}\" y=\"{4:.2f}\" text-anchor=\"end\">{5:g}</text>\n",
        f.x0, f.x1, f.y(v), f.x0 - 6, f.y(v) + 4, std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  out += fmt::format("<line x1=\"{0}\" x2=\"{0}\" y1=\"{1}\" y2=\"{2}\" stroke=\"black\"/>\n", f.x0,
                     f.y0, f.y1);
  out += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2}\" y2=\"{2}\" stroke=\"black\"/>\n", f.x0,
                     f.x1, f.y0);
  out += fmt::format(
      "<text transform=\"translate(18,{0}) rotate(-90)\" text-anchor=\"middle\">{1}</text>\n",
      (f.y0 + f.y1) / 2, escape(label));
}

void legend(std::string& out, const std::vector<std::string>& names, bool dashed_threshold) {
  double y = kTop + 10;
  for (std::size_t i = 0; i < names.size(); ++i, y += 20)
    out += fmt::format(
        "<rect x=\"{0}\" y=\"{1}\" width=\"14\" height=\"10\" fill=\"{2}\"/><text x=\"{3}\" "
        "y=\"{4}\">{5}</text>\n",
        kWidth - kRight + 15, y - 9, color(i), kWidth - kRight + 35, y, escape(names[i]));
  if (dashed_threshold)
    out += fmt::format(
        "<line x1=\"{0}\" x2=\"{1}\" y1=\"{2}\" y2=\"{2}\" stroke=\"black\" "
        "stroke-dasharray=\"5,3\"/><text x=\"{3}\" y=\"{4}\">threshold P_k</text>\n",
        kWidth - kRight + 15, kWidth - kRight + 29, y - 4, kWidth - kRight + 35, y);
}

void range(const std::vector<double>& values, double& lo, double& hi) {
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
}

}  // namespace

std::string render_bar_chart(const BarChart& chart) {
  const std::size_t nc = chart.categories.size();
  const std::size_t ns = chart.series.size();
  for (const auto& s : chart.series)
    if (s.values.size() != nc || (!s.errors.empty() && s.errors.size() != nc))
      throw std::invalid_argument("render_bar_chart: series '" + s.name + "' has " +
                                  std::to_string(s.values.size()) + " values for " +
                                  std::to_string(nc) + " categories");
  if (!chart.thresholds.empty() && chart.thresholds.size() != nc)
    throw std::invalid_argument("render_bar_chart: one threshold per category expected");

  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : chart.series) {
    for (std::size_t c = 0; c < nc; ++c) {
      const double e = s.errors.empty() ? 0.0 : s.errors[c];
      range({s.values[c] - e, s.values[c] + e}, lo, hi);
    }
  }
  for (const auto& t : chart.thresholds)
    if (t) range({*t}, lo, hi);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  Frame f;
  const double pad = std::max((hi - lo) * 0.1, 1e-3);
  f.lo = chart.y_min.value_or(lo - pad);
  f.hi = chart.y_max.value_or(hi + pad);
  if (f.hi <= f.lo) f.hi = f.lo + 1;

  std::string out;
  header(out, chart.title);
  y_axis(out, f, chart.y_label);
  const double group = (f.x1 - f.x0) / std::max<std::size_t>(nc, 1);
  const double bar = group * 0.7 / std::max<std::size_t>(ns, 1);
  for (std::size_t c = 0; c < nc; ++c) {
    const double gx = f.x0 + c * group + group * 0.15;
    for (std::size_t s = 0; s < ns; ++s) {
      const double v = chart.series[s].values[c];
      const double x = gx + s * bar;
      const double top = f.y(std::clamp(v, f.lo, f.hi));
      out += fmt::format(
          "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\"><title>{} "
          "{}: {:.4f}</title></rect>\n",
          x, top, bar * 0.92, std::max(0.0, f.y0 - top), color(s), escape(chart.series[s].name),
          escape(chart.categories[c]), v);
      if (!chart.series[s].errors.empty()) {
        const double e = chart.series[s].errors[c];
        const double cx = x + bar * 0.46;
        const double ya = f.y(std::clamp(v - e, f.lo, f.hi));
        const double yb = f.y(std::clamp(v + e, f.lo, f.hi));
        out += fmt::format(
            "<line x1=\"{0:.2f}\" x2=\"{0:.2f}\" y1=\"{1:.2f}\" y2=\"{2:.2f}\" stroke=\"black\"/>"
            "<line x1=\"{3:.2f}\" x2=\"{4:.2f}\" y1=\"{1:.2f}\" y2=\"{1:.2f}\" stroke=\"black\"/>"
            "<line x1=\"{3:.2f}\" x2=\"{4:.2f}\" y1=\"{2:.2f}\" y2=\"{2:.2f}\" stroke=\"black\"/>\n",
            cx, ya, yb, cx - 4, cx + 4);
      }
    }
    if (!chart.thresholds.empty() && chart.thresholds[c]) {
      const double ty = f.y(*chart.thresholds[c]);
      out += fmt::format(
          "<line x1=\"{:.2f}\" x2=\"{:.2f}\" y1=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"black\" "
          "stroke-width=\"1.5\" stroke-dasharray=\"6,4\"/>\n",
          f.x0 + c * group + group * 0.05, f.x0 + (c + 1) * group - group * 0.05, ty, ty);
    }
    out += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\">{}</text>\n",
                       f.x0 + (c + 0.5) * group, f.y0 + 18, escape(chart.categories[c]));
  }
  std::vector<std::string> names;
  for (const auto& s : chart.series) names.push_back(s.name);
  bool any_threshold = false;
  for (const auto& t : chart.thresholds) any_threshold = any_threshold || t.has_value();
  legend(out, names, any_threshold);
  out += "</svg>\n";
  return out;
}

std::string render_line_chart(const LineChart& chart) {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const auto& s : chart.series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("render_line_chart: series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x and " +
                                  std::to_string(s.y.size()) + " y values");
    range(s.x, xlo, xhi);
    range(s.y, ylo, yhi);
  }
  if (!std::isfinite(xlo)) xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  if (xhi <= xlo) xhi = xlo + 1;
  Frame f;
  const double pad = std::max((yhi - ylo) * 0.08, 1e-6);
  f.lo = chart.y_min.value_or(ylo - pad);
  f.hi = chart.y_max.value_or(yhi + pad);
  if (f.hi <= f.lo) f.hi = f.lo + 1;
  auto px = [&](double x) { return f.x0 + (x - xlo) / (xhi - xlo) * (f.x1 - f.x0); };

  std::string out;
  header(out, chart.title);
  y_axis(out, f, chart.y_label);
  const double step = tick_step(xlo, xhi, 8);
  for (double v = std::ceil(xlo / step - 1e-9) * step; v <= xhi + 1e-9 * step; v += step)
    out += fmt::format(
        "<line x1=\"{0:.2f}\" x2=\"{0:.2f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"black\"/>"
        "<text x=\"{0:.2f}\" y=\"{3}\" text-anchor=\"middle\">{4:g}</text>\n",
        px(v), f.y0, f.y0 + 5, f.y0 + 18, std::abs(v) < 1e-12 * step ? 0.0 : v);
  out += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", (f.x0 + f.x1) / 2,
                     kHeight - 15, escape(chart.x_label));
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const auto& s = chart.series[i];
    if (s.x.empty()) continue;
    std::string points;
    for (std::size_t j = 0; j < s.x.size(); ++j)
      points += fmt::format("{:.2f},{:.2f} ", px(s.x[j]), f.y(std::clamp(s.y[j], f.lo, f.hi)));
    out += fmt::format(
        "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" points=\"{}\"/>\n", color(i),
        points);
    if (s.markers)
      for (std::size_t j = 0; j < s.x.size(); ++j)
        out += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3.5\" fill=\"{}\"/>\n", px(s.x[j]),
                           f.y(std::clamp(s.y[j], f.lo, f.hi)), color(i));
  }
  std::vector<std::string> names;
  for (const auto& s : chart.series) names.push_back(s.name);
  legend(out, names, false);
  out += "</svg>\n";
  return out;
}

}  // namespace twtlkit::cli
