// Design files: expansion (full factorial, zip, list, lhs, sobol), the sampling sequences'
// defining properties, the documented errors, expand_run and the bundled studies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/study/design.hpp"
#include "study/sampling.hpp"

namespace egress::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kRepo = fs::path(EGRESS_SOURCE_DIR);
const fs::path kData = kRepo / "tests/study/data";
constexpr double kDeg = std::numbers::pi / 180.0;

/// A folder for generated design files, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            (std::string("egress_design_") + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// Writes `text` to `name` in the folder; returns its path.
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  /// A design on the default run (studies/run.json, by absolute path) with these keys.
  fs::path design(json keys, const std::string& name = "design.json") const {
    json d = {{"name", "test"}, {"base", (kRepo / "studies/run.json").string()}};
    d.update(keys);
    return write(name, d.dump(2));
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

template <typename F>
std::vector<io::InputProblem> problems_of(F f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

/// The problems of loading a design with these keys.
std::vector<io::InputProblem> design_problems(const TempDir& dir, json keys) {
  const fs::path file = dir.design(std::move(keys));
  return problems_of([&] { load_design(file); });
}

/// The first problem at `json_path`, or a failure.
const io::InputProblem* at(const std::vector<io::InputProblem>& problems,
                           const std::string& json_path) {
  for (const io::InputProblem& p : problems) {
    if (p.json_path == json_path) return &p;
  }
  std::string all;
  for (const io::InputProblem& p : problems) all += io::format_problem(p) + "\n";
  ADD_FAILURE() << "no problem at " << json_path << "; problems:\n" << all;
  return nullptr;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

json slope(json levels) {
  return {{"name", "slope"}, {"path", "/bank/parametric/slope_deg"}, {"values", levels}};
}

// ---------------------------------------------------------------- full factorial, zip

TEST(FullFactorial, CountAndOrderLastFactorFastest) {
  TempDir dir;
  const Design d = load_design(
      dir.design({{"factors",
                   {slope({10, 20}),
                    {{"path", "/driver/upshift_rpm"}, {"values", {3000, 3500, 4000}}},
                    {{"path", "driver.logic"}, {"values", {"hysteresis", "report_rule"}}}}}}));
  EXPECT_EQ(d.kind, DesignKind::full_factorial);
  ASSERT_EQ(run_count(d), 12);
  EXPECT_EQ(d.factors[0].column, "slope");
  EXPECT_EQ(d.factors[1].column, "/driver/upshift_rpm");  // default: the pointer
  EXPECT_EQ(d.factors[2].pointer, "/driver/logic");       // dotted form converted
  EXPECT_EQ(json(run_levels(d, 0)), json({10, 3000, "hysteresis"}));
  EXPECT_EQ(json(run_levels(d, 1)), json({10, 3000, "report_rule"}));
  EXPECT_EQ(json(run_levels(d, 2)), json({10, 3500, "hysteresis"}));
  EXPECT_EQ(json(run_levels(d, 6)), json({20, 3000, "hysteresis"}));
  EXPECT_EQ(json(run_levels(d, 11)), json({20, 4000, "report_rule"}));
  // Every combination exactly once.
  std::set<std::string> seen;
  for (long id = 0; id < run_count(d); ++id) seen.insert(json(run_levels(d, id)).dump());
  EXPECT_EQ(seen.size(), 12u);
  EXPECT_THROW(run_levels(d, 12), std::out_of_range);
}

TEST(FullFactorial, RangeAndLinspaceLevels) {
  TempDir dir;
  const Design d = load_design(dir.design(
      {{"factors",
        {{{"path", "/bank/parametric/slope_deg"},
          {"range", {{"from", 10}, {"to", 35}, {"step", 5}}}},
         {{"path", "/bank/water_level_m"}, {"range", {{"from", 0}, {"to", 0.3}, {"step", 0.1}}}},
         {{"path", "/initial/speed_m_s"},
          {"linspace", {{"from", 0.5}, {"to", 1.5}, {"count", 5}}}}}}}));
  EXPECT_EQ(json(d.factors[0].levels), json({10, 15, 20, 25, 30, 35}));
  EXPECT_TRUE(d.factors[0].levels[0].is_number_integer());  // integer range, integer levels
  // from + k * step (no accumulated drift), `to` included within 1e-9 relative.
  ASSERT_EQ(d.factors[1].levels.size(), 4u);
  EXPECT_EQ(d.factors[1].levels[1].get<double>(), 0.1);
  EXPECT_EQ(d.factors[1].levels[2].get<double>(), 2 * 0.1);
  EXPECT_EQ(d.factors[1].levels[3].get<double>(), 0.3);
  EXPECT_EQ(json(d.factors[2].levels), json({0.5, 0.75, 1.0, 1.25, 1.5}));
  EXPECT_EQ(run_count(d), 6 * 4 * 5);
}

TEST(Zip, FactorsVaryTogetherLevelByLevel) {
  TempDir dir;
  const Design d = load_design(dir.design(
      {{"factors",
        {slope({10, 20, 30}),
         {{"name", "logic"}, {"path", "/driver/logic"}, {"values", {"hysteresis", "report_rule"}}},
         {{"name", "up"}, {"path", "/driver/upshift_rpm"}, {"values", {3000, 3500, 4000}}}}},
       {"zip", json::array({json::array({"slope", "/driver/upshift_rpm"})})}}));
  ASSERT_EQ(run_count(d), 3 * 2);
  ASSERT_EQ(d.groups.size(), 2u);
  EXPECT_EQ(d.groups[0], (std::vector<int>{0, 2}));  // groups in the order of their first factor
  EXPECT_EQ(d.groups[1], (std::vector<int>{1}));
  EXPECT_EQ(json(run_levels(d, 0)), json({10, "hysteresis", 3000}));
  EXPECT_EQ(json(run_levels(d, 1)), json({10, "report_rule", 3000}));
  EXPECT_EQ(json(run_levels(d, 2)), json({20, "hysteresis", 3500}));
  EXPECT_EQ(json(run_levels(d, 5)), json({30, "report_rule", 4000}));
}

// ---------------------------------------------------------------- list

TEST(List, InlineRowsInFactorOrder) {
  TempDir dir;
  const Design d = load_design(dir.design(
      {{"factors", {{{"path", "/bank/parametric/slope_deg"}}, {{"path", "/driver/highest_gear"}}}},
       {"design", {{"type", "list"}, {"rows", {{15, 2}, {25, 4}, {35, 3}}}}}}));
  EXPECT_EQ(d.kind, DesignKind::list);
  ASSERT_EQ(run_count(d), 3);
  EXPECT_EQ(json(run_levels(d, 1)), json({25, 4}));
  EXPECT_EQ(json(run_levels(d, 2)), json({35, 3}));
}

TEST(List, CsvHeaderNamesFactorsInAnyOrder) {
  const Design d = load_design(kData / "list_csv.json");
  ASSERT_EQ(run_count(d), 3);
  // Factors: logic, slope_deg, upshift; the CSV's columns: slope_deg, upshift, logic.
  EXPECT_EQ(json(run_levels(d, 0)), json({"hysteresis", 15, 3000}));
  EXPECT_EQ(json(run_levels(d, 1)), json({"report_rule", 25, 3800}));     // "3800" is a number
  EXPECT_EQ(json(run_levels(d, 2)), json({"hys\"teresis", 30, 4000.5}));  // "" is a quote
  EXPECT_DOUBLE_EQ(io::parse_run(expand_run(d, 1)).driver.upshift_speed_in(1),
                   3800 * 2 * std::numbers::pi / 60);
}

TEST(List, CsvErrorsNameTheFileAndLine) {
  TempDir dir;
  dir.write("rows.csv", "slope,nope\n10,2\n20\n");
  const auto p = problems_of([&] {
    load_design(dir.design({{"factors",
                             {{{"name", "slope"}, {"path", "/bank/parametric/slope_deg"}},
                              {{"name", "gear"}, {"path", "/driver/highest_gear"}}}},
                            {"design", {{"type", "list"}, {"csv", "rows.csv"}}}}));
  });
  ASSERT_FALSE(p.empty());
  EXPECT_TRUE(contains(p[0].file, "rows.csv"));
  EXPECT_TRUE(contains(p[0].rule, "\"nope\" is not a factor")) << p[0].rule;
  EXPECT_TRUE(contains(p.back().rule, "no column for factor 1 (gear)")) << p.back().rule;

  dir.write("rows.csv", "slope,gear\n10,2\n20\n\"30,3\n");
  const auto q = problems_of([&] { load_design(dir.path() / "design.json"); });
  ASSERT_EQ(q.size(), 1u);
  EXPECT_TRUE(contains(q[0].rule, "line 4: unterminated quoted field")) << q[0].rule;
}

// ---------------------------------------------------------------- lhs and sobol designs

/// The stratum in [0, n) of a value in [lower, upper].
long stratum(double v, double lower, double upper, long n) {
  return std::min(n - 1, static_cast<long>(std::floor((v - lower) / (upper - lower) * n)));
}

json lhs_keys(long n, long long seed) {
  return {{"factors",
           {{{"path", "/bank/parametric/slope_deg"}, {"bounds", {10, 35}}},
            {{"path", "/bank/water_level_m"}, {"bounds", {-0.5, 1.0}}},
            {{"path", "/driver/upshift_rpm"}, {"bounds", {2500, 4200}}},
            {{"path", "/driver/highest_gear"}, {"values", {2, 3, 4}}}}},
          {"design", {{"type", "lhs"}, {"n", n}, {"seed", seed}}}};
}

TEST(Lhs, OnePointPerStratumInEveryDimensionAndInBounds) {
  TempDir dir;
  constexpr long n = 60;
  const Design d = load_design(dir.design(lhs_keys(n, 42)));
  ASSERT_EQ(run_count(d), n);
  for (std::size_t j = 0; j < 3; ++j) {
    const Factor& f = d.factors[j];
    ASSERT_TRUE(f.continuous);
    std::vector<int> count(n, 0);
    for (long id = 0; id < n; ++id) {
      const double v = run_levels(d, id)[j].get<double>();
      ASSERT_GE(v, f.lower);
      ASSERT_LT(v, f.upper);
      ++count[stratum(v, f.lower, f.upper, n)];
    }
    EXPECT_TRUE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }))
        << "factor " << j;
  }
  // A factor with values: each level equally often (n / 3 times, strata map onto levels).
  std::vector<int> gears(5, 0);
  for (long id = 0; id < n; ++id) ++gears[run_levels(d, id)[3].get<int>()];
  EXPECT_EQ(gears[2], n / 3);
  EXPECT_EQ(gears[3], n / 3);
  EXPECT_EQ(gears[4], n / 3);
}

