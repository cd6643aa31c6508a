// egress._core: the bindings under the Python module `egress` (python/egress/__init__.py holds
// the Python API and turns the texts returned here into dicts and DataFrames). Only the public
// C++ API (include/egress) is used: a run is loaded, checked, simulated and written exactly as
// egress-sim does it, a study run as egress-study, an optimisation as egress-optimize; the
// results cross as the programs' own JSON and CSV texts, so the numbers are the same bits.
//
// Long calls release the GIL and install the stop guard (SIGINT sets the flag the runners
// poll); a call that stopped raises KeyboardInterrupt. InputError and OutputError become the
// Python exceptions egress.InputError (with its problems) and egress.OutputError.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/io/load.hpp"
#include "egress/io/output.hpp"
#include "egress/io/sheet.hpp"
#include "egress/opt/problem.hpp"
#include "egress/opt/search.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/batch.hpp"
#include "egress/study/design.hpp"
#include "egress/study/runner.hpp"
#include "egress/study/stop.hpp"
#include "egress/version.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A loaded run: the resolved document (file references inlined, overrides applied) and the
/// validated inputs the engine takes.
struct Run {
  egress::io::ResolvedRun resolved;
  egress::RunInputs inputs;
};

/// One run's results as the programs write them: summary.json, history.csv, bank.csv texts.
struct Result {
  std::string summary, history, bank;
};

Result result_of(const egress::RunResult& r, const egress::RunInputs& in,
                 egress::io::BankGrid grid) {
  Result out;
  out.summary = egress::io::summary_json(r, in).dump();
  std::ostringstream h, b;
  if (!r.history.empty()) egress::io::write_history_csv(h, r, in);
  egress::io::write_bank_csv(b, r, in, grid);
  out.history = h.str();
  out.bank = b.str();
  return out;
}

/// Python's exception classes, made in egress/__init__.py and registered here.
py::object g_input_error, g_output_error;

[[noreturn]] void raise_input_error(const egress::io::InputError& e) {
  py::list problems;
  for (const egress::io::InputProblem& p : e.problems()) {
    py::dict d;
    d["file"] = p.file;
    d["pointer"] = p.json_path;
    d["value"] = p.value;
    d["rule"] = p.rule;
    problems.append(d);
  }
  PyErr_SetObject(g_input_error.ptr(), py::make_tuple(std::string(e.what()), problems).ptr());
  throw py::error_already_set();
}

[[noreturn]] void raise_output_error(const egress::io::OutputError& e) {
  PyErr_SetObject(g_output_error.ptr(),
                  py::make_tuple(std::string(e.what()), e.path(), e.reason()).ptr());
  throw py::error_already_set();
}

/// Runs `f` with the library's exceptions turned into Python's.
template <class F>
auto guarded(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const egress::io::InputError& e) {
    raise_input_error(e);
  } catch (const egress::io::OutputError& e) {
    raise_output_error(e);
  }
}

