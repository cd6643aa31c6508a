// The optimiser's name tables (src/opt/names.hpp): every name reads back as its enumerator,
// other text is refused naming the valid names, and the NLopt names are NLopt's own.
#include <gtest/gtest.h>
#include <nlopt.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "opt/names.hpp"

namespace {

using namespace egress::opt;
using namespace egress::opt::detail;

template <class E>
void expect_round_trip(std::size_t count) {
  const std::vector<std::string> names = names_of<E>();
  ASSERT_EQ(names.size(), count);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const E value = from_string<E>(names[i]);
    EXPECT_EQ(static_cast<std::size_t>(value), i);
    EXPECT_EQ(std::string(to_string(value)), names[i]);
  }
}

TEST(OptNames, EveryNameReadsBackAsItsEnumerator) {
  expect_round_trip<GlobalMethod>(6);
  expect_round_trip<LocalMethod>(5);
  expect_round_trip<Phase>(7);
  expect_round_trip<EvalStatus>(4);
  expect_round_trip<Sample>(2);
  expect_round_trip<SearchEnd>(14);
}

TEST(OptNames, FileNamesAreTheDocumentedOnes) {
  EXPECT_STREQ(to_string(EvalStatus::simulated), "simulated");
  EXPECT_STREQ(to_string(Sample::validation), "validation");
  EXPECT_STREQ(to_string(Phase::probe), "probe");
  EXPECT_STREQ(to_string(GlobalMethod::crs2_lm), "GN_CRS2_LM");
  EXPECT_STREQ(to_string(LocalMethod::none), "none");
  EXPECT_EQ((PhaseResult{SearchEnd::maxeval_reached, {}}).text(), "MAXEVAL_REACHED");
  EXPECT_EQ((PhaseResult{SearchEnd::failure, "bounds"}).text(), "FAILURE: bounds");
}

TEST(OptNames, UnknownTextIsRefusedWithTheValidNames) {
  try {
    (void)from_string<EvalStatus>("Simulated");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown evaluation status \"Simulated\" (expected one of: simulated, cached, "
              "infeasible, interrupted)");
  }
  EXPECT_THROW((void)from_string<GlobalMethod>("GN_CRS2"), std::invalid_argument);
  EXPECT_THROW((void)from_string<Sample>(""), std::invalid_argument);
  EXPECT_THROW((void)from_string<SearchEnd>("forced_stop"), std::invalid_argument);
}

TEST(OptNames, NloptNamesAreNloptsOwn) {
  for (int r : {-5, -4, -3, -2, -1, 1, 2, 3, 4, 5, 6}) {
    const char* name = nlopt_result_to_string(static_cast<nlopt_result>(r));
    ASSERT_NE(name, nullptr) << r;
    EXPECT_STREQ(to_string(from_string<SearchEnd>(name)), name);
  }
  for (const std::string& name : names_of<GlobalMethod>())
    EXPECT_GE(static_cast<int>(nlopt_algorithm_from_string(name.c_str())), 0) << name;
  for (const std::string& name : names_of<LocalMethod>()) {
    if (name == "none") continue;  // no local polish: not an NLopt method
    EXPECT_GE(static_cast<int>(nlopt_algorithm_from_string(name.c_str())), 0) << name;
  }
}

}  // namespace
