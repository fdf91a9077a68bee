// Plane geometry for the exact available area: convex polygons clipped by half-planes and
// the exact area of a disk intersected with a convex polygon.
#pragma once
#include <vector>

namespace granseg::analysis {

struct Point {
  double x = 0, y = 0;
};
using Polygon = std::vector<Point>;  // convex, counter-clockwise

Polygon rectangle(double x0, double y0, double x1, double y1);
// Signed area (shoelace), > 0 for counter-clockwise vertices.
double polygon_area(const Polygon& p);
// The part of `p` on the side of the bisector of a and b that holds a (points closer to a).
Polygon clip_to_nearer(const Polygon& p, Point a, Point b);
// Exact area of the intersection of the disk (centre, radius) with the convex polygon p.
double disk_polygon_intersection_area(Point centre, double radius, const Polygon& p);

}  // namespace granseg::analysis