TEST(Lhs, SameSeedSamePointsOtherSeedOtherPoints) {
  TempDir dir;
  const Design a = load_design(dir.design(lhs_keys(40, 7), "a.json"));
  const Design b = load_design(dir.design(lhs_keys(40, 7), "b.json"));
  const Design c = load_design(dir.design(lhs_keys(40, 8), "c.json"));
  int differ = 0;
  for (long id = 0; id < 40; ++id) {
    EXPECT_EQ(json(run_levels(a, id)), json(run_levels(b, id)));
    if (json(run_levels(a, id)) != json(run_levels(c, id))) ++differ;
  }
  EXPECT_GE(differ, 39);
  EXPECT_EQ(expanded_hash(a), expanded_hash(b));
  EXPECT_NE(expanded_hash(a), expanded_hash(c));
}

json sobol_keys(long n, long long seed) {
  json keys = lhs_keys(n, seed);
  keys["design"]["type"] = "sobol";
  return keys;
}

TEST(Sobol, ScrambledFirstPowerOfTwoRunsAreStratifiedInEveryDimension) {
  TempDir dir;
  constexpr long n = 64;
  const Design d = load_design(dir.design(sobol_keys(n, 12345)));
  ASSERT_EQ(run_count(d), n);
  for (std::size_t j = 0; j < 3; ++j) {
    const Factor& f = d.factors[j];
    std::vector<int> count(n, 0);
    for (long id = 0; id < n; ++id) {
      const double v = run_levels(d, id)[j].get<double>();
      ASSERT_GE(v, f.lower);
      ASSERT_LT(v, f.upper);
      ++count[stratum(v, f.lower, f.upper, n)];
    }
    EXPECT_TRUE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }))
        << "factor " << j;
  }
  const Design again = load_design(dir.design(sobol_keys(n, 12345), "again.json"));
  const Design other = load_design(dir.design(sobol_keys(n, 54321), "other.json"));
  EXPECT_EQ(json(run_levels(d, 17)), json(run_levels(again, 17)));
  EXPECT_NE(json(run_levels(d, 17)), json(run_levels(other, 17)));
}

