#pragma once
// Minimal line plots written as SVG, so that commands like `aeromol sweep` can leave a figure
// without a plotting stack. One or more panels side by side, each with series of (x, y) points.
#include <string>
#include <vector>

namespace aeromol::io {

struct SvgSeries {
  std::string label;
  std::vector<double> x, y;
  std::string color = "#1f77b4";
};

// A marked point (e.g. a flutter crossing): a ring, a dashed vertical line and a label.
struct SvgMarker {
  double x = 0.0, y = 0.0;
  std::string label;
  std::string color = "#d62728";
};

struct SvgPanel {
  std::string title, xlabel, ylabel;
  std::vector<SvgSeries> series;
  bool zero_line = false;  // draw y = 0
  std::vector<SvgMarker> markers;
};

void writeSvgPlot(const std::string& path, const std::vector<SvgPanel>& panels);

}  // namespace aeromol::io
