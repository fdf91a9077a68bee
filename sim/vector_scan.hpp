// The scan of a neighbour row that precedes every prediction: which listed partners pass the
// two cheap rejections of a contact before a horizon (pair_prediction.hpp's may_touch_within,
// the same arithmetic). The loop does it after every collision. Here eight partners at a time with AVX-512
// (vector_scan.cpp, compiled for it and with floating-point contraction off, so each lane rounds as the scalar loop
// does and the partners kept are the same, in the same order). The engine calls it only where the CPU runs AVX-512 F
// and VL (vector_scan_available, engine.cpp).
#pragma once
#include <array>
#include <cstdint>

#include "sim/particle_record.hpp"

namespace granseg {

// Writes to out, in row order, the partners j of row[0, count) other than `skip` that particle
// `a` may touch before time `bound` (s): relative position and velocity taken at the later of
// the two clocks, radius per species in m. Returns their number; out holds count slots.
std::uint32_t scan_approaching_avx512(const ParticleRecord* particles, const std::uint32_t* row, std::uint32_t count,
                                      const ParticleRecord& a, const std::array<double, 2>& radius, double bound,
                                      std::uint32_t skip, std::uint32_t* out);

}  // namespace granseg