TEST(Sobol, UnscrambledSkipsTheOriginPoint) {
  TempDir dir;
  const Design d = load_design(dir.design(sobol_keys(8, 0)));
  // Point 1 of the sequence is (1/2, 1/2, ...): the middle of every range.
  EXPECT_EQ(run_levels(d, 0)[0].get<double>(), 22.5);
  EXPECT_EQ(run_levels(d, 0)[1].get<double>(), 0.25);
  EXPECT_EQ(run_levels(d, 0)[2].get<double>(), 3350.0);
  // Point 2: dimension 0 at 3/4, dimension 1 at 1/4.
  EXPECT_EQ(run_levels(d, 1)[0].get<double>(), 10 + 0.75 * 25);
  EXPECT_EQ(run_levels(d, 1)[1].get<double>(), -0.5 + 0.25 * 1.5);
}

// ---------------------------------------------------------------- the sequences

TEST(Sampling, PermuteIndexIsABijection) {
  for (std::uint64_t n : {1ull, 2ull, 3ull, 5ull, 16ull, 17ull, 100ull, 1000ull, 4097ull}) {
    for (std::uint64_t key : {0ull, 1ull, 0xDEADBEEFull}) {
      std::vector<int> hit(n, 0);
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::uint64_t p = permute_index(i, n, key);
        ASSERT_LT(p, n);
        ++hit[p];
      }
      EXPECT_TRUE(std::all_of(hit.begin(), hit.end(), [](int h) { return h == 1; })) << n;
    }
  }
  // Not the identity, and the key matters.
  int moved = 0;
  int differ = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    moved += permute_index(i, 1000, 5) != i;
    differ += permute_index(i, 1000, 5) != permute_index(i, 1000, 6);
  }
  EXPECT_GT(moved, 980);
  EXPECT_GT(differ, 980);
}

