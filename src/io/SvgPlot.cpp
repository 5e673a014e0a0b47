#include "io/SvgPlot.hpp"

#include "io/Output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace aeromol::io {
namespace {
// "Nice" tick spacing for a range.
double tickStep(double range) {
  const double raw = range / 5.0, p = std::pow(10.0, std::floor(std::log10(raw))), f = raw / p;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * p;
}
std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}
}  // namespace

void writeSvgPlot(const std::string& path, const std::vector<SvgPanel>& panels) {
  const double W = 420, H = 320, ml = 70, mr = 15, mt = 30, mb = 50;
  std::ofstream f(path);
  if (!f) throw IoError(path + ": cannot write plot");
  f << fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}' font-family='sans-serif' "
      "font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n",
      W * panels.size(), H);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const auto& pn = panels[p];
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const auto& s : pn.series)
      for (std::size_t k = 0; k < s.x.size(); ++k)
        if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) {
          x0 = std::min(x0, s.x[k]);
          x1 = std::max(x1, s.x[k]);
          y0 = std::min(y0, s.y[k]);
          y1 = std::max(y1, s.y[k]);
        }
    for (const auto& m : pn.markers)
      if (std::isfinite(m.x) && std::isfinite(m.y)) {
        x0 = std::min(x0, m.x);
        x1 = std::max(x1, m.x);
        y0 = std::min(y0, m.y);
        y1 = std::max(y1, m.y);
      }
    if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    if (pn.zero_line) y0 = std::min(y0, 0.0), y1 = std::max(y1, 0.0);
    if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
    if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
    const double pad = 0.05 * (y1 - y0);
    y0 -= pad;
    y1 += pad;
    const double ox = W * p;
    auto X = [&](double v) { return ox + ml + (v - x0) / (x1 - x0) * (W - ml - mr); };
    auto Y = [&](double v) { return H - mb - (v - y0) / (y1 - y0) * (H - mt - mb); };
    f << fmt::format("<rect x='{}' y='{}' width='{}' height='{}' fill='none' stroke='black'/>\n", ox + ml, mt,
                     W - ml - mr, H - mt - mb);
    for (int axis = 0; axis < 2; ++axis) {
      const double lo = axis ? y0 : x0, hi = axis ? y1 : x1, st = tickStep(hi - lo);
      for (double v = std::ceil(lo / st) * st; v <= hi + 1e-9 * st; v += st) {
        const std::string label = fmt::format("{:g}", std::fabs(v) < 1e-9 * st ? 0.0 : v);
        if (axis == 0)
          f << fmt::format(
              "<line x1='{0}' x2='{0}' y1='{1}' y2='{2}' stroke='#ddd'/><text x='{0}' y='{3}' "
              "text-anchor='middle'>{4}</text>\n",
              X(v), mt, H - mb, H - mb + 16, label);
        else
          f << fmt::format(
              "<line x1='{0}' x2='{1}' y1='{2}' y2='{2}' stroke='#ddd'/><text x='{3}' y='{4}' "
              "text-anchor='end'>{5}</text>\n",
              ox + ml, ox + W - mr, Y(v), ox + ml - 4, Y(v) + 4, label);
      }
    }
    if (pn.zero_line)
      f << fmt::format("<line x1='{0}' x2='{1}' y1='{2}' y2='{2}' stroke='black' stroke-dasharray='4,3'/>\n", ox + ml,
                       ox + W - mr, Y(0.0));
    f << fmt::format("<text x='{}' y='18' text-anchor='middle' font-weight='bold'>{}</text>\n", ox + W / 2,
                     esc(pn.title));
    f << fmt::format("<text x='{}' y='{}' text-anchor='middle'>{}</text>\n", ox + ml + (W - ml - mr) / 2, H - 12,
                     esc(pn.xlabel));
    f << fmt::format("<text transform='translate({},{}) rotate(-90)' text-anchor='middle'>{}</text>\n", ox + 16,
                     mt + (H - mt - mb) / 2, esc(pn.ylabel));
    double ly = mt + 14;
    for (const auto& s : pn.series) {
      std::string pts;
      for (std::size_t k = 0; k < s.x.size(); ++k)
        if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) {
          pts += fmt::format("{:.2f},{:.2f} ", X(s.x[k]), Y(s.y[k]));
          f << fmt::format("<circle cx='{:.2f}' cy='{:.2f}' r='3' fill='{}'/>\n", X(s.x[k]), Y(s.y[k]), s.color);
        }
      f << fmt::format("<polyline points='{}' fill='none' stroke='{}' stroke-width='1.5'/>\n", pts, s.color);
      f << fmt::format("<text x='{}' y='{}' fill='{}'>{}</text>\n", ox + ml + 8, ly, s.color, esc(s.label));
      ly += 14;
    }
    for (const auto& m : pn.markers) {
      if (!std::isfinite(m.x) || !std::isfinite(m.y)) continue;
      f << fmt::format("<line x1='{0:.2f}' x2='{0:.2f}' y1='{1}' y2='{2}' stroke='{3}' stroke-dasharray='2,2'/>\n",
                       X(m.x), mt, H - mb, m.color);
      f << fmt::format("<circle cx='{:.2f}' cy='{:.2f}' r='6' fill='none' stroke='{}' stroke-width='2'/>\n", X(m.x),
                       Y(m.y), m.color);
      const bool right = X(m.x) < ox + W / 2;
      f << fmt::format("<text x='{:.2f}' y='{:.2f}' fill='{}' text-anchor='{}'>{}</text>\n",
                       X(m.x) + (right ? 8 : -8), Y(m.y) - 8, m.color, right ? "start" : "end", esc(m.label));
    }
  }
  f << "</svg>\n";
  f.close();
  if (!f) throw IoError(path + ": writing the plot failed (disk full?)");
}

}  // namespace aeromol::io
