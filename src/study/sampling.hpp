// Deterministic sampling for lhs and sobol designs: counter-based, so that the point of run i is
// computed from (seed, i) alone, without generating the points before it and without any state.
//
// Latin hypercube (McKay, Beckman & Conover 1979): in dimension j, run i falls in stratum
// pi_j(i) of n equal strata, pi_j a pseudo-random permutation of [0, n) keyed by (seed, j), and
// at a pseudo-random position u in that stratum: x = (pi_j(i) + u) / n. Every stratum of every
// dimension holds exactly one of the n points.
//
// Sobol' (Sobol' 1967; Bratley & Fox 1988, ACM TOMS 14(1), Gray-code order of Antonov & Saleev
// 1979) with the direction numbers of S. Joe and F. Y. Kuo, "Constructing Sobol sequences with
// better two-dimensional projections", SIAM J. Sci. Comput. 30 (2008) 2635-2654, file
// new-joe-kuo-6.21201 (first kSobolDimensions dimensions). Points 0 .. 2^k - 1 are a
// (t, k, s)-net: in every single dimension each of the 2^k dyadic intervals holds one point.
// Scrambling is a random digital shift: every coordinate's 32 bits XOR a seeded 32-bit word.
#pragma once

#include <cstdint>

namespace egress::study {

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix.
std::uint64_t mix64(std::uint64_t x);

/// A pseudo-random bijection of [0, n) keyed by `key`: a 6-round Feistel network on the
/// smallest even-bit power of two >= n, cycle-walked back into [0, n) (Black & Rogaway 2002).
/// index must be < n; n in [1, 2^62].
std::uint64_t permute_index(std::uint64_t index, std::uint64_t n, std::uint64_t key);

/// A double in [0, 1) from the top 53 bits of a hash.
double unit_interval(std::uint64_t hash);

/// Latin hypercube coordinate in [0, 1) of point `index` (< n) in `dimension`.
double lhs_coordinate(std::uint64_t seed, int dimension, std::uint64_t index, std::uint64_t n);

/// Number of Sobol' dimensions with direction numbers here.
inline constexpr int kSobolDimensions = 21;
/// Largest Sobol' point index (32-bit direction numbers).
inline constexpr std::uint64_t kSobolMaxIndex = 0xFFFFFFFFull;

/// The 32-bit integer of Sobol' point `index` (<= kSobolMaxIndex, Gray-code order: point 0 is
/// 0) in `dimension` (0-based, < kSobolDimensions); the coordinate is this / 2^32.
std::uint32_t sobol_bits(std::uint64_t index, int dimension);

/// The digital shift of `dimension` for a seed: 0 for seed 0 (unscrambled), else a hash.
std::uint32_t sobol_shift(std::uint64_t seed, int dimension);

/// Coordinate in [0, 1): (sobol_bits(index, dimension) XOR sobol_shift(seed, dimension)) / 2^32.
double sobol_coordinate(std::uint64_t seed, int dimension, std::uint64_t index);

/// The primitive polynomial of a dimension, as Joe and Kuo give it: degree s and the
/// coefficient bits a (x^s + a_1 x^(s-1) + ... + a_(s-1) x + 1, a_1 the highest bit of a).
/// The first dimension (all m = 1, van der Corput) is given as s = 0.
struct SobolPolynomial {
  int degree;
  std::uint32_t coefficients;
};
SobolPolynomial sobol_polynomial(int dimension);
/// The initial direction integers m_1 .. m_s of a dimension (m_k odd and < 2^k).
const std::uint32_t* sobol_initial_m(int dimension);

}  // namespace egress::study