TEST(Sampling, LhsCoordinateOnePerStratum) {
  for (std::uint64_t n : {1ull, 7ull, 64ull, 1000ull}) {
    for (int dim = 0; dim < 4; ++dim) {
      std::vector<int> count(n, 0);
      for (std::uint64_t i = 0; i < n; ++i) {
        const double x = lhs_coordinate(99, dim, i, n);
        ASSERT_GE(x, 0.0);
        ASSERT_LT(x, 1.0);
        ++count[static_cast<std::size_t>(x * static_cast<double>(n))];
      }
      EXPECT_TRUE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
    }
  }
}

TEST(Sampling, SobolFirstPointsOfTheFirstTwoDimensions) {
  // Gray-code order: 0, 1/2, 3/4, 1/4, 3/8, 7/8, 5/8, 1/8 in dimension 0 and
  // 0, 1/2, 1/4, 3/4, 3/8, 7/8, 1/8, 5/8 in dimension 1 (x^2 + x + 1... s = 1, m_1 = 1).
  const double d0[] = {0, 0.5, 0.75, 0.25, 0.375, 0.875, 0.625, 0.125};
  const double d1[] = {0, 0.5, 0.25, 0.75, 0.375, 0.875, 0.125, 0.625};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(sobol_coordinate(0, 0, i), d0[i]) << i;
    EXPECT_EQ(sobol_coordinate(0, 1, i), d1[i]) << i;
  }
}

/// Degree of a GF(2) polynomial given as bits.
int degree_of(std::uint64_t p) { return 63 - std::countl_zero(p); }

/// a * b mod p over GF(2).
std::uint64_t mulmod(std::uint64_t a, std::uint64_t b, std::uint64_t p) {
  const int d = degree_of(p);
  std::uint64_t r = 0;
  while (b != 0) {
    if (b & 1) r ^= a;
    b >>= 1;
    a <<= 1;
    if ((a >> d) & 1) a ^= p;
  }
  return r;
}

TEST(Sampling, SobolTableEntriesAreValid) {
  // Joe & Kuo's table: a primitive polynomial per dimension (x has order 2^s - 1 modulo it),
  // distinct polynomials, and initial m_k odd and < 2^k. Any such entries give a Sobol'
  // sequence with the net property tested below.
  std::set<std::uint64_t> seen;
  for (int d = 1; d < kSobolDimensions; ++d) {
    const SobolPolynomial poly = sobol_polynomial(d);
    const int s = poly.degree;
    ASSERT_GE(s, 1);
    const std::uint64_t p = (std::uint64_t{1} << s) | (std::uint64_t{poly.coefficients} << 1) | 1;
    EXPECT_TRUE(seen.insert(p).second) << "dimension " << d;
    const std::uint64_t order = (std::uint64_t{1} << s) - 1;
    std::uint64_t x = 1;
    for (std::uint64_t k = 1; k <= order; ++k) {
      x = mulmod(x, 2, p);
      if (k < order) {
        EXPECT_NE(x, 1u) << "dimension " << d << ": not primitive";
      }
    }
    EXPECT_EQ(x, 1u) << "dimension " << d;
    for (int k = 1; k <= s; ++k) {
      const std::uint32_t m = sobol_initial_m(d)[k - 1];
      EXPECT_EQ(m % 2, 1u) << "dimension " << d << " m_" << k;
      EXPECT_LT(m, 1u << k) << "dimension " << d << " m_" << k;
    }
  }
  // Degrees are non-decreasing, as in the table.
  for (int d = 2; d < kSobolDimensions; ++d) {
    EXPECT_LE(sobol_polynomial(d - 1).degree, sobol_polynomial(d).degree);
  }
}

