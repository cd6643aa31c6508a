// Internal to the study library: the design file loader (design_load.cpp: the file, its base,
// kind, list rows, zip groups and maps; design_factors.cpp: factors, levels, distributions and
// the limit factor). Every problem of a design is collected and thrown at once (io::InputError).
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/io/load.hpp"
#include "egress/study/design.hpp"
#include "io/validate.hpp"
#include "study/support.hpp"

namespace egress::study::detail {

namespace fs = std::filesystem;
using nlohmann::json;

/// Largest number of runs of a design (run ids stay far from overflow in any arithmetic).
constexpr long kMaxRuns = long{1} << 62;
/// Largest number of levels of one factor (levels are held in memory).
constexpr long long kMaxLevels = 1000000;
/// A range includes `to` when (to - from) / step is within this relative distance of an integer.
constexpr double kRangeTolerance = 1e-9;

/// A factor path: a JSON Pointer, or the dotted form "bank.parametric.slope_deg".
std::optional<std::string> to_pointer(const std::string& path, std::string& error);
/// The "path exists" rule: every parent exists; the target is an existing array element or a
/// key of an existing object (a missing key is checked later against the run format). Returns
/// "" if the path exists, else the reason. `key_missing` tells whether the last key is absent.
std::string check_path(const json& doc, const std::vector<std::string>& tokens, bool& key_missing);
/// True if a value put at this pointer can hold a file reference (a vehicle, bank, driver or
/// soil slot at or below it).
bool may_hold_reference(const std::vector<std::string>& tokens);
/// A CSV cell: a JSON number if the whole cell is one, else the string.
json csv_value(const std::string& cell);
/// A design file's JSON; a number out of the range of a double is a problem at its JSON path.
json read_design_json(const fs::path& file, const std::string& label);

/// A factor while loading: the parts of Factor plus what validation needs.
struct FactorDraft {
  std::string path_text;
  std::optional<std::vector<std::string>> tokens;
  bool has_name = false;
  bool path_ok = false;  ///< the path exists in the resolved base run
  bool ok = false;       ///< no problem at all in the factor
};
class Loader {
 public:
  explicit Loader(const fs::path& file)
      : file_(file), label_(file_label(file)), dir_(file.parent_path()) {}

  Design load() {
    const json doc = read_design_json(file_, label_);
    return load(doc, fnv1a_hex(read_file_bytes(file_)), "");
  }

  /// `doc` is the design; its problems are reported against file_ at prefix + their pointer.
  Design load(const json& doc, std::string hash, const std::string& prefix);

 private:
  void read_top(io::ObjectReader& top);

  // ---- base

  void read_base(const json& base);

  // ---- design kind

  void read_kind(const json& kind);
  void read_sensitivity_kind(io::ObjectReader& r);
  void read_limit_kind(io::ObjectReader& r);
  /// A limit search's keys (factor, scan_count, tolerance, success, direction) at
  /// limit_prefix_: a limit design's /design, or a sensitivity output's /design/output/limit.
  void read_limit_params(io::ObjectReader& r);
  /// The limit factor (/design/factor): appended as the last factor.
  void read_limit_factor(const json& node);
  /// "distribution": {type, mean, sd | cv, lower, upper, truncate}.
  void read_distribution(const json& v, const std::string& vp, Factor& f, io::Problems& problems);
  /// A map entry in object form: {"axes": [a, b], "facet", "where", "bins"}.
  void read_map_object(const json& entry, const std::string& mp);
  bool read_map_where(const json& where, const std::string& wp, MapOptions& o);

  // ---- factors

  void read_factors(const json& factors);

  void read_factor(const json& node, std::size_t i, Factor& f, io::Problems& problems);

  void check_factor_path(io::ObjectReader& r, const Factor& f, std::size_t i,
                         const std::vector<std::string>& tokens);

  void read_levels(io::ObjectReader& r, Factor& f, io::Problems& problems);

  void read_bounds(const json& v, const std::string& vp, Factor& f, io::Problems& problems);

  void read_values(const json& v, const std::string& vp, Factor& f, io::Problems& problems);

  void read_range(const json& v, const std::string& vp, Factor& f, io::Problems& problems);

  void read_linspace(const json& v, const std::string& vp, Factor& f, io::Problems& problems);

  /// A level put at `pointer`: file references in it are inlined (relative to the design
  /// file), so that every level is self-contained. Problems are reported at `where`.
  json inline_level(const std::string& pointer, const json& value, const std::string& where,
                    io::Problems& problems);

  // ---- list rows

  void read_list(const json& design);

  void read_rows(const json& rows);

  void read_csv(const fs::path& path);

  static std::string value_text_of(const fs::path& path);

  // ---- factor references (zip, maps, CSV header)

  /// Index of the factor a reference names: its column name, its path as written, or its
  /// pointer (a dotted reference is converted); -1 if none.
  int find_factor(const std::string& ref) const;

  /// `; did you mean "x"?` or `; factors: a, b, ...` after a reference that names no factor.
  std::string factor_hint(const std::string& ref) const;

  std::vector<std::string> factor_names() const;

  /// Reads a factor reference at `pointer`; -1 (with a problem) if it names no factor.
  int read_ref(const json& ref, const std::string& pointer);

  // ---- zip groups

  void read_zip(const json& zip);

  void build_groups();

  // ---- maps

  void read_maps(const json& maps);

  // ---- whole-design checks

  void check_counts();
  void check_counts_new_kinds();
  void check_sensitivity();

  /// A factor whose last key is absent from the base: the key must be one the run format
  /// knows (an optional key). Checked by setting a sample level and validating the base: an
  /// "unknown key" at the factor's pointer is an error naming the factor.
  void check_missing_keys();

  fs::path file_;
  std::string label_;
  fs::path dir_;
  io::Problems problems_;                   ///< problems in the design file (its pointers)
  std::vector<io::InputProblem> external_;  ///< problems in other files (base, CSV)
  Design design_;
  std::vector<FactorDraft> drafts_;
  std::vector<std::vector<int>> zip_groups_;
  std::vector<int> zip_group_of_;
  std::map<std::string, json> inlined_;  ///< pointer + level text -> inlined level
  bool base_ok_ = false;
  bool path_ok_ = false;  ///< the pointer of the factor being read (or of every factor) exists
  bool kind_ok_ = true;
  bool factors_ok_ = true;
  json limit_node_;  ///< the limit factor's node (limit_prefix_/factor)
  /// Where a limit search's keys are: "/design" (a limit design) or "/design/output/limit" (a
  /// sensitivity design whose output is the critical value).
  std::string limit_prefix_ = "/design";
  bool limit_search_ = false;  ///< the design runs a limit search (is_limit_search)
};

}  // namespace egress::study::detail
