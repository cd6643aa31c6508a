// Labels: the one table of human names and units for the input paths a design can vary.
#include <algorithm>
#include <cstdlib>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

namespace {

struct KnownLabel {
  const char* key;    ///< last key of the input path (or the column name)
  const char* label;  ///< with its unit, or "(category)"
};

const KnownLabel kLabels[] = {
    {"slope_deg", "bank slope [deg]"},
    {"water_level_m", "water level [m]"},
    {"bed_depth_m", "stream-bed depth [m]"},
    {"bank_height_m", "bank height above elevation 0 [m]"},
    {"top_length_m", "bank top length [m]"},
    {"approach_length_m", "approach length [m]"},
    {"crest_radius_m", "crest radius [m]"},
    {"soil", "soil (category)"},
    {"vehicle", "vehicle (category)"},
    {"bank", "bank (category)"},
    {"driver", "driver (category)"},
    {"logic", "shift logic (category)"},
    {"highest_gear", "highest gear [-]"},
    {"lowest_gear", "lowest gear [-]"},
    {"start_gear", "start gear [-]"},
    {"upshift_rpm", "upshift engine speed [rpm]"},
    {"downshift_rpm", "downshift engine speed [rpm]"},
    {"min_time_in_gear_s", "minimum time in gear [s]"},
    {"x_m", "start position x [m]"},
    {"speed_m_s", "start speed [m/s]"},
    {"mass_kg", "body mass [kg]"},
    {"n", "sinkage exponent n [-]"},
    {"kc_N_per_m_n1", "kc [N/m^(n+1)]"},
    {"kphi_N_per_m_n2", "kphi [N/m^(n+2)]"},
    {"cohesion_Pa", "cohesion [Pa]"},
    {"friction_angle_deg", "friction angle [deg]"},
    {"shear_modulus_K_m", "shear deformation modulus K [m]"},
    {"spring_rate_N_per_m", "spring rate [N/m]"},
    {"final_drive_ratio", "final drive ratio [-]"},
    {"egress_time_s", "egress time [s]"},
    {"time_limit_s", "time limit [s]"},
};

const std::pair<const char*, const char*> kUnitSuffixes[] = {
    {"_N_per_m", "N/m"},  {"_N_s_per_m", "N s/m"},
    {"_kg_m2", "kg m^2"}, {"_m_s2", "m/s^2"},
    {"_m_s", "m/s"},      {"_deg_s", "deg/s"},
    {"_N_m", "N m"},      {"_kg_m3", "kg/m^3"},
    {"_deg", "deg"},      {"_rpm", "rpm"},
    {"_kg", "kg"},        {"_Pa", "Pa"},
    {"_N", "N"},          {"_m", "m"},
    {"_s", "s"},
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::string human_label(const std::string& column) {
  // A design's own label: a factor named with its unit ("name": "Bank slope [deg]") is kept.
  const std::size_t open = column.find(" [");
  if ((open != std::string::npos && column.back() == ']') ||
      column.find("(category)") != std::string::npos) {
    return column;
  }
  std::string key = column;
  const std::size_t slash = key.find_last_of("/.");
  if (slash != std::string::npos) key = key.substr(slash + 1);
  for (const KnownLabel& k : kLabels) {
    if (key == k.key) return k.label;
  }
  for (const auto& [suffix, unit] : kUnitSuffixes) {
    if (ends_with(key, suffix) && key.size() > std::string(suffix).size()) {
      std::string words = key.substr(0, key.size() - std::string(suffix).size());
      std::replace(words.begin(), words.end(), '_', ' ');
      return words + " [" + unit + "]";
    }
  }
  std::replace(key.begin(), key.end(), '_', ' ');
  return key + " [-]";
}

namespace {

// label [unit] -> label + `words` [unit] (the words before the unit).
std::string with_words(const std::string& label, const std::string& words) {
  const std::size_t open = label.rfind(" [");
  return open == std::string::npos ? label + words
                                   : label.substr(0, open) + words + label.substr(open);
}

}  // namespace

std::string column_heading(const std::string& column) {
  static const std::pair<const char*, const char*> kColumns[] = {
      {"factor", "factor"},
      {"S1", "first-order index S1 [-]"},
      {"S1_lo", "S1, interval low [-]"},
      {"S1_hi", "S1, interval high [-]"},
      {"ST", "total-effect index ST [-]"},
      {"ST_lo", "ST, interval low [-]"},
      {"ST_hi", "ST, interval high [-]"},
      {"S1_excludes_0", "S1 interval excludes 0"},
      {"ST_excludes_0", "ST interval excludes 0"},
      {"ST_rank", "rank by ST"},
      {"ST_rank_resolved", "rank resolved"},
      {"S1_n4", "S1 at N/4 [-]"},
      {"ST_n4", "ST at N/4 [-]"},
      {"S1_n2", "S1 at N/2 [-]"},
      {"ST_n2", "ST at N/2 [-]"},
      {"runs", "runs"},
      {"egressed", "egressed runs"},
      {"p_egress", "egress probability [-]"},
      {"p_lo", "probability, interval low [-]"},
      {"p_hi", "probability, interval high [-]"},
      {"p_se", "probability, standard error [-]"},
      {"interval", "interval method"},
      {"scramblings", "scramblings"},
      {"egress_time_s_q05", "egress time, 5 % quantile [s]"},
      {"egress_time_s_q50", "egress time, median [s]"},
      {"egress_time_s_q95", "egress time, 95 % quantile [s]"},
      {"critical_lo", "critical value, low end"},
      {"critical_hi", "critical value, high end"},
      {"outcome_lo", "outcome at the low end"},
      {"outcome_hi", "outcome at the high end"},
      {"monotone", "monotone"},
      {"status", "status"},
      {"transitions", "transitions"},
      {"point", "Saltelli point"},
      {"base_sample", "base sample"},
      {"matrix", "matrix"},
      {"censored", "censored"},
  };
  for (const auto& [name, heading] : kColumns) {
    if (column == name) return heading;
  }
  // n_<outcome>: the runs of that outcome.
  if (column.rfind("n_", 0) == 0 && column.size() > 2) {
    std::string outcome = column.substr(2);
    std::replace(outcome.begin(), outcome.end(), '_', ' ');
    return outcome + " runs";
  }
  // critical_<factor column>[_lo|_hi]: the limit factor's critical value, in its unit.
  if (column.rfind("critical_", 0) == 0) {
    std::string factor = column.substr(9), end;
    if (ends_with(factor, "_lo")) {
      end = ", low end";
    } else if (ends_with(factor, "_hi")) {
      end = ", high end";
    }
    if (!end.empty()) factor.resize(factor.size() - 3);
    return with_words("critical " + human_label(factor), end);
  }
  return human_label(column);
}

std::vector<std::string> column_headings(const std::vector<std::string>& columns) {
  std::vector<std::string> out;
  out.reserve(columns.size());
  for (const std::string& c : columns) out.push_back(column_heading(c));
  return out;
}

bool all_numeric(const std::vector<std::string>& values) {
  for (const std::string& v : values) {
    char* end = nullptr;
    std::strtod(v.c_str(), &end);
    if (v.empty() || end == nullptr || *end != '\0') return false;
  }
  return true;
}
}  // namespace egress::report