/// Raises KeyboardInterrupt if the stop flag was set during the call.
void raise_if_stopped() {
  if (egress::study::stop_requested()) {
    egress::study::clear_stop_request();
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
}

/// A document given in memory as JSON text, named `label` in problems (InputError if malformed).
json document(const std::string& text, const std::string& label) {
  std::vector<egress::io::InputProblem> problems;
  std::optional<json> doc = egress::io::parse_json_text(text, label, problems);
  if (!doc) throw egress::io::InputError(std::move(problems));
  return std::move(*doc);
}

Run load_run(const std::string& path, const std::string& doc_text,
             const std::vector<std::string>& overrides) {
  return guarded([&] {
    Run run;
    if (doc_text.empty()) {
      run.resolved = egress::io::resolve_run_file(path, overrides);
    } else {
      // A document given in memory: references relative to `path`'s folder, problems against it.
      run.resolved = egress::io::resolve_run_document(document(doc_text, path), path);
      for (const std::string& o : overrides) egress::io::apply_override(run.resolved, o);
    }
    run.inputs = egress::io::parse_run(run.resolved);
    return run;
  });
}

/// egress-sim's --bank-grid: "thinned" or "full" (ValueError otherwise).
egress::io::BankGrid bank_grid(const std::string& name) {
  if (const auto grid = egress::io::bank_grid_from(name)) return *grid;
  throw py::value_error("bank_grid: \"" + name + "\" is not one of \"thinned\", \"full\"");
}

Result simulate_one(const Run& run, bool history, const std::string& grid_name) {
  const egress::io::BankGrid grid = bank_grid(grid_name);
  egress::RunResult r;
  {
    py::gil_scoped_release release;
    egress::SimulateOptions o;
    o.record_history = history;
    r = egress::simulate(run.inputs, o);
  }
  return result_of(r, run.inputs, grid);
}

/// Every run on the batch runner (OpenMP, dynamic schedule), results in input order; a run that
/// throws gives an empty summary and its error.
std::vector<std::pair<Result, std::string>> simulate_many(const std::vector<const Run*>& runs,
                                                          int jobs, bool history,
                                                          const std::string& grid_name) {
  const egress::io::BankGrid grid = bank_grid(grid_name);
  std::vector<std::pair<Result, std::string>> out(runs.size());
  {
    py::gil_scoped_release release;
    egress::study::StopSignalGuard signals;
    egress::SimulateOptions o;
    o.record_history = history;
    o.record_bank = history;
    egress::study::run_batch<Result>(
        static_cast<long>(runs.size()),
        egress::study::BatchOptions{egress::study::batch_threads(jobs), 1, nullptr},
        [&](long i) {
          const Run& run = *runs[static_cast<std::size_t>(i)];
          return result_of(egress::simulate(run.inputs, o), run.inputs, grid);
        },
        [&](long i, Result* r, const std::string* error) {
          auto& slot = out[static_cast<std::size_t>(i)];
          if (r != nullptr) {
            slot.first = std::move(*r);
          } else {
            slot.second = *error;
          }
        });
  }
  raise_if_stopped();
  return out;
}

std::pair<std::string, std::vector<std::string>> check(const Run& run) {
  return guarded([&] {
    return std::make_pair(egress::io::sheet_text(run.resolved, run.inputs),
                          egress::io::warning_lines(run.resolved, run.inputs));
  });
}

/// A study into `out` (as egress-study DESIGN --out OUT); returns the log and the status name.
std::pair<std::string, std::string> run_study(const std::string& path, const std::string& doc_text,
                                              const std::string& out, int jobs, bool resume) {
  return guarded([&] {
    egress::study::Design d;
    if (doc_text.empty()) {
      d = egress::study::load_design(path);
    } else {
      d = egress::study::load_design(document(doc_text, path), path, "");
    }
    egress::study::StudyOptions o;
    o.threads = jobs;
    o.out = out;
    o.resume = resume;
    o.quiet = true;
    std::ostringstream log;
    egress::study::StudyStatus status;
    {
      py::gil_scoped_release release;
      status = egress::study::run_study(d, o, log);
    }
    const char* names[] = {"complete", "refused", "interrupted", "failed"};
    if (status == egress::study::StudyStatus::interrupted) raise_if_stopped();
    return std::make_pair(log.str(), std::string(names[static_cast<int>(status)]));
  });
}

/// An optimisation into `out` (as egress-optimize FILE --out OUT); returns the log and status.
std::pair<std::string, std::string> run_optimize(const std::string& path,
                                                 const std::string& doc_text,
                                                 const std::string& out, int jobs,
                                                 long max_evaluations, bool resume, int scan) {
  return guarded([&] {
    egress::opt::Problem p;
    if (doc_text.empty()) {
      p = egress::opt::load_problem(path);
    } else {
      p = egress::opt::load_problem(document(doc_text, path), path);
    }
    egress::opt::OptimizeOptions o;
    o.threads = jobs;
    o.out = out;
    o.quiet = true;
    o.max_evaluations = max_evaluations;
    o.resume = resume;
    o.scan_levels = scan;
    std::ostringstream log;
    egress::opt::OptimizeStatus status;
    {
      py::gil_scoped_release release;
      status = egress::opt::optimize(p, o, log);
    }
    if (status == egress::opt::OptimizeStatus::interrupted) raise_if_stopped();
    return std::make_pair(
        log.str(),
        std::string(status == egress::opt::OptimizeStatus::complete ? "complete" : "interrupted"));
  });
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "egress engine bindings (use the egress package, not this module)";
  m.attr("version") = egress::kVersion;
  m.attr("git_commit") = egress::kGitCommit;

  m.def("_register_errors", [](py::object input_error, py::object output_error) {
    g_input_error = std::move(input_error);
    g_output_error = std::move(output_error);
  });

  py::class_<Run>(m, "Run")
      .def_property_readonly("doc", [](const Run& r) { return r.resolved.doc.dump(); })
      .def_property_readonly("name", [](const Run& r) { return r.inputs.name; })
      .def_property_readonly("file",
                             [](const Run& r) { return r.resolved.run_file.generic_string(); });

  py::class_<Result>(m, "Result")
      .def_readonly("summary", &Result::summary)
      .def_readonly("history", &Result::history)
      .def_readonly("bank", &Result::bank);

  m.def("load_run", &load_run, py::arg("path"), py::arg("doc_text"), py::arg("overrides"));
  m.def("simulate", &simulate_one, py::arg("run"), py::arg("history"), py::arg("bank_grid"));
  m.def("simulate_many", &simulate_many, py::arg("runs"), py::arg("jobs"), py::arg("history"),
        py::arg("bank_grid"));
  m.def("check", &check, py::arg("run"));
  m.def("study", &run_study, py::arg("path"), py::arg("doc_text"), py::arg("out"), py::arg("jobs"),
        py::arg("resume"));
  m.def("optimize", &run_optimize, py::arg("path"), py::arg("doc_text"), py::arg("out"),
        py::arg("jobs"), py::arg("max_evaluations"), py::arg("resume"), py::arg("scan"));
}