TEST(Sampling, SobolEveryDimensionStratifiedForPowersOfTwo) {
  for (std::uint64_t seed : {0ull, 2024ull}) {
    for (int d = 0; d < kSobolDimensions; ++d) {
      for (int k = 0; k <= 12; ++k) {
        const std::uint64_t n = std::uint64_t{1} << k;
        std::vector<int> count(n, 0);
        for (std::uint64_t i = 0; i < n; ++i) {
          ++count[static_cast<std::size_t>(sobol_coordinate(seed, d, i) * static_cast<double>(n))];
        }
        ASSERT_TRUE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }))
            << "dimension " << d << ", 2^" << k << " points, seed " << seed;
      }
    }
  }
}

/// The t of the 2-D projection (d1, d2) of the first 2^m points: the smallest t such that every
/// elementary interval [a 2^-i, (a+1) 2^-i) x [b 2^-j, (b+1) 2^-j) with i + j = m - t holds
/// exactly 2^t points.
int projection_t(int d1, int d2, int m, std::uint64_t seed) {
  const std::uint64_t n = std::uint64_t{1} << m;
  for (int t = 0; t <= m; ++t) {
    bool ok = true;
    for (int i = 0; i <= m - t && ok; ++i) {
      const int j = m - t - i;
      std::vector<int> count(std::size_t{1} << (m - t), 0);
      for (std::uint64_t p = 0; p < n; ++p) {
        const std::uint32_t x = sobol_bits(p, d1) ^ sobol_shift(seed, d1);
        const std::uint32_t y = sobol_bits(p, d2) ^ sobol_shift(seed, d2);
        const std::uint64_t cell =
            (std::uint64_t{i ? x >> (32 - i) : 0u} << j) | (j ? y >> (32 - j) : 0u);
        ++count[cell];
      }
      ok = std::all_of(count.begin(), count.end(), [&](int c) { return c == (1 << t); });
    }
    if (ok) return t;
  }
  return m;
}

TEST(Sampling, SobolTwoDimensionalProjections) {
  constexpr int m = 8;
  // Dimensions 0 and 1 form a (0, m, 2)-net: every elementary interval of area 2^-m holds one
  // point, whatever its shape; a digital shift keeps that.
  EXPECT_EQ(projection_t(0, 1, m, 0), 0);
  EXPECT_EQ(projection_t(0, 1, m, 77), 0);
  // Every pair: t <= (s1 - 1) + (s2 - 1) + (a pair with dimension 0 counts s = 1), the bound of
  // the Sobol' construction for any valid direction numbers.
  for (int a = 0; a < kSobolDimensions; ++a) {
    for (int b = a + 1; b < kSobolDimensions; ++b) {
      const int sa = std::max(1, sobol_polynomial(a).degree);
      const int sb = std::max(1, sobol_polynomial(b).degree);
      EXPECT_LE(projection_t(a, b, m, 0), (sa - 1) + (sb - 1)) << a << ", " << b;
    }
  }
}

// ---------------------------------------------------------------- errors

TEST(DesignErrors, NonexistentPathNamesTheFactorAndSuggests) {
  TempDir dir;
  const auto p = design_problems(
      dir, {{"factors", {slope({10}), {{"path", "/bank/parametrc/slope_deg"}, {"values", {20}}}}}});
  const io::InputProblem* q = at(p, "/factors/1/path");
  ASSERT_NE(q, nullptr);
  EXPECT_TRUE(contains(q->file, "design.json"));
  EXPECT_EQ(q->value, "\"/bank/parametrc/slope_deg\"");
  EXPECT_TRUE(contains(q->rule, "factor 1 (/bank/parametrc/slope_deg)")) << q->rule;
  EXPECT_TRUE(contains(q->rule, "/bank/parametrc does not exist")) << q->rule;
  EXPECT_TRUE(contains(q->rule, "did you mean \"parametric\"")) << q->rule;
}

TEST(DesignErrors, MissingLastKeyMustBeAnOptionalKey) {
  TempDir dir;
  // /simulation/max_step_s is not in run.json but is an optional key: fine.
  const Design d = load_design(
      dir.design({{"factors", {{{"path", "simulation.max_step_s"}, {"values", {0.005, 0.01}}}}}}));
  EXPECT_EQ(io::parse_run(expand_run(d, 0)).numerics.max_step, 0.005);
  // A misspelt last key is not.
  const auto p = design_problems(
      dir, {{"factors", {{{"path", "/bank/parametric/slope_dg"}, {"values", {20}}}}}});
  const io::InputProblem* q = at(p, "/factors/0/path");
  ASSERT_NE(q, nullptr);
  EXPECT_TRUE(contains(q->rule, "factor 0 (/bank/parametric/slope_dg)")) << q->rule;
  EXPECT_TRUE(contains(q->rule, "did you mean \"slope_deg\"")) << q->rule;
}

