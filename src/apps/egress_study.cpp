// egress-study DESIGN [--out DIR] [-j N] [--resume] [--force] [--quiet] [--no-warnings]
//              [--histories all|failed|none] [--shard K/N]
// egress-study merge SHARD_DIR... --out DIR
// Exit codes (docs/study.md): 0 complete, 2 invalid design, arguments or refused resume/merge,
// 3 an output file cannot be written, 130 interrupted (SIGINT/SIGTERM; --resume continues),
// 1 internal error.
#include <CLI/CLI.hpp>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "design_warnings.hpp"
#include "egress/io/errors.hpp"
#include "egress/study/design.hpp"
#include "egress/study/runner.hpp"
#include "egress/version.hpp"

namespace {

const std::string kVersionText = egress::apps::version_text("egress-study");

/// Errors writing the output folder: exit 3 with the path and the --out hint.
int cannot_write(const std::string& program, const std::string& path, const std::string& reason) {
  std::cerr << egress::io::cannot_write_message(program, path, reason) << "\n";
  return egress::io::kExitCannotWrite;
}

/// The exit code of a study's or a merge's status (the table of egress/io/errors.hpp).
int exit_code(egress::study::StudyStatus status) {
  switch (status) {
    case egress::study::StudyStatus::complete:
      return egress::io::kExitOk;
    case egress::study::StudyStatus::refused:
      return egress::io::kExitInvalidInput;
    case egress::study::StudyStatus::interrupted:
      return egress::io::kExitInterrupted;
    case egress::study::StudyStatus::failed:
      break;
  }
  return egress::io::kExitInternalError;
}

int parse_or_exit(CLI::App& app, int argc, char** argv, bool& done) {
  done = false;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    done = true;
    return app.exit(e) == 0 ? egress::io::kExitOk : egress::io::kExitInvalidInput;
  }
  return 0;
}

/// `self`: egress-study's argv[0] (argv here starts at "merge").
int merge_main(int argc, char** argv, const char* self) {
  CLI::App app{"egress-study merge: merge shard output folders into one study output",
               "egress-study merge"};
  std::vector<std::string> dirs;
  std::string out;
  app.footer(
      egress::apps::footer("0 merged, 2 invalid arguments or shards that do not belong together, "
                           "3 an output file cannot be written, 1 internal error.",
                           "docs/study.md"));
  app.add_option("SHARD_DIR", dirs, "shard output folders (egress-study --shard K/N)")->required();
  app.add_option("--out", out, "merged output folder")->required();
  app.set_version_flag("--version", kVersionText);
  bool done = false;
  const int code = parse_or_exit(app, argc, argv, done);
  if (done) return code;
  std::vector<std::filesystem::path> paths(dirs.begin(), dirs.end());
  try {
    return exit_code(egress::study::merge_shards(
        paths, out, std::cerr, egress::apps::sibling_program(self, "egress-report")));
  } catch (const egress::io::OutputError& e) {
    return cannot_write("egress-study merge", e.path(), e.reason());
  } catch (const std::filesystem::filesystem_error& e) {
    return cannot_write("egress-study merge", e.path1().string(), e.code().message());
  } catch (const std::exception& e) {
    std::cerr << "egress-study merge: internal error: " << e.what() << "\n";
    return egress::io::kExitInternalError;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "merge") == 0)
    return merge_main(argc - 1, argv + 1, argv[0]);

  CLI::App app{
      "egress-study: runs a design of egress runs in parallel (summary.csv, manifest, "
      "go/no-go maps)",
      "egress-study"};
  app.footer(
      "Merge shards: egress-study merge SHARD_DIR... --out DIR\n" +
      egress::apps::footer("0 complete, 2 invalid design or arguments, 3 an output file cannot be "
                           "written, 130 interrupted (continue with --resume), 1 internal error.",
                           "docs/study.md"));
  std::string design_file, out, shard = "1/1", histories = "none";
  egress::study::StudyOptions options;
  app.add_option("DESIGN", design_file, "design file (JSON, docs/study.md)")->required();
  app.add_option("--out", out,
                 "output folder (default results/<design name>/, a shard results/<design "
                 "name>/shard_K_of_N/)");
  app.add_option("-j,--threads", options.threads,
                 "threads (default: all cores, or OMP_NUM_THREADS)")
      ->check(egress::apps::thread_count());
  app.add_flag("--resume", options.resume, "continue from DIR/journal.csv");
  app.add_flag("--force", options.force, "run more than 1000000 runs");
  app.add_flag(
      "--quiet", options.quiet,
      "print nothing but errors: no progress, results or warnings (implies --no-warnings)");
  bool no_warnings = false;
  app.add_flag("--no-warnings", no_warnings, "do not print plausibility warnings of the runs");
  app.add_option("--histories", histories,
                 "per-run outputs under DIR/runs/<run_id>/ (failed: runs that did not egress)")
      ->check(CLI::IsMember({"all", "failed", "none"}));
  app.add_option("--shard", shard, "run the K-th of N deterministic slices (run_id % N == K-1)");
  app.set_version_flag("--version", kVersionText);
  bool done = false;
  const int code = parse_or_exit(app, argc, argv, done);
  if (done) return code;
  if (!egress::study::parse_shard(shard, options.shard_index, options.shard_count)) {
    std::cerr << "egress-study: --shard " << shard << ": must be K/N with 1 <= K <= N\n";
    return egress::io::kExitInvalidInput;
  }
  const std::map<std::string, egress::study::Histories> kHistories = {
      {"all", egress::study::Histories::all},
      {"failed", egress::study::Histories::failed},
      {"none", egress::study::Histories::none}};
  options.histories = kHistories.at(histories);
  options.out = out;
  options.command_line = egress::apps::command_line(argc, argv);
  options.report_program = egress::apps::sibling_program(argv[0], "egress-report");
  no_warnings = no_warnings || options.quiet;  // --quiet: nothing but errors
  if (!no_warnings) egress::apps::warn_threads("egress-study", options.threads, std::cerr);
  try {
    egress::apps::refuse_other_program(design_file, egress::apps::FileKind::design, argv[0]);
    const egress::study::Design design = egress::study::load_design(design_file);
    if (!no_warnings) egress::apps::print_design_warnings(design, "egress-study", std::cerr);
    return exit_code(egress::study::run_study(design, options, std::cerr));
  } catch (const egress::io::InputError& e) {
    std::cerr << "egress-study: invalid design:\n" << e.what() << "\n";
    return egress::io::kExitInvalidInput;
  } catch (const egress::io::OutputError& e) {
    return cannot_write("egress-study", e.path(), e.reason());
  } catch (const std::filesystem::filesystem_error& e) {
    return cannot_write("egress-study", e.path1().string(), e.code().message());
  } catch (const std::exception& e) {
    std::cerr << "egress-study: internal error: " << e.what() << "\n";
    return egress::io::kExitInternalError;
  }
}
