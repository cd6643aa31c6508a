// The name tables of the optimiser's enums (names.hpp, and the NLopt methods of
// egress/opt/problem.hpp). A table lists every enumerator in declaration order, checked at
// compile time, so that a name is found by index and no enumerator can lack one.
#include "names.hpp"

#include <array>
#include <cstddef>
#include <stdexcept>

namespace egress::opt {

namespace {

using detail::EvalStatus;
using detail::Phase;
using detail::Sample;
using detail::SearchEnd;

template <class E>
struct Named {
  E value;
  const char* name;
};

/// One enum's names, and the enum in words for an error about other text.
template <class E, std::size_t N>
struct Table {
  const char* what;
  std::array<Named<E>, N> names;
  /// Whether the names are those of the enumerators 0, 1, ..., N - 1, in order.
  constexpr bool complete(E last) const {
    for (std::size_t i = 0; i < N; ++i)
      if (static_cast<std::size_t>(names[i].value) != i) return false;
    return static_cast<std::size_t>(last) + 1 == N;
  }
};

constexpr Table<GlobalMethod, 6> kGlobalMethods{"NLopt global method",
                                                {{{GlobalMethod::direct_l, "GN_DIRECT_L"},
                                                  {GlobalMethod::direct, "GN_DIRECT"},
                                                  {GlobalMethod::direct_l_rand, "GN_DIRECT_L_RAND"},
                                                  {GlobalMethod::crs2_lm, "GN_CRS2_LM"},
                                                  {GlobalMethod::esch, "GN_ESCH"},
                                                  {GlobalMethod::isres, "GN_ISRES"}}}};
constexpr Table<LocalMethod, 5> kLocalMethods{"NLopt local method",
                                              {{{LocalMethod::sbplx, "LN_SBPLX"},
                                                {LocalMethod::neldermead, "LN_NELDERMEAD"},
                                                {LocalMethod::bobyqa, "LN_BOBYQA"},
                                                {LocalMethod::cobyla, "LN_COBYLA"},
                                                {LocalMethod::none, "none"}}}};
constexpr Table<Phase, 7> kPhases{"evaluation phase",
                                  {{{Phase::baseline, "baseline"},
                                    {Phase::single, "single"},
                                    {Phase::global, "global"},
                                    {Phase::local, "local"},
                                    {Phase::scan, "scan"},
                                    {Phase::validation, "validation"},
                                    {Phase::probe, "probe"}}}};
constexpr Table<EvalStatus, 4> kStatuses{"evaluation status",
                                         {{{EvalStatus::simulated, "simulated"},
                                           {EvalStatus::cached, "cached"},
                                           {EvalStatus::infeasible, "infeasible"},
                                           {EvalStatus::interrupted, "interrupted"}}}};
constexpr Table<Sample, 2> kSamples{
    "scenario sample", {{{Sample::training, "training"}, {Sample::validation, "validation"}}}};
// NLopt's own names (nlopt_result_to_string) for its results: a test checks they agree.
constexpr Table<SearchEnd, 14> kSearchEnds{"search phase result",
                                           {{{SearchEnd::none, "none"},
                                             {SearchEnd::single, "single"},
                                             {SearchEnd::scan, "scan"},
                                             {SearchEnd::success, "SUCCESS"},
                                             {SearchEnd::stopval_reached, "STOPVAL_REACHED"},
                                             {SearchEnd::ftol_reached, "FTOL_REACHED"},
                                             {SearchEnd::xtol_reached, "XTOL_REACHED"},
                                             {SearchEnd::maxeval_reached, "MAXEVAL_REACHED"},
                                             {SearchEnd::maxtime_reached, "MAXTIME_REACHED"},
                                             {SearchEnd::failure, "FAILURE"},
                                             {SearchEnd::invalid_args, "INVALID_ARGS"},
                                             {SearchEnd::out_of_memory, "OUT_OF_MEMORY"},
                                             {SearchEnd::roundoff_limited, "ROUNDOFF_LIMITED"},
                                             {SearchEnd::forced_stop, "FORCED_STOP"}}}};

static_assert(kGlobalMethods.complete(GlobalMethod::isres));
static_assert(kLocalMethods.complete(LocalMethod::none));
static_assert(kPhases.complete(Phase::probe));
static_assert(kStatuses.complete(EvalStatus::interrupted));
static_assert(kSamples.complete(Sample::validation));
static_assert(kSearchEnds.complete(SearchEnd::forced_stop));

// Each enum's table, chosen by overloading on the enum.
constexpr const auto& table_of(GlobalMethod) { return kGlobalMethods; }
constexpr const auto& table_of(LocalMethod) { return kLocalMethods; }
constexpr const auto& table_of(Phase) { return kPhases; }
constexpr const auto& table_of(EvalStatus) { return kStatuses; }
constexpr const auto& table_of(Sample) { return kSamples; }
constexpr const auto& table_of(SearchEnd) { return kSearchEnds; }

template <class E>
const char* name_of(E value) {
  return table_of(value).names[static_cast<std::size_t>(value)].name;
}

}  // namespace

const char* to_string(GlobalMethod v) { return name_of(v); }
const char* to_string(LocalMethod v) { return name_of(v); }

namespace detail {

const char* to_string(Phase v) { return name_of(v); }
const char* to_string(EvalStatus v) { return name_of(v); }
const char* to_string(Sample v) { return name_of(v); }
const char* to_string(SearchEnd v) { return name_of(v); }

std::string PhaseResult::text() const {
  return message.empty() ? to_string(end) : std::string(to_string(end)) + ": " + message;
}

template <class E>
E from_string(std::string_view text) {
  const auto& table = table_of(E{});
  for (const auto& n : table.names)
    if (text == n.name) return n.value;
  std::string expected;
  for (const auto& n : table.names)
    expected += (expected.empty() ? "" : ", ") + std::string(n.name);
  throw std::invalid_argument("unknown " + std::string(table.what) + " \"" + std::string(text) +
                              "\" (expected one of: " + expected + ")");
}

template <class E>
std::vector<std::string> names_of() {
  std::vector<std::string> names;
  for (const auto& n : table_of(E{}).names) names.emplace_back(n.name);
  return names;
}

// The enums with a table (names.hpp declares the templates for these only).
template GlobalMethod from_string<GlobalMethod>(std::string_view);
template LocalMethod from_string<LocalMethod>(std::string_view);
template Phase from_string<Phase>(std::string_view);
template EvalStatus from_string<EvalStatus>(std::string_view);
template Sample from_string<Sample>(std::string_view);
template SearchEnd from_string<SearchEnd>(std::string_view);
template std::vector<std::string> names_of<GlobalMethod>();
template std::vector<std::string> names_of<LocalMethod>();
template std::vector<std::string> names_of<Phase>();
template std::vector<std::string> names_of<EvalStatus>();
template std::vector<std::string> names_of<Sample>();
template std::vector<std::string> names_of<SearchEnd>();

}  // namespace detail

}  // namespace egress::opt
