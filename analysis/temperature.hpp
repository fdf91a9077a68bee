// Granular temperature per species and Cartesian component (Sec. III "kinetic energy or
// granular temperature"; the paper gives no formula). Definition used here, in energy units
// (J, k_B = 1): T_{alpha,k} = m_alpha < (v_k - <v_k>_alpha)^2 >_alpha, the average over the
// N_alpha particles of species alpha in one frame (population variance, divisor N_alpha).
// The species' mean velocity is subtracted because the tray drives a collective oscillation
// that is not agitation. T_alpha = (T_x + T_y) / 2 is the temperature per degree of freedom.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace granseg::analysis {

struct SpeciesTemperature {
  double x = 0, y = 0;  // J
  int count = 0;        // particles of the species; x = y = 0 when none
  double mean() const { return 0.5 * (x + y); }
};

std::array<SpeciesTemperature, 2> granular_temperature(const std::vector<double>& vx, const std::vector<double>& vy,
                                                       const std::vector<std::uint8_t>& species,
                                                       const std::array<double, 2>& mass_kg);

}  // namespace granseg::analysis
