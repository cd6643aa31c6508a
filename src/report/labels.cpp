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

bool all_numeric(const std::vector<std::string>& values) {
  for (const std::string& v : values) {
    char* end = nullptr;
    std::strtod(v.c_str(), &end);
    if (v.empty() || end == nullptr || *end != '\0') return false;
  }
  return true;
}
}  // namespace egress::report
