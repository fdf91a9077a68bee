// Measures built on the Voronoi tessellation of the c's (CGAL Delaunay triangulation).
#pragma once
#include <vector>

#include "analysis/disks.hpp"

namespace granseg::analysis {

// Normalised local density of each c (Sec. III): rho_i = 2 sqrt(3) R_c^2 / A_i, with A_i the
// area of its Voronoi cell among the c's; 2 sqrt(3) R_c^2 is the cell of hexagonal close
// packing, so rho_i <= 1 for non-overlapping disks. The paper's rule: "Polygonal cells on the
// edge of the system which are not bounded are discarded", so NaN exactly for the unbounded
// cells (c's on the convex hull); a bounded cell is kept whole even where it reaches past a
// wall, which keeps the low-density cells next to the walls. The box is not used.
std::vector<double> voronoi_densities(const CDisks& c, const Box& box);

// The same density with every cell (bounded or not) clipped to the box, so each c inside the
// box gets a finite rho_i and the cell areas 2 sqrt(3) R_c^2 / rho_i tile the box exactly; it
// shows how much the paper's rule depends on what it discards. NaN only for a c whose clipped
// cell is empty (centre outside the box).
std::vector<double> voronoi_densities_clipped(const CDisks& c, const Box& box);

// Area (m^2) of the Voronoi cell of each c, clipped to the box, intersected with the disk of
// radius `exclusion_radius` about it. The cells clipped to the box tile it, so these areas
// sum exactly to the area of the union of the disks within the box.
std::vector<double> excluded_areas(const CDisks& c, const Box& box, double exclusion_radius);

// Area available to the p's (Sec. III): the fraction of the box Lx Ly in which no c lies
// closer than R_c + R_p, i.e. 1 - area(union of disks of radius R_c + R_p, within the box) /
// (Lx Ly). The reference area is the full box, as in the paper's limits
// 1 - N_c pi (R_c + R_p)^2 / (Lx Ly) (isolated c's) and 1 - N_c 2 sqrt(3) R_c^2 / (Lx Ly)
// (one close-packed domain); it is not shrunk by R_p at the walls (docs/analysis.md).
double available_area_fraction(const CDisks& c, const Box& box, double radius_p);

}  // namespace granseg::analysis
