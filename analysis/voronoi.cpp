// The only translation unit that includes CGAL (it is slow to compile).
#include "analysis/voronoi.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <limits>
#include <utility>

#include "analysis/polygon.hpp"

namespace granseg::analysis {
namespace {

// Exact predicates keep the triangulation valid for the degenerate inputs of lattices
// (four cocircular points in a square lattice); circumcentres are computed in doubles.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

Delaunay triangulate(const CDisks& c) {
  std::vector<std::pair<Kernel::Point_2, std::size_t>> points;
  points.reserve(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) points.emplace_back(Kernel::Point_2(c.x[i], c.y[i]), i);
  return Delaunay(points.begin(), points.end());
}

// The Voronoi cell of v among all c's, clipped to `whole`: the intersection of the half-planes
// towards its Delaunay neighbours; with fewer than three points (or all collinear) every other
// point is a neighbour.
Polygon clipped_cell(const Delaunay& dt, Delaunay::Vertex_handle v, const Polygon& whole) {
  const Point centre{v->point().x(), v->point().y()};
  Polygon cell = whole;
  if (dt.dimension() == 2) {
    auto n = dt.incident_vertices(v), done = n;
    do {
      if (dt.is_infinite(n)) continue;
      cell = clip_to_nearer(cell, centre, {n->point().x(), n->point().y()});
    } while (++n != done);
  } else {
    for (auto w = dt.finite_vertices_begin(); w != dt.finite_vertices_end(); ++w)
      if (Delaunay::Vertex_handle(w) != v) cell = clip_to_nearer(cell, centre, {w->point().x(), w->point().y()});
  }
  return cell;
}

}  // namespace

std::vector<double> voronoi_densities(const CDisks& c, const Box&) {
  std::vector<double> rho(c.size(), std::numeric_limits<double>::quiet_NaN());
  if (c.size() < 3) return rho;
  const Delaunay dt = triangulate(c);
  if (dt.dimension() < 2) return rho;  // collinear: every cell is unbounded
  const double hexagon = 2.0 * std::sqrt(3.0) * c.radius * c.radius;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    // The cell's vertices are the circumcentres of the incident triangles, counter-clockwise;
    // an infinite incident face means the cell is unbounded (v is on the convex hull).
    Polygon cell;
    bool bounded = true;
    auto f = dt.incident_faces(v), done = f;
    do {
      if (dt.is_infinite(f)) {
        bounded = false;
        break;
      }
      const Kernel::Point_2 q = dt.circumcenter(f);
      cell.push_back({q.x(), q.y()});
    } while (++f != done);
    if (bounded) rho[v->info()] = hexagon / polygon_area(cell);
  }
  return rho;
}

std::vector<double> voronoi_densities_clipped(const CDisks& c, const Box& box) {
  std::vector<double> rho(c.size(), std::numeric_limits<double>::quiet_NaN());
  if (c.size() == 0) return rho;
  const Polygon whole = rectangle(0, 0, box.length_x, box.length_y);
  const double hexagon = 2.0 * std::sqrt(3.0) * c.radius * c.radius;
  const Delaunay dt = triangulate(c);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const double area = polygon_area(clipped_cell(dt, v, whole));
    if (area > 0) rho[v->info()] = hexagon / area;
  }
  return rho;
}

std::vector<double> excluded_areas(const CDisks& c, const Box& box, double exclusion_radius) {
  std::vector<double> area(c.size(), 0.0);
  const Polygon whole = rectangle(0, 0, box.length_x, box.length_y);
  if (c.size() == 0) return area;
  const Delaunay dt = triangulate(c);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const Point centre{v->point().x(), v->point().y()};
    area[v->info()] = disk_polygon_intersection_area(centre, exclusion_radius, clipped_cell(dt, v, whole));
  }
  return area;
}

double available_area_fraction(const CDisks& c, const Box& box, double radius_p) {
  double excluded = 0;
  for (double a : excluded_areas(c, box, c.radius + radius_p)) excluded += a;
  return 1.0 - excluded / box.area();
}

}  // namespace granseg::analysis
