// Counter-based Latin hypercube and Sobol' points (see study/sampling.hpp).
#include "study/sampling.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

namespace egress::study {

// ---------------------------------------------------------------- hashing and permutations

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double unit_interval(std::uint64_t hash) { return static_cast<double>(hash >> 11) * 0x1.0p-53; }

std::uint64_t permute_index(std::uint64_t index, std::uint64_t n, std::uint64_t key) {
  if (n <= 1) return 0;
  // Domain 2^(2h) >= n: a balanced Feistel network on two h-bit halves is a bijection of it.
  // Cycle-walking (apply again while outside [0, n)) restricts it to a bijection of [0, n);
  // the domain is less than 4n, so fewer than 4 rounds of walking are expected.
  const int bits = std::max(2, static_cast<int>(std::bit_width(n - 1)));
  const int half = (bits + 1) / 2;
  const std::uint64_t mask = (std::uint64_t{1} << half) - 1;
  constexpr int kRounds = 6;
  std::array<std::uint64_t, kRounds> round_keys{};
  for (int r = 0; r < kRounds; ++r) round_keys[r] = mix64(key + 0x632BE59BD9B4E019ull * (r + 1));

  std::uint64_t x = index;
  do {
    std::uint64_t left = x >> half;
    std::uint64_t right = x & mask;
    for (int r = 0; r < kRounds; ++r) {
      const std::uint64_t f = mix64(right ^ round_keys[r]) & mask;
      const std::uint64_t next_right = left ^ f;
      left = right;
      right = next_right;
    }
    x = (left << half) | right;
  } while (x >= n);
  return x;
}

double lhs_coordinate(std::uint64_t seed, int dimension, std::uint64_t index, std::uint64_t n) {
  const std::uint64_t key =
      mix64(seed ^ mix64(0xA5A5A5A5ull + static_cast<std::uint64_t>(dimension)));
  const std::uint64_t stratum = permute_index(index, n, key);
  const double u = unit_interval(mix64(key ^ mix64(index ^ 0xD1B54A32D192ED03ull)));
  const double x = (static_cast<double>(stratum) + u) / static_cast<double>(n);
  // (stratum + u) can round up to stratum + 1 for u within an ulp of 1: stay below 1.
  return x < 1.0 ? x : std::nextafter(1.0, 0.0);
}

// ---------------------------------------------------------------- Sobol'

namespace {

struct DimensionEntry {
  int degree;                      // s
  std::uint32_t a;                 // polynomial coefficient bits
  std::array<std::uint32_t, 8> m;  // m_1 .. m_s
};

// new-joe-kuo-6.21201, rows d = 2 .. 21 ("d s a m_i"); dimension 1 is van der Corput.
constexpr std::array<DimensionEntry, kSobolDimensions> kTable = {{
    {0, 0, {1}},
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
}};

constexpr int kBits = 32;
using Directions = std::array<std::array<std::uint32_t, kBits>, kSobolDimensions>;

/// V[d][k] = m_(k+1) * 2^(31-k): the direction integers (Bratley & Fox 1988, eq. 2 / Joe & Kuo
/// recurrence m_k = 2 a_1 m_(k-1) ^ ... ^ 2^(s-1) a_(s-1) m_(k-s+1) ^ 2^s m_(k-s) ^ m_(k-s)).
Directions make_directions() {
  Directions v{};
  for (int d = 0; d < kSobolDimensions; ++d) {
    const DimensionEntry& e = kTable[d];
    if (e.degree == 0) {
      for (int k = 0; k < kBits; ++k) v[d][k] = std::uint32_t{1} << (kBits - 1 - k);
      continue;
    }
    const int s = e.degree;
    for (int k = 0; k < s; ++k) v[d][k] = e.m[k] << (kBits - 1 - k);
    for (int k = s; k < kBits; ++k) {
      std::uint32_t x = v[d][k - s] ^ (v[d][k - s] >> s);
      for (int i = 1; i <= s - 1; ++i) {
        if ((e.a >> (s - 1 - i)) & 1u) x ^= v[d][k - i];
      }
      v[d][k] = x;
    }
  }
  return v;
}

const Directions& directions() {
  static const Directions v = make_directions();  // thread-safe initialisation
  return v;
}

}  // namespace

std::uint32_t sobol_bits(std::uint64_t index, int dimension) {
  const auto& v = directions()[dimension];
  std::uint64_t gray = index ^ (index >> 1);
  std::uint32_t x = 0;
  for (int k = 0; gray != 0 && k < kBits; ++k, gray >>= 1) {
    if (gray & 1u) x ^= v[k];
  }
  return x;
}

std::uint32_t sobol_shift(std::uint64_t seed, int dimension) {
  if (seed == 0) return 0;
  return static_cast<std::uint32_t>(
      mix64(seed ^ mix64(0x50B01ull + static_cast<std::uint64_t>(dimension))) >> 32);
}

double sobol_coordinate(std::uint64_t seed, int dimension, std::uint64_t index) {
  return static_cast<double>(sobol_bits(index, dimension) ^ sobol_shift(seed, dimension)) *
         0x1.0p-32;
}

SobolPolynomial sobol_polynomial(int dimension) {
  return {kTable[dimension].degree, kTable[dimension].a};
}

const std::uint32_t* sobol_initial_m(int dimension) { return kTable[dimension].m.data(); }

}  // namespace egress::study
