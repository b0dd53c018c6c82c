#include "render/overlay.h"

#include <algorithm>
#include <cmath>

namespace basereact {

std::vector<Segment> DashedPath(const std::vector<Eigen::Vector3d>& points,
                                const PathStyle& style) {
  std::vector<Segment> out;
  // drop repeated points (a path at rest at its ends samples the same point many times)
  std::vector<Eigen::Vector3d> p;
  for (const Eigen::Vector3d& q : points) {
    if (p.empty() || (q - p.back()).norm() > 1e-6) p.push_back(q);
  }
  if (p.size() < 2) return out;
  auto segment = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool arrow, double width) {
    Segment s;
    s.a = a;
    s.b = b;
    s.width = width;
    s.arrow = arrow;
    std::copy(style.rgba, style.rgba + 4, s.rgba);
    out.push_back(s);
  };
  // 1. dashes: walk the polyline, "on" for `dash` metres, "off" for `dash` metres
  double phase = 0;  // distance into the current dash/gap period
  bool on = true;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    Eigen::Vector3d a = p[i];
    const Eigen::Vector3d b = p[i + 1];
    double left = (b - a).norm();
    const Eigen::Vector3d u = (b - a) / left;
    while (left > 1e-12) {
      double step = std::min(left, style.dash - phase);
      Eigen::Vector3d c = a + step * u;
      if (on && step > 1e-9) segment(a, c, false, style.width);
      a = c;
      left -= step;
      phase += step;
      if (phase >= style.dash - 1e-12) {
        phase = 0;
        on = !on;
      }
    }
  }
  // 2. the arrow, along the last non-degenerate direction, tip at the end
  if (style.arrow_length > 0) {
    const Eigen::Vector3d end = p.back();
    const Eigen::Vector3d u = (end - p[p.size() - 2]).normalized();
    segment(end - style.arrow_length * u, end, true, 2.5 * style.width);
  }
  return out;
}

}  // namespace basereact
