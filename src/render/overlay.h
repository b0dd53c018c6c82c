// Decor drawn into rendered scenes: the desired end-effector path as a dashed line ending in an
// arrow, as in the paper's Figs. 6-7.
#ifndef BASEREACT_RENDER_OVERLAY_H_
#define BASEREACT_RENDER_OVERLAY_H_

#include <Eigen/Core>
#include <vector>

#include "render/offscreen.h"

namespace basereact {

struct PathStyle {
  double dash = 0.06;         // dash length = gap length, along the path (m)
  double width = 0.012;       // line radius (m)
  double arrow_length = 0.2;  // (m); 0: no arrow
  float rgba[4] = {0.05f, 0.05f, 0.05f, 1};
};

// Dashed polyline through `points` (world frame, m; at least two distinct points for anything
// to be drawn), dashes laid out by arc length, and an arrow of `style.arrow_length` whose tip is
// the last point, pointing along the path's final direction.
std::vector<Segment> DashedPath(const std::vector<Eigen::Vector3d>& points, const PathStyle& style);

}  // namespace basereact

#endif  // BASEREACT_RENDER_OVERLAY_H_
