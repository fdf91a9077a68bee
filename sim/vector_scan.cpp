// Compiled with -mavx512f -mavx512vl -ffp-contract=off (sim/CMakeLists.txt); run only where the
// CPU has them. Each lane computes what engine.cpp's relative() and may_touch_within() compute,
// operation for operation: max of the clocks, drifts to it, differences, dot products.
#include "sim/vector_scan.hpp"

// GCC 12 warns inside its own header about the undefined source that _mm512_max_pd passes.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <cstddef>

namespace granseg {

std::uint32_t scan_approaching_avx512(const ParticleRecord* particles, const std::uint32_t* row, std::uint32_t count,
                                      const ParticleRecord& a, const std::array<double, 2>& radius, double bound,
                                      std::uint32_t skip, std::uint32_t* out) {
  const __m512d t_a = _mm512_set1_pd(a.t_pos), x_a = _mm512_set1_pd(a.x), y_a = _mm512_set1_pd(a.y);
  const __m512d vx_a = _mm512_set1_pd(a.vx), vy_a = _mm512_set1_pd(a.vy);
  const __m512d radius_a = _mm512_set1_pd(radius[a.species]);
  const __m512d radius_c = _mm512_set1_pd(radius[0]), radius_p = _mm512_set1_pd(radius[1]);
  const __m512d until = _mm512_set1_pd(bound), zero = _mm512_setzero_pd(), minus_two = _mm512_set1_pd(-2.0);
  const __m256i skipped = _mm256_set1_epi32(static_cast<int>(skip));
  // Gathers address record j's field at base + 8 * (8 j) bytes.
  const double* base = &particles[0].x;
  const int* species_word =
      reinterpret_cast<const int*>(reinterpret_cast<const char*>(particles) + offsetof(ParticleRecord, species));
  std::uint32_t found = 0;
  for (std::uint32_t k = 0; k < count; k += 8) {
    const __mmask8 in_row = count - k >= 8 ? __mmask8(0xFF) : static_cast<__mmask8>((1u << (count - k)) - 1);
    const __m256i j = _mm256_maskz_loadu_epi32(in_row, row + k);
    const __mmask8 lanes = in_row & _mm256_cmpneq_epi32_mask(j, skipped);
    const __m256i at = _mm256_slli_epi32(j, 3);
    const __m512d x_b = _mm512_mask_i32gather_pd(zero, lanes, at, base + 0, 8);
    const __m512d y_b = _mm512_mask_i32gather_pd(zero, lanes, at, base + 1, 8);
    const __m512d vx_b = _mm512_mask_i32gather_pd(zero, lanes, at, base + 2, 8);
    const __m512d vy_b = _mm512_mask_i32gather_pd(zero, lanes, at, base + 3, 8);
    const __m512d t_b = _mm512_mask_i32gather_pd(zero, lanes, at, base + 4, 8);
    // The species is the low byte of its 32-bit word (the rest is padding).
    const __m256i species_b = _mm256_mmask_i32gather_epi32(_mm256_setzero_si256(), lanes, at, species_word, 8);
    const __m512d radius_b =
        _mm512_mask_blend_pd(_mm256_test_epi32_mask(species_b, _mm256_set1_epi32(0xFF)), radius_c, radius_p);
    const __m512d t_ref = _mm512_max_pd(t_a, t_b);
    const __m512d da = _mm512_sub_pd(t_ref, t_a), db = _mm512_sub_pd(t_ref, t_b);
    const __m512d dx =
        _mm512_sub_pd(_mm512_add_pd(x_a, _mm512_mul_pd(vx_a, da)), _mm512_add_pd(x_b, _mm512_mul_pd(vx_b, db)));
    const __m512d dy =
        _mm512_sub_pd(_mm512_add_pd(y_a, _mm512_mul_pd(vy_a, da)), _mm512_add_pd(y_b, _mm512_mul_pd(vy_b, db)));
    const __m512d dvx = _mm512_sub_pd(vx_a, vx_b), dvy = _mm512_sub_pd(vy_a, vy_b);
    const __m512d contact = _mm512_add_pd(radius_a, radius_b);
    const __m512d b = _mm512_add_pd(_mm512_mul_pd(dx, dvx), _mm512_mul_pd(dy, dvy));
    const __m512d c =
        _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(contact, contact));
    const __m512d reach = _mm512_mul_pd(_mm512_mul_pd(minus_two, b), _mm512_sub_pd(until, t_ref));
    // (b < 0) & !(c > reach), as the scalar test: NGT is true for unordered too.
    const __mmask8 kept = lanes & _mm512_cmp_pd_mask(b, zero, _CMP_LT_OQ) & _mm512_cmp_pd_mask(c, reach, _CMP_NGT_UQ);
    _mm256_mask_compressstoreu_epi32(out + found, kept, j);
    found += static_cast<std::uint32_t>(__builtin_popcount(kept));
  }
  return found;
}

}  // namespace granseg

#pragma GCC diagnostic pop
