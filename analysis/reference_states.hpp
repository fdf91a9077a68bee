// Reference configurations of a scene's c's, against which a measured state is placed on the
// scale from mixed to fully segregated.
#pragma once
#include "analysis/disks.hpp"

namespace granseg::analysis {

// n c's of the given radius in one compact hexagonal close-packed cluster (centre spacing 2 R),
// the n lattice sites nearest the box centre: the most segregated state the c's can reach.
CDisks close_packed_cluster(int n, double radius, const Box& box);

// The available area fraction for the p's (available_area_fraction) with every c in that one
// cluster: the top of the scale on which the available area measures segregation.
double one_cluster_available_area(int n, double radius_c, double radius_p, const Box& box);

}  // namespace granseg::analysis
