// Loading a run: resolve file references, apply --set overrides, validate and convert.
//
//   RunInputs in = load_run("studies/run.json", {"/driver/upshift_rpm=2800"});
//
// is resolve_run_file + apply_override (in order) + parse_run. A study runner resolves its
// base run once and applies overrides to copies of the ResolvedRun; parse_run reads only the
// in-memory document. Every function here throws InputError (all problems found at once),
// never anything else for bad input.
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/model/params.hpp"

namespace egress::io {

/// A run document with every file reference replaced by the object it names.
struct ResolvedRun {
  nlohmann::json doc;
  /// JSON pointer prefix in doc -> file it came from (the run file has prefix ""; "--set" for
  /// values set by apply_override). A problem at pointer P is reported against the file of the
  /// longest prefix of P, at P minus that prefix.
  Origins origins;
  std::filesystem::path run_file;
};

/// Deepest nesting of arrays and objects accepted in an input file or a --set value.
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Parses JSON text. On failure appends one problem against `label` and returns nullopt:
/// malformed JSON (with line and column), a number beyond the range of a double (with its
/// JSON Pointer, text, line and column) or a nesting deeper than kMaxJsonDepth (with the
/// pointer where it passes the limit). Never throws for bad text.
std::optional<nlohmann::json> parse_json_text(const std::string& text, const std::string& label,
                                              std::vector<InputProblem>& problems);

/// Reads and parses one JSON file. `label` names it in problems (normally its path).
/// Missing or unreadable file, malformed JSON (with line and column): InputError.
nlohmann::json read_json_file(const std::filesystem::path& path, const std::string& label);

/// Reads the run file and inlines, recursively, every file reference: a string where a
/// vehicle, bank or driver object or a soil zone's `soil` is expected, a path relative to the
/// directory of the file that names it. All missing and malformed files are reported at once.
ResolvedRun resolve_run_file(const std::filesystem::path& run_file);

/// As resolve_run_file for a run document already in memory; references are resolved
/// relative to run_file's directory and problems are reported against run_file.
ResolvedRun resolve_run_document(nlohmann::json doc, const std::filesystem::path& run_file);

/// Inlines the file references still in run.doc at or below `pointer` ("" = everywhere),
/// paths relative to base_dir; references inside the files read are relative to those
/// files. Records the origins. Missing or malformed files: InputError (all of them), with
/// run.doc unchanged where a file could not be read.
void resolve_references(ResolvedRun& run, const std::string& pointer,
                        const std::filesystem::path& base_dir);

/// Applies one "--set PATH=VALUE" (docs/input-spec.md; PATH ends at the first '='). PATH is a
/// JSON Pointer into the resolved run whose parent must exist (a missing last key of an object
/// is added; "-" appends to an array); VALUE is parsed as JSON, else taken as a string. A string
/// put where a vehicle, bank, driver or soil object is expected is a file path relative to the
/// current directory and is inlined (with its own references). Errors (bad pointer, missing parent,
/// missing file) are an InputError against "--set" naming the pointer; the run is then left
/// unchanged.
void apply_override(ResolvedRun& run, const std::string& assignment);

/// PATH of a --set as a JSON Pointer: a pointer ("/bank/parametric/slope_deg") as it is, or the
/// dotted form design factors accept ("bank.parametric.slope_deg"; keys with dots or slashes
/// need the pointer form). Anything else: InputError against "--set".
std::string override_pointer(const std::string& path);

/// Sets `value` at `pointer` in the resolved run, by the rules of apply_override (the parent
/// must exist; a missing last key of an object is added; "-" appends to an array; a string
/// put where a vehicle, bank, driver or soil object is expected is a file path, here relative
/// to base_dir, inlined with its own references and origins). The value's origin is "--set"
/// (problems in it are reported with the pointer into the resolved run). Errors: InputError
/// against "--set" naming the pointer; the run is then left unchanged. apply_override is
/// apply_value with VALUE parsed and base_dir the current directory.
void apply_value(ResolvedRun& run, const std::string& pointer, const nlohmann::json& value,
                 const std::filesystem::path& base_dir);

/// Validates the whole resolved run (every rule of docs/input-spec.md, cross-file rules
/// included) and converts it to the engine's structs; InputError listing every problem.
RunInputs parse_run(const ResolvedRun& run);

/// resolve_run_file, then apply_override for each assignment in order; the problems of all
/// overrides are reported together (InputError).
ResolvedRun resolve_run_file(const std::filesystem::path& run_file,
                             const std::vector<std::string>& overrides);

/// resolve_run_file with the overrides, then parse_run.
RunInputs load_run(const std::filesystem::path& run_file,
                   const std::vector<std::string>& overrides = {});

}  // namespace egress::io
