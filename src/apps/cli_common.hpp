// Command-line pieces shared by the four programs: the same argument style (upper-case
// positional names), the same footer (exit codes, then the document) and the same checks.
#pragma once

#include <CLI/CLI.hpp>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/version.hpp"

namespace egress::apps {

/// "--version" text: "PROGRAM VERSION (COMMIT)".
inline std::string version_text(const std::string& program) {
  return program + " " + egress::kVersion + " (" + egress::kGitCommit + ")";
}

/// The command line as given (argv[0] included), for manifest.json and inputs.json.
inline std::vector<std::string> command_line(int argc, char** argv) {
  return std::vector<std::string>(argv, argv + argc);
}

/// Another program of the suite as this one was invoked: argv[0] "./build/egress-study" and
/// "egress-report" give "./build/egress-report"; a bare name (found on PATH) stays bare.
inline std::string sibling_program(const char* argv0, const std::string& name) {
  const std::string self = argv0 != nullptr ? argv0 : "";
  const std::size_t slash = self.rfind('/');
  return slash == std::string::npos ? name : self.substr(0, slash + 1) + name;
}

/// `s` as one shell word: as it is if it holds only safe characters, else single-quoted.
inline std::string shell_word(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                        "0123456789_./-+=:,@%") == std::string::npos) {
    return s;
  }
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// -j N above the machine's cores: a warning (the runs then share the cores: no faster).
inline void warn_threads(const std::string& program, int threads, std::ostream& log) {
  const unsigned cores = std::thread::hardware_concurrency();
  if (cores > 0 && threads > static_cast<int>(cores)) {
    log << program << ": warning: -j " << threads << " is more than the " << cores
        << " cores of this machine: the threads share them (no faster than -j " << cores << ")\n";
  }
}

/// The kinds of input file the programs take, told apart by their top-level keys.
enum class FileKind { run, design, driver_search, other };

inline FileKind file_kind(const nlohmann::json& doc) {
  if (!doc.is_object()) return FileKind::other;
  const auto has = [&](const char* k) { return doc.contains(k); };
  if (has("scenarios") && (has("variables") || has("logic") || has("baseline")))
    return FileKind::driver_search;
  if (has("base") && (has("factors") || has("design"))) return FileKind::design;
  if (has("vehicle") && has("bank") && has("driver")) return FileKind::run;
  return FileKind::other;
}

/// Refuses (io::InputError, exit 2) a file meant for another program of the suite, naming
/// the program to use, instead of a list of unknown keys. `wanted` is this program's kind. A
/// file that does not parse, or is of no kind known here, is left to the program's loader.
/// `argv0`: this program as invoked, so that the command named runs as printed.
inline void refuse_other_program(const std::string& file, FileKind wanted, const char* argv0) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return;
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded()) return;
  const FileKind kind = file_kind(doc);
  if (kind == FileKind::other || kind == wanted) return;
  struct Kind {
    const char* what;
    const char* keys;
    const char* program;
  };
  const auto describe = [](FileKind k) -> Kind {
    switch (k) {
      case FileKind::run:
        return {"a run file", "\"vehicle\", \"bank\", \"driver\"", "egress-sim"};
      case FileKind::design:
        return {"a study design", "\"base\", \"factors\"", "egress-study"};
      case FileKind::driver_search:
        return {"a driver search file", "\"scenarios\", \"variables\"", "egress-optimize"};
      case FileKind::other:
        break;
    }
    return {"", "", ""};
  };
  const Kind is = describe(kind), want = describe(wanted);
  throw io::InputError(
      {{file, "", "",
        std::string("this is ") + is.what + " (top-level keys " + is.keys + "): use " +
            shell_word(sibling_program(argv0, is.program)) + " " + shell_word(file) + " (" +
            want.program + " takes " + want.what + ", with " + want.keys + ")"}});
}

/// The footer of every --help: exit codes, then where the formats are documented.
inline std::string footer(const std::string& exit_codes, const std::string& doc) {
  return "Exit codes: " + exit_codes + "\nDocumentation: " + doc + " (README.md for the overview).";
}

/// -j/--threads: a whole number >= 0 (0 = all cores), with a short message otherwise
/// (CLI11's NonNegativeNumber prints its upper bound, DBL_MAX, in full).
inline CLI::Validator thread_count() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::size_t used = 0;
        long long n = -1;
        try {
          n = std::stoll(s, &used);
        } catch (...) {
          used = 0;
        }
        if (used != s.size() || n < 0 || n > 4096) {
          return "must be a whole number of threads from 0 (all cores) to 4096, not '" + s + "'";
        }
        return "";
      },
      "N >= 0");
}

/// --max-evaluations and similar: a whole number >= 1.
inline CLI::Validator positive_count() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::size_t used = 0;
        long long n = 0;
        try {
          n = std::stoll(s, &used);
        } catch (...) {
          used = 0;
        }
        if (used != s.size() || n < 1) return "must be a whole number >= 1, not '" + s + "'";
        return "";
      },
      "N >= 1");
}

}  // namespace egress::apps