TEST(DesignErrors, ZipOfUnequalLengths) {
  TempDir dir;
  const auto p = design_problems(
      dir, {{"factors",
             {slope({10, 20, 30}),
              {{"name", "up"}, {"path", "/driver/upshift_rpm"}, {"values", {3000, 4000}}}}},
            {"zip", json::array({json::array({"slope", "up"})})}});
  const io::InputProblem* q = at(p, "/zip/0");
  ASSERT_NE(q, nullptr);
  EXPECT_TRUE(contains(q->rule, "equal level counts: factor 0 (slope) has 3, factor 1 (up) has 2"))
      << q->rule;
}

TEST(DesignErrors, RangeStepMustBePositive) {
  TempDir dir;
  for (double step : {0.0, -5.0}) {
    const auto p =
        design_problems(dir, {{"factors",
                               {{{"path", "/bank/parametric/slope_deg"},
                                 {"range", {{"from", 10}, {"to", 35}, {"step", step}}}}}}});
    const io::InputProblem* q = at(p, "/factors/0/range/step");
    ASSERT_NE(q, nullptr);
    EXPECT_TRUE(contains(q->rule, "factor 0 (/bank/parametric/slope_deg): must be > 0")) << q->rule;
  }
}

TEST(DesignErrors, UnknownKeysWithSuggestionsAllAtOnce) {
  TempDir dir;
  const fs::path file = dir.write(
      "design.json", json({{"name", "test"},
                           {"base", (kRepo / "studies/run.json").string()},
                           {"factor", json::array()},
                           {"factors", {{{"path", "/bank/parametric/slope_deg"}, {"value", {10}}}}},
                           {"design", {{"type", "sobl"}}}})
                         .dump());
  const auto p = problems_of([&] { load_design(file); });
  const io::InputProblem* top = at(p, "/factor");
  ASSERT_NE(top, nullptr);
  EXPECT_TRUE(contains(top->rule, "unknown key; did you mean \"factors\"?")) << top->rule;
  const io::InputProblem* type = at(p, "/design/type");
  ASSERT_NE(type, nullptr);
  EXPECT_TRUE(contains(type->rule, "did you mean \"sobol\"")) << type->rule;
  const io::InputProblem* value = at(p, "/factors/0/value");
  ASSERT_NE(value, nullptr);
  EXPECT_TRUE(contains(value->rule, "did you mean \"values\"")) << value->rule;
}

TEST(DesignErrors, LhsFactorWithoutBounds) {
  TempDir dir;
  const auto p =
      design_problems(dir, {{"factors",
                             {{{"path", "/bank/parametric/slope_deg"}, {"bounds", {10, 35}}},
                              {{"path", "/driver/upshift_rpm"}}}},
                            {"design", {{"type", "lhs"}, {"n", 10}}}});
  const io::InputProblem* q = at(p, "/factors/1");
  ASSERT_NE(q, nullptr);
  EXPECT_TRUE(contains(q->rule, "factor 1 (/driver/upshift_rpm)")) << q->rule;
  EXPECT_TRUE(contains(q->rule, "\"bounds\"")) << q->rule;
  // bounds in a full factorial, reversed bounds.
  const auto r = design_problems(
      dir, {{"factors", {{{"path", "/bank/parametric/slope_deg"}, {"bounds", {10, 35}}}}}});
  EXPECT_NE(at(r, "/factors/0/bounds"), nullptr);
  const auto s = design_problems(
      dir, {{"factors", {{{"path", "/bank/parametric/slope_deg"}, {"bounds", {35, 10}}}}},
            {"design", {{"type", "sobol"}, {"n", 10}}}});
  const io::InputProblem* b = at(s, "/factors/0/bounds");
  ASSERT_NE(b, nullptr);
  EXPECT_TRUE(contains(b->rule, "lower must be < upper")) << b->rule;
}

TEST(DesignErrors, ListRowsAndRefs) {
  TempDir dir;
  const auto p = design_problems(
      dir, {{"factors",
             {{{"path", "/bank/parametric/slope_deg"}, {"values", {1}}},
              {{"path", "/driver/highest_gear"}}}},
            {"design", {{"type", "list"}, {"rows", {{15, 2}, {25}}}}},
            {"maps", json::array({json::array({"/bank/parametric/slope_deg", "gear"})})}});
  EXPECT_NE(at(p, "/factors/0/values"), nullptr);  // a list takes values from its rows
  EXPECT_NE(at(p, "/design/rows/1"), nullptr);     // 1 value for 2 factors
  const io::InputProblem* m = at(p, "/maps/0/1");
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(contains(m->rule, "is not a factor's name or path")) << m->rule;
}

