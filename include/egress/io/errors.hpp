// Input errors: every problem found in a run's files, reported at once.
//
// A problem names the file it is in and a JSON Pointer (RFC 6901) inside that file, the
// offending value and the rule it broke, e.g.
//   studies/vehicles/m151.json: /axles/1/suspension/spring_rate_N_per_m: value -3: must be > 0
// The library throws InputError; only a program's main() turns it into a message and an
// exit code.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace egress::io {

/// JSON pointer prefix in a resolved document -> the file the value there came from (the
/// longest prefix of a problem's pointer names its file).
using Origins = std::vector<std::pair<std::string, std::string>>;

/// One broken rule of the input.
struct InputProblem {
  std::string file;       ///< file the value is in ("--set" for a command-line override)
  std::string json_path;  ///< JSON Pointer inside that file ("" = the whole document)
  std::string value;      ///< the offending value as JSON text ("" when there is none)
  std::string rule;       ///< the rule broken, e.g. "must be > 0"
};

/// "FILE: PATH: value VALUE: RULE"; the PATH and "value VALUE" parts are left out when empty.
std::string format_problem(const InputProblem& problem);

/// All problems of one input; what() lists them, one per line, in the order found.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<InputProblem> problems);

  const std::vector<InputProblem>& problems() const noexcept { return problems_; }

 private:
  std::vector<InputProblem> problems_;
};

/// The exit codes of the four programs: the one table (documented once, docs/formats.md,
/// "Exit codes"). Only the programs' main()s return them; the library throws InputError /
/// OutputError or returns a status.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternalError = 1;
inline constexpr int kExitInvalidInput = 2;
/// An output file or folder could not be created or written (permission, full disk, a file
/// where a folder should be): the message names the path and suggests --out.
inline constexpr int kExitCannotWrite = 3;
/// Interrupted by SIGINT/SIGTERM (egress-study: continue with --resume; egress-optimize: the
/// best so far is written).
inline constexpr int kExitInterrupted = 130;

/// A file or folder the program could not create or write.
class OutputError : public std::runtime_error {
 public:
  OutputError(std::string path, std::string reason)
      : std::runtime_error(path + ": " + reason),
        path_(std::move(path)),
        reason_(std::move(reason)) {}
  const std::string& path() const noexcept { return path_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string path_, reason_;
};

/// The message of a cannot-write error: "PROGRAM: cannot write PATH: REASON" and the hint
/// to choose a writable folder with --out.
std::string cannot_write_message(const std::string& program, const std::string& path,
                                 const std::string& reason);

}  // namespace egress::io
