#pragma once
// numpy's legacy generator, numpy.random.RandomState (what np.random.seed(s)
// and np.random.normal(...) draw from), bit for bit, after numpy 1.17+'s
// _legacy_seeding, mt19937 and legacy-distributions sources:
//  - seeding with an integer s < 2^32 is MT19937's init_genrand(s), which is
//    also what std::mt19937(s) does;
//  - random_sample() takes two 32-bit outputs a, b:
//    ((a >> 5) * 2^26 + (b >> 6)) / 2^53;
//  - standard_normal() is the polar (Marsaglia) method on 2 u - 1 pairs,
//    rejecting r^2 >= 1 and r^2 == 0; it returns f x2 and keeps f x1 for the
//    next call (RandomState's has_gauss);
//  - normal(loc, scale) is loc + scale * standard_normal().
// Workshop code that calls np.random.seed(42) then reproduces exactly here.

#include <cstdint>
#include <istream>
#include <ostream>
#include <random>

namespace rl::numpy {

class RandomState {
 public:
  /// np.random.seed(seed); numpy refuses seeds of 2^32 and more, and so does
  /// this (std::invalid_argument).
  explicit RandomState(std::uint64_t seed);

  /// np.random.random_sample(): a double in [0, 1) with 53 random bits.
  double random_sample();
  /// np.random.standard_normal().
  double standard_normal();
  /// np.random.normal(loc, scale).
  double normal(double loc, double scale) { return loc + scale * standard_normal(); }

  /// The whole state as text, for checkpoints; load() continues it exactly.
  void save(std::ostream& out) const;
  /// Throws std::runtime_error if the text is malformed.
  void load(std::istream& in);

 private:
  std::mt19937 mt_;
  bool has_gauss_ = false;
  double gauss_ = 0;
};

}  // namespace rl::numpy
