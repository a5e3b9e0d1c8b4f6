// Exact distance between convex hulls of point sets with CGAL's Polytope_distance_d (a quadratic
// program solved in exact arithmetic). Kept alone in this file because CGAL is slow to compile.
#include <CGAL/Gmpzf.h>
#include <CGAL/Homogeneous.h>
#include <CGAL/Polytope_distance_d.h>
#include <CGAL/Polytope_distance_d_traits_3.h>

#include <cmath>
#include <iterator>

#include "geometry/distance.h"

namespace dvr::geometry {

double exact_hull_distance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                           Eigen::Vector3d* point_a, Eigen::Vector3d* point_b) {
  DVR_DEMAND(!a.empty() && !b.empty(), "exact_hull_distance needs two non-empty point sets");
  using Kernel = CGAL::Homogeneous<double>;
  using Traits = CGAL::Polytope_distance_d_traits_3<Kernel, CGAL::Gmpzf, double>;
  using Distance = CGAL::Polytope_distance_d<Traits>;
  using Point = Kernel::Point_3;
  std::vector<Point> pa, pb;
  pa.reserve(a.size());
  pb.reserve(b.size());
  for (const auto& p : a) pa.emplace_back(p.x(), p.y(), p.z(), 1.0);
  for (const auto& p : b) pb.emplace_back(p.x(), p.y(), p.z(), 1.0);
  Distance dist(pa.begin(), pa.end(), pb.begin(), pb.end());
  const double squared = CGAL::to_double(dist.squared_distance_numerator()) /
                         CGAL::to_double(dist.squared_distance_denominator());
  auto read_point = [](auto begin, auto end) {
    double c[4] = {0, 0, 0, 1};
    int i = 0;
    for (auto it = begin; it != end && i < 4; ++it, ++i) c[i] = CGAL::to_double(*it);
    return Eigen::Vector3d(c[0] / c[3], c[1] / c[3], c[2] / c[3]);
  };
  if (point_a) *point_a = read_point(dist.realizing_point_p_coordinates_begin(), dist.realizing_point_p_coordinates_end());
  if (point_b) *point_b = read_point(dist.realizing_point_q_coordinates_begin(), dist.realizing_point_q_coordinates_end());
  return std::sqrt(std::max(0.0, squared));
}

}  // namespace dvr::geometry