TEST(DesignErrors, BadBaseAndMissingLevelFile) {
  TempDir dir;
  const auto p = problems_of([&] {
    load_design(dir.write("d.json", R"({"name": "x", "base": "nowhere.json",
      "factors": [{"path": "/driver/upshift_rpm", "values": [3000]}]})"));
  });
  ASSERT_FALSE(p.empty());
  // The problem is the design's: its file and /base, naming the missing file.
  EXPECT_TRUE(contains(p[0].file, "d.json")) << p[0].file;
  EXPECT_EQ(p[0].json_path, "/base");
  EXPECT_TRUE(contains(p[0].rule, "file not found")) << p[0].rule;
  EXPECT_TRUE(contains(p[0].rule, "nowhere.json")) << p[0].rule;

  const auto q = design_problems(
      dir,
      {{"factors", {{{"path", "/bank/soil_zones/0/soil"}, {"values", {"no_such_soil.json"}}}}}});
  const io::InputProblem* r = at(q, "/factors/0/values/0");
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(contains(r->rule, "file not found")) << r->rule;
  EXPECT_TRUE(contains(r->rule, "no_such_soil.json")) << r->rule;
}

// ---------------------------------------------------------------- expansion

TEST(Expand, SetsTheFactorValuesAndTheName) {
  TempDir dir;
  const Design d = load_design(dir.design(
      {{"name", "slopes"},
       {"factors", {slope({12, 31}), {{"path", "/driver/highest_gear"}, {"values", {2, 3}}}}}}));
  const io::ResolvedRun run = expand_run(d, 2);  // slope 31, gear 2
  EXPECT_EQ(run.doc["name"], "slopes/2");
  const RunInputs in = io::parse_run(run);
  EXPECT_EQ(in.name, "slopes/2");
  EXPECT_NEAR(in.bank.shape.slope, 31 * kDeg, 1e-15);
  EXPECT_EQ(in.driver.highest_gear, 2);
  // The base is untouched.
  EXPECT_EQ(d.base.doc["bank"]["parametric"]["slope_deg"], 20);
}

TEST(Expand, SoilLevelGivenAsAFileIsInlined) {
  const Design d = load_design(kData / "soil_levels.json");
  ASSERT_EQ(run_count(d), 2);
  const json& level = d.factors[0].levels[0];
  ASSERT_TRUE(level.is_object());
  EXPECT_EQ(level["name"], "Soft test soil");
  EXPECT_EQ(d.factors[0].levels[1]["name"], "LETE sand");
  const RunInputs in = io::parse_run(expand_run(d, 0));
  ASSERT_EQ(in.bank.zones.size(), 1u);
  EXPECT_EQ(in.bank.zones[0].soil.cohesion, 520);
  EXPECT_EQ(io::parse_run(expand_run(d, 1)).bank.zones[0].soil.name, "LETE sand");
}

TEST(Expand, WholeBankLevelWithItsOwnReferences) {
  const Design d = load_design(kData / "bank_levels.json");
  const json& bank = d.factors[0].levels[1];
  ASSERT_TRUE(bank["soil_zones"][0]["soil"].is_object());  // named relative to the bank file
  EXPECT_NEAR(io::parse_run(expand_run(d, 1)).bank.shape.slope, 35 * kDeg, 1e-15);
}

TEST(Expand, ApplyValueResolvesRelativeToBaseDirAndRecordsOrigins) {
  io::ResolvedRun run = io::resolve_run_file(kRepo / "studies/run.json");
  io::apply_value(run, "/bank/soil_zones/0/soil", "soft_soil.json", kData);
  EXPECT_EQ(run.doc["bank"]["soil_zones"][0]["soil"]["cohesion_Pa"], 520);
  bool found = false;
  for (const auto& [prefix, file] : run.origins) {
    if (prefix == "/bank/soil_zones/0/soil")
      found = contains(file, "tests/study/data/soft_soil.json");
  }
  EXPECT_TRUE(found);
  // A failure leaves the run unchanged.
  const json before = run.doc;
  EXPECT_THROW(io::apply_value(run, "/bank/soil_zones/0/soil", "missing.json", kData),
               io::InputError);
  EXPECT_EQ(run.doc, before);
  EXPECT_THROW(io::apply_value(run, "/nothing/here", 1, kData), io::InputError);
  EXPECT_EQ(run.doc, before);
}

// ---------------------------------------------------------------- bundled studies, hashes

