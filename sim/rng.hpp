// The random stream of a run: GSL's MT19937 generator with GSL's ziggurat Gaussian sampler
// (gsl_ran_gaussian_ziggurat, Marsaglia & Tsang 2000). One stream per run, seeded from the
// scene, so a scene file and a seed give bit-identical output; its state can be saved and
// restored for resuming.
#pragma once
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <algorithm>
#include <vector>

namespace granseg {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : rng_(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free) {
    gsl_rng_set(rng_.get(), static_cast<unsigned long>(seed));
  }
  double gaussian() { return gsl_ran_gaussian_ziggurat(rng_.get(), 1.0); }
  double uniform() { return gsl_rng_uniform(rng_.get()); }  // [0, 1)
  std::vector<unsigned char> save() const {
    auto* p = static_cast<const unsigned char*>(gsl_rng_state(rng_.get()));
    return {p, p + gsl_rng_size(rng_.get())};
  }
  void restore(const std::vector<unsigned char>& bytes) {
    if (bytes.size() != gsl_rng_size(rng_.get())) throw std::runtime_error("random stream state of wrong size");
    std::copy(bytes.begin(), bytes.end(), static_cast<unsigned char*>(gsl_rng_state(rng_.get())));
  }

 private:
  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> rng_;
};

}  // namespace granseg
