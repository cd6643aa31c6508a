// The bundled scenario sample (studies/scenario_sample.json: every bundled soil, slopes, water
// levels from below the toe to over the bank top, bed depths, entry speeds, gears) as a
// robustness check of the engine: every run starts and ends in one of the vehicle's outcomes,
// none in numerical_failure (3 of its 1150 runs did before the settle took a start inside a
// jump of the soil force: test Engine.StartsAtAJumpOfTheSoilForce).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/design.hpp"

namespace egress::study {
namespace {

namespace fs = std::filesystem;
const fs::path kRepo = fs::path(EGRESS_SOURCE_DIR);

TEST(ScenarioSample, EveryRunEndsInAnOutcomeOfTheVehicle) {
  const Design d = load_design(kRepo / "studies/scenario_sample.json");
  ASSERT_EQ(run_count(d), 1150);
  SimulateOptions options;
  options.record_history = false;
  options.record_bank = false;
  std::map<std::string, int> outcomes;
  std::set<std::string> soils;
  for (long id = 0; id < run_count(d); ++id) {
    const RunInputs in = io::parse_run(expand_run(d, id));
    soils.insert(in.bank.zones.at(0).soil.name);
    const RunResult r = simulate(in, options);
    ++outcomes[to_string(r.outcome)];
    EXPECT_NE(r.outcome, Outcome::numerical_failure) << "run " << id << ": " << r.reason;
  }
  // Every bundled soil is in the sample, and the sample meets every common outcome.
  int soil_files = 0;
  for (const auto& e : fs::directory_iterator(kRepo / "studies/soils"))
    soil_files += e.is_regular_file();
  EXPECT_EQ(static_cast<int>(soils.size()), soil_files);
  for (const char* o : {"egressed", "stuck", "slid_back", "high_centred"})
    EXPECT_GT(outcomes[o], 0) << o;
}

}  // namespace
}  // namespace egress::study
