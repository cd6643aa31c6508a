// egress-sim RUN [--out DIR] [--set PATH=VALUE]... [--check] [--no-warnings]
//            [--bank-grid thinned|full]: one egress run.
// Exit codes: 0 run completed (any outcome) or sheet printed, 2 invalid input or arguments,
// 3 an output file cannot be written, 1 internal error.
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "cli_common.hpp"
#include "egress/io/errors.hpp"
#include "egress/io/load.hpp"
#include "egress/io/output.hpp"
#include "egress/sim/simulate.hpp"
#include "io/sheet.hpp"
#include "io/validate.hpp"

namespace {

/// When the default folder `dir` holds a run made from other inputs (its inputs.json, without
/// the provenance, differs from `doc`): the first JSON path that differs, with the old and new
/// values; nothing when there is no earlier run there, or the same run.
std::optional<std::string> other_run_in(const std::filesystem::path& dir,
                                        const nlohmann::json& doc) {
  std::ifstream in(dir / "inputs.json", std::ios::binary);
  if (!in) return std::nullopt;
  nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
  if (old.is_discarded() || !old.is_object()) return std::string("its inputs.json is unreadable");
  old.erase("provenance");
  nlohmann::json now = doc;
  now.erase("provenance");
  if (old == now) return std::nullopt;
  const nlohmann::json patch = nlohmann::json::diff(old, now);
  if (patch.empty()) return std::nullopt;
  const std::string path = patch[0].value("path", "");
  const nlohmann::json::json_pointer ptr(path);
  std::string text = path + ": " + (old.contains(ptr) ? old.at(ptr).dump() : "(absent)") +
                     " there, " + (now.contains(ptr) ? now.at(ptr).dump() : "(absent)") + " now";
  if (patch.size() > 1) text += " (and " + std::to_string(patch.size() - 1) + " more differences)";
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  namespace io = egress::io;
  CLI::App app{"egress-sim: one wheeled-vehicle river egress (Jurkat 1974, EGRES3 model)",
               "egress-sim"};
  app.footer(egress::apps::footer(
      "0 run completed (any outcome) or --check sheet printed, 2 invalid input or arguments, "
      "3 an output file cannot be written, 1 internal error.",
      "docs/formats.md, docs/input-spec.md"));
  std::string run_file, out_dir;
  std::vector<std::string> overrides;
  bool check = false, no_warnings = false, force = false;
  app.add_option("RUN", run_file, "run file (JSON, docs/formats.md)")->required();
  app.add_option("--out", out_dir, "output folder (default results/<run name>/)");
  app.add_option("--set", overrides,
                 "PATH=VALUE: a value of the resolved run, PATH a JSON Pointer "
                 "(/bank/parametric/slope_deg=25) or dotted (bank.parametric.slope_deg=25)")
      ->allow_extra_args(false);  // one PATH=VALUE per --set, so options may precede the run file
  app.add_flag(
      "--check", check,
      "print the vehicle and scenario sheet (axle loads, angles, buoyancy, tractive effort) "
      "and the warnings; simulate nothing, write nothing");
  app.add_flag("--no-warnings", no_warnings, "do not print plausibility warnings");
  std::string bank_grid = "thinned";
  app.add_option("--bank-grid", bank_grid,
                 "rows of bank.csv: thinned (default; the rows linear interpolation needs to give "
                 "every grid point back to 1e-9 m) or full (a row per grid point)")
      ->check(CLI::IsMember({"thinned", "full"}));
  app.add_flag("--force", force,
               "replace the run in the default folder results/<name>/ even when it was made "
               "from other inputs");
  app.set_version_flag("--version", egress::apps::version_text("egress-sim"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? io::kExitOk : io::kExitInvalidInput;
  }
  std::filesystem::path dir;
  try {
    egress::apps::refuse_other_program(run_file, egress::apps::FileKind::run, argv[0]);
    const io::ResolvedRun resolved = io::resolve_run_file(run_file, overrides);
    const egress::RunInputs inputs = io::parse_run(resolved);
    if (out_dir.empty() && (inputs.name.empty() || inputs.name == "." || inputs.name == ".." ||
                            inputs.name.find_first_of("/\\") != std::string::npos)) {
      const auto [file, pointer] = io::locate(resolved.origins, "/name");
      throw io::InputError(
          {{file, pointer, io::value_text(inputs.name),
            "names the default output folder results/<name>/: must be a non-empty name "
            "without \"/\" (or give --out DIR)"}});
    }
    if (check) {
      std::cout << io::sheet_text(resolved, inputs);
      return io::kExitOk;
    }
    if (!no_warnings) {
      for (const std::string& w : io::warning_lines(resolved, inputs))
        std::cerr << "egress-sim: " << w << "\n";
    }
    dir = out_dir.empty() ? std::filesystem::path("results") / inputs.name
                          : std::filesystem::path(out_dir);
    // The default folder is the run's name: a run with other inputs (--set, an edited file)
    // must not silently replace the one there.
    if (out_dir.empty() && !force) {
      if (const auto differs = other_run_in(dir, resolved.doc)) {
        std::cerr << "egress-sim: " << dir.generic_string()
                  << "/ holds a run made from other inputs (" << *differs
                  << "): nothing written.\n  Give --out DIR for this run, or --force to replace "
                     "that one (exit code 3)\n";
        return io::kExitCannotWrite;
      }
    }
    const egress::RunResult result = egress::simulate(inputs);
    // inputs.json: the resolved run and how it was made (docs/formats.md, "inputs.json").
    nlohmann::json recorded = resolved.doc;
    recorded["provenance"] = {{"program", "egress-sim"},
                              {"version", egress::kVersion},
                              {"git_commit", egress::kGitCommit},
                              {"command_line", egress::apps::command_line(argc, argv)},
                              {"run_file", run_file},
                              {"overrides", overrides},
                              {"date_utc", egress::io::utc_now()}};
    io::OutputOptions output;
    output.bank_grid = *io::bank_grid_from(bank_grid);  // checked by the parser
    io::write_run_outputs(dir, result, inputs, recorded, output);
    std::cout << io::summary_json(result, inputs).dump(2) << "\n";
    std::cerr << "egress-sim: " << egress::to_string(result.outcome) << "; outputs in "
              << dir.string() << "/\n";
    std::string shown = dir.generic_string();
    if (shown.back() != '/') shown += '/';
    std::cerr << "Report: "
              << egress::apps::shell_word(egress::apps::sibling_program(argv[0], "egress-report"))
              << " " << egress::apps::shell_word(shown) << "\n";
    return io::kExitOk;
  } catch (const io::InputError& e) {
    std::cerr << "egress-sim: invalid input:\n" << e.what() << "\n";
    return io::kExitInvalidInput;
  } catch (const io::OutputError& e) {
    std::cerr << io::cannot_write_message("egress-sim", e.path(), e.reason()) << "\n";
    return io::kExitCannotWrite;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << io::cannot_write_message("egress-sim", e.path1().string(), e.code().message())
              << "\n";
    return io::kExitCannotWrite;
  } catch (const std::exception& e) {
    std::cerr << "egress-sim: internal error: " << e.what() << "\n";
    return io::kExitInternalError;
  }
}