void expect_every_run_parses(const fs::path& file, long expected_runs) {
  const Design d = load_design(file);
  ASSERT_EQ(run_count(d), expected_runs);
  for (long id = 0; id < run_count(d); ++id) {
    try {
      (void)io::parse_run(expand_run(d, id));
    } catch (const io::InputError& e) {
      ADD_FAILURE() << file << " run " << id << ": " << e.what();
    }
  }
}

TEST(BundledStudies, EveryRunOfTheGridParses) {
  expect_every_run_parses(kRepo / "studies/grid.json", 288);
  const Design d = load_design(kRepo / "studies/grid.json");
  EXPECT_EQ(d.name, "m151_grid");
  ASSERT_EQ(d.maps.size(), 2u);
  EXPECT_EQ(d.maps[0], (std::pair<int, int>{0, 1}));
  EXPECT_EQ(d.maps[1], (std::pair<int, int>{0, 3}));
  EXPECT_TRUE(d.factors[1].levels[3].is_object());  // soil files inlined
}

TEST(BundledStudies, EveryRunOfTheLhsParses) {
  expect_every_run_parses(kRepo / "studies/lhs.json", 40);
}

TEST(Hashes, ExpandedHashStableAndSensitive) {
  TempDir dir;
  const json keys = {
      {"factors", {slope({10, 20}), {{"path", "/driver/upshift_rpm"}, {"values", {3000, 3500}}}}}};
  const std::string h1 = expanded_hash(load_design(dir.design(keys, "a.json")));
  const std::string h2 = expanded_hash(load_design(dir.design(keys, "a.json")));
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(h1.size(), 16u);
  json changed = keys;
  changed["factors"][1]["values"][1] = 3600;
  EXPECT_NE(expanded_hash(load_design(dir.design(changed, "b.json"))), h1);
  json reordered = keys;
  reordered["factors"][0]["values"] = {20, 10};
  EXPECT_NE(expanded_hash(load_design(dir.design(reordered, "c.json"))), h1);
  // The design hash is of the file's bytes.
  const Design d = load_design(dir.path() / "a.json");
  std::ifstream in(dir.path() / "a.json", std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(d.design_hash, fnv1a_hex(bytes));
}

TEST(Hashes, Fnv1aKnownValues) {
  EXPECT_EQ(fnv1a_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a_hex("foobar"), "85944171f73967e8");
}

}  // namespace
}  // namespace egress::study

namespace egress::study {
namespace {

// What was studied, as the manifest records it for the report's design table: the bundled
// probability study's kind, runs, sampling, vehicle and driver names, each level factor's levels
// and each uncertain factor's distribution as the design file gives them.
TEST(DesignSummary, RecordsKindRunsSamplingAndEveryFactor) {
  const Design d = load_design(fs::path(EGRESS_SOURCE_DIR) / "studies/probability.json");
  const nlohmann::ordered_json s = design_summary(d);
  EXPECT_EQ(s["kind"], "uncertain");
  EXPECT_EQ(s["runs"], run_count(d));
  EXPECT_EQ(s["seed"], d.seed);
  EXPECT_EQ(s["sampling"], "sobol");
  EXPECT_EQ(s["scramblings"], 8);
  EXPECT_EQ(s["samples_per_combination"], 256);
  EXPECT_EQ(s["vehicle"], d.base.doc["vehicle"]["name"]);
  EXPECT_EQ(s["driver"], d.base.doc["driver"]["name"]);
  ASSERT_EQ(s["factors"].size(), d.factors.size());
  EXPECT_EQ(s["factors"][0]["name"], "slope_deg");
  EXPECT_EQ(s["factors"][0]["levels"], nlohmann::ordered_json::parse("[20, 25, 30]"));
  const nlohmann::ordered_json& phi = s["factors"][6];
  EXPECT_EQ(phi["name"], "friction_angle_deg");
  EXPECT_EQ(phi["distribution"]["type"], "normal");
  EXPECT_EQ(phi["distribution"]["mean"], 35.0);
  EXPECT_EQ(phi["distribution"]["sd"], 2.0);
  EXPECT_EQ(phi["distribution"]["truncate"], nlohmann::ordered_json::parse("[28.0, 42.0]"));
  // A limit search records its limit factor's range and tolerance.
  const Design lim = load_design(fs::path(EGRESS_SOURCE_DIR) / "studies/limit_slope.json");
  const nlohmann::ordered_json l = design_summary(lim)["factors"].back();
  EXPECT_EQ(l["limit"]["from"], lim.limit.from);
  EXPECT_EQ(l["limit"]["tolerance"], lim.limit.tolerance);
}

}  // namespace
}  // namespace egress::study
