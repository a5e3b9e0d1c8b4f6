// The only translation unit of the shapes that includes CGAL (it is slow to compile): the 2-D
// convex hull with exact predicates, used for prisms and footprints.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <iterator>

#include "geometry/shape.h"

namespace dvr::geometry {

std::vector<Eigen::Vector2d> convex_hull_2d(const std::vector<Eigen::Vector2d>& points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_2;
  std::vector<Point> in;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y());
  std::vector<Point> out;
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
  std::vector<Eigen::Vector2d> hull;
  hull.reserve(out.size());
  for (const auto& p : out) hull.emplace_back(p.x(), p.y());
  return hull;
}

}  // namespace dvr::geometry
