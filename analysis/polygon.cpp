#include "analysis/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace granseg::analysis {

Polygon rectangle(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

double polygon_area(const Polygon& p) {
  double s = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point& a = p[k];
    const Point& b = p[(k + 1) % p.size()];
    s += a.x * b.y - b.x * a.y;
  }
  return 0.5 * s;
}

Polygon clip_to_nearer(const Polygon& p, Point a, Point b) {
  // Keep points q with (q - m) . (b - a) <= 0, m the midpoint of a and b (Sutherland-Hodgman).
  const double nx = b.x - a.x, ny = b.y - a.y;
  const double mx = 0.5 * (a.x + b.x), my = 0.5 * (a.y + b.y);
  auto side = [&](const Point& q) { return (q.x - mx) * nx + (q.y - my) * ny; };
  Polygon out;
  out.reserve(p.size() + 1);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point& u = p[k];
    const Point& v = p[(k + 1) % p.size()];
    const double su = side(u), sv = side(v);
    if (su <= 0) out.push_back(u);
    if ((su < 0 && sv > 0) || (su > 0 && sv < 0)) {
      const double t = su / (su - sv);
      out.push_back({u.x + t * (v.x - u.x), u.y + t * (v.y - u.y)});
    }
  }
  return out;
}

namespace {

// Signed area of the disk of radius r about the origin intersected with the triangle
// (origin, a, b): straight pieces of ab inside the disk contribute their triangle, pieces
// outside contribute the circular sector they subtend.
double disk_triangle_signed_area(Point a, Point b, double r) {
  const double r2 = r * r;
  auto sector = [&](Point u, Point v) { return 0.5 * r2 * std::atan2(u.x * v.y - u.y * v.x, u.x * v.x + u.y * v.y); };
  auto triangle = [](Point u, Point v) { return 0.5 * (u.x * v.y - u.y * v.x); };
  // Points a + t (b - a) on the circle: |a|^2 + 2 t a.d + t^2 |d|^2 = r^2.
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double qa = dx * dx + dy * dy;
  if (qa == 0) return 0;
  const double qb = a.x * dx + a.y * dy;
  const double qc = a.x * a.x + a.y * a.y - r2;
  const double disc = qb * qb - qa * qc;
  if (disc <= 0) return sector(a, b);  // the line misses the disk (or touches it)
  const double root = std::sqrt(disc);
  const double t0 = std::clamp((-qb - root) / qa, 0.0, 1.0);
  const double t1 = std::clamp((-qb + root) / qa, 0.0, 1.0);
  const Point p0{a.x + t0 * dx, a.y + t0 * dy}, p1{a.x + t1 * dx, a.y + t1 * dy};
  return sector(a, p0) + triangle(p0, p1) + sector(p1, b);
}

}  // namespace

double disk_polygon_intersection_area(Point centre, double radius, const Polygon& p) {
  double s = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point& u = p[k];
    const Point& v = p[(k + 1) % p.size()];
    s += disk_triangle_signed_area({u.x - centre.x, u.y - centre.y}, {v.x - centre.x, v.y - centre.y}, radius);
  }
  return std::abs(s);
}

}  // namespace granseg::analysis
