// The random stream of a run, one of two (the scene's `random_stream`):
//  - boost_mt19937_64 (default since model version 4): Boost.Random's 64-bit Mersenne Twister
//    with its ziggurat sampler (boost::random::normal_distribution);
//  - gsl_mt19937: GSL's MT19937 with GSL's ziggurat Gaussian sampler (gsl_ran_gaussian_ziggurat,
//    Marsaglia & Tsang 2000), the default up to model version 3, about half as fast per
//    Gaussian: GSL's sampler spends an integer division on each draw (docs/performance.md).
// One stream per run, seeded from the scene, so a scene file and a seed give bit-identical
// output; its state can be saved and restored for resuming.
#pragma once
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/always_inline.hpp"
#include "sim/scene.hpp"

namespace granseg {

class RandomStream {
 public:
  RandomStream(RandomStreamKind kind, std::uint64_t seed)
      : boost_(kind == RandomStreamKind::kBoostMt19937_64),
        gsl_(boost_ ? nullptr : gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free) {
    if (boost_)
      engine_.seed(seed);
    else
      gsl_rng_set(gsl_.get(), static_cast<unsigned long>(seed));
  }
  GRANSEG_ALWAYS_INLINE double gaussian() {
    return boost_ ? gaussian_(engine_) : gsl_ran_gaussian_ziggurat(gsl_.get(), 1.0);
  }
  double uniform() { return boost_ ? uniform_(engine_) : gsl_rng_uniform(gsl_.get()); }  // [0, 1)
  std::vector<unsigned char> save() const {
    if (boost_) {  // Boost's text form of the engine's state
      std::ostringstream out;
      out << engine_;
      const std::string text = out.str();
      return {text.begin(), text.end()};
    }
    auto* p = static_cast<const unsigned char*>(gsl_rng_state(gsl_.get()));
    return {p, p + gsl_rng_size(gsl_.get())};
  }
  void restore(const std::vector<unsigned char>& bytes) {
    if (boost_) {
      const std::string text(bytes.begin(), bytes.end());
      std::istringstream in(text);
      Engine restored;
      in >> restored;
      // Boost's reader stops at the end of the text, which the stream's flags may report as a
      // failure: the state is checked by writing it back instead.
      std::ostringstream again;
      again << restored;
      if (again.str() != text) throw std::runtime_error("random stream state unreadable (boost_mt19937_64)");
      engine_ = restored;
      return;
    }
    if (bytes.size() != gsl_rng_size(gsl_.get())) throw std::runtime_error("random stream state of wrong size");
    std::copy(bytes.begin(), bytes.end(), static_cast<unsigned char*>(gsl_rng_state(gsl_.get())));
  }

 private:
  using Engine = boost::random::mt19937_64;
  bool boost_;
  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> gsl_;  // only for the GSL stream
  Engine engine_;
  // Both Boost samplers are stateless (no cached second draw): the engine is the whole state.
  boost::random::normal_distribution<double> gaussian_;
  boost::random::uniform_01<double> uniform_;
};

}  // namespace granseg
