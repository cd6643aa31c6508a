// Validation building blocks: a problem collector and an object reader.
//
// Readers record every problem they find in a Problems list (JSON Pointers into the document
// being read, usually the resolved run) and go on reading, so that one pass reports all
// problems at once. to_input_error() maps each pointer to the file the value came from
// (the longest origin prefix) and the pointer inside that file.
//
//   ObjectReader r(node, "/vehicle/body", problems);
//   double mass = r.number("mass_kg", Range::gt(0)).value_or(0.0);
//   r.finish();  // unknown keys, with the nearest valid key suggested
#pragma once

#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "egress/io/errors.hpp"

namespace egress::io {

/// File label used for values set on the command line (--set). Problems in such values are
/// reported with the pointer into the resolved run.
inline constexpr const char* kOverrideOrigin = "--set";

/// A problem located in a document, before it is mapped to a file.
struct DocProblem {
  std::string pointer;  ///< JSON Pointer into the document
  std::string value;    ///< offending value as JSON text, "" if none
  std::string rule;
};

/// Collects problems; readers never throw for bad input.
class Problems {
 public:
  void add(std::string pointer, std::string value_text, std::string rule);
  /// value may be null (no value, e.g. a missing key).
  void add(std::string pointer, const nlohmann::json* value, std::string rule);

  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const std::vector<DocProblem>& items() const { return items_; }

 private:
  std::vector<DocProblem> items_;
};

/// JSON text of a value for a message, cut to about 60 characters.
std::string value_text(const nlohmann::json& value);

/// pointer + "/" + key with '~' and '/' escaped (RFC 6901).
/// RFC 6901 reference tokens of a pointer ("/a/b~1c" -> {"a", "b/c"}); nullopt, with the
/// rule broken in `error`, if malformed.
std::optional<std::vector<std::string>> pointer_tokens(const std::string& pointer,
                                                       std::string& error);

/// An array-index token: "0" or digits without a leading zero (at most 9); nullopt otherwise.
std::optional<std::size_t> array_index(const std::string& token);

std::string child_pointer(const std::string& pointer, std::string_view key);
std::string child_pointer(const std::string& pointer, std::size_t index);

/// True if `prefix` is `pointer` or one of its ancestors ("" is everyone's ancestor).
bool pointer_has_prefix(std::string_view pointer, std::string_view prefix);

/// The file holding `pointer` of a resolved document and the pointer inside that file.
/// Pointers under no origin are reported against the file of the "" origin, or "<input>".
std::pair<std::string, std::string> locate(const Origins& origins, const std::string& pointer);

/// Maps collected problems to their files.
InputError to_input_error(const Problems& problems, const Origins& origins);

/// Levenshtein distance.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to `word` by edit distance (first one on ties); "" if none.
std::string nearest(std::string_view word, const std::vector<std::string>& candidates);

/// The hint after an unknown name: `; did you mean "x"?` when the nearest candidate is a near
/// miss (edit distance <= max(2, |word| / 3)), else `; valid keys: a, b, ...` (every candidate).
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

/// A closed, open or half-open interval of allowed numbers, with its rule text.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range any() { return {}; }
  static Range gt(double a) { return {a, std::numeric_limits<double>::infinity(), true, false}; }
  static Range ge(double a) { return {a, std::numeric_limits<double>::infinity(), false, false}; }
  static Range open(double a, double b) { return {a, b, true, true}; }          ///< (a, b)
  static Range closed(double a, double b) { return {a, b, false, false}; }      ///< [a, b]
  static Range open_closed(double a, double b) { return {a, b, true, false}; }  ///< (a, b]

  bool contains(double x) const;
  /// "must be > 0", "must be in (0, 2)", ...
  std::string rule() const;
};

/// Inclusive range of integers. The default upper bound is the largest int, so that every
/// value read fits the engine's int fields; it does not show in the rule text.
struct IntRange {
  long long lo = std::numeric_limits<int>::min();
  long long hi = std::numeric_limits<int>::max();

  static IntRange ge(long long a) { return {a, std::numeric_limits<int>::max()}; }
  static IntRange closed(long long a, long long b) { return {a, b}; }

  bool contains(long long x) const { return lo <= x && x <= hi; }
  std::string rule() const;
};

/// Reads a bare value (an array element, say) with its rules; nullopt (and a problem) if bad.
/// Numbers must be finite. An integer is a JSON integer or a float with an integral value.
std::optional<double> read_number(const nlohmann::json& v, const std::string& pointer,
                                  Problems& problems, const Range& range = Range::any());
std::optional<long long> read_integer(const nlohmann::json& v, const std::string& pointer,
                                      Problems& problems, const IntRange& range = {});

/// Reads the keys of one JSON object, recording problems, and knows which keys are valid:
/// every key asked for (read, found or allowed) plus "description" and "source" (strings).
/// finish() (called by the destructor if not before) reports the other keys as unknown, with
/// the nearest valid key suggested. If the node is not an object, that is one problem and
/// every read returns nothing.
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& node, std::string pointer, Problems& problems);
  ObjectReader(const ObjectReader&) = delete;
  ObjectReader& operator=(const ObjectReader&) = delete;
  ~ObjectReader();

  bool is_object() const { return object_ != nullptr; }
  const std::string& pointer() const { return pointer_; }
  std::string pointer_to(std::string_view key) const { return child_pointer(pointer_, key); }
  Problems& problems() { return *problems_; }

  /// Marks key valid; returns its value or nullptr if absent.
  const nlohmann::json* find(std::string_view key);
  /// Like find, but a missing key is a problem ("required key missing").
  const nlohmann::json* require(std::string_view key);
  /// Marks key valid without reading it.
  void allow(std::string_view key);

  /// Required values: nullopt (with a problem) when missing, of the wrong type or out of range.
  std::optional<double> number(std::string_view key, const Range& range = Range::any());
  std::optional<long long> integer(std::string_view key, const IntRange& range = {});
  std::optional<bool> boolean(std::string_view key);
  std::optional<std::string> string(std::string_view key);

  /// Optional values: the fallback when absent; when present but bad, a problem and the fallback.
  double number_or(std::string_view key, double fallback, const Range& range = Range::any());
  long long integer_or(std::string_view key, long long fallback, const IntRange& range = {});
  bool boolean_or(std::string_view key, bool fallback);
  std::string string_or(std::string_view key, std::string fallback);
  /// One of `choices` (a string); the fallback when absent.
  std::string choice_or(std::string_view key, std::string fallback,
                        const std::vector<std::string>& choices);

  /// A required array of at least min_size elements: nullptr (and a problem) when missing,
  /// not an array or too short.
  const nlohmann::json* array(std::string_view key, std::size_t min_size);

  /// Records a rule broken by a key's present value (cross-key rules).
  void problem(std::string_view key, std::string rule);
  /// Records a rule broken by the object as a whole.
  void problem_here(std::string rule);

  /// Reports unknown keys (once).
  void finish();

 private:
  void mark(std::string_view key);

  const nlohmann::json* object_ = nullptr;
  std::string pointer_;
  Problems* problems_;
  std::vector<std::string> known_;
  bool finished_ = false;
};

}  // namespace egress::io
