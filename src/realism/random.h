// Seeded random numbers for realism (realism/realism.h): one independent stream per purpose, so
// that switching one imperfection on does not change the draws of another, and a run's draws depend
// on its seed only (not on --jobs, the order of runs, or the standard library's distributions).
#ifndef BASEREACT_REALISM_RANDOM_H_
#define BASEREACT_REALISM_RANDOM_H_

#include <cstdint>
#include <random>
#include <string_view>

namespace basereact {

class Rng {
 public:
  // The stream `stream` of seed `seed`: a 64-bit Mersenne Twister (std::mt19937_64, exactly
  // specified by the standard) seeded by SplitMix64 of the seed and a hash of the stream's name.
  Rng(std::uint64_t seed, std::string_view stream);

  double Uniform();  // [0, 1), 53 random bits
  double Normal();   // N(0, 1), Box-Muller (our own: portable across standard libraries)

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace basereact

#endif  // BASEREACT_REALISM_RANDOM_H_
