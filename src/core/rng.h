// Deterministic random numbers: every (seed, pixel, sample) gets its own stream, so an
// image is bit-identical whatever the number of threads or the order of tiles.
// PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
// Algorithms for Random Number Generation"), with the stream picked by a hash of the
// pixel and the sequence offset by the sample index.
#pragma once

#include <cstdint>

namespace plumb {

// SplitMix64 finaliser (Steele et al. 2014): a bijective 64-bit mix.
inline uint64_t mix64(uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

class Rng {
  public:
    Rng(uint64_t seed, uint64_t stream) {
        state_ = 0;
        inc_ = (mix64(stream) << 1u) | 1u;
        next();
        state_ += mix64(seed);
        next();
    }
    // Stream for one camera path: pixel index and sample index, under a user seed.
    static Rng forSample(uint64_t seed, uint64_t pixel, uint64_t sample) {
        return Rng(mix64(seed ^ (sample * 0xD1B54A32D192ED03ull)), pixel);
    }

    uint32_t next() {
        uint64_t old = state_;
        state_ = old * 6364136223846793005ull + inc_;
        uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    // Uniform in [0, 1): 24 random bits, so 1 is never returned.
    float uniform() { return float(next() >> 8) * (1.f / 16777216.f); }

  private:
    uint64_t state_, inc_;
};

}  // namespace plumb
