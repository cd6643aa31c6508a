#include "egress/io/errors.hpp"

namespace egress::io {

std::string format_problem(const InputProblem& problem) {
  std::string line = problem.file;
  if (!problem.json_path.empty()) line += ": " + problem.json_path;
  if (!problem.value.empty()) line += ": value " + problem.value;
  line += ": " + problem.rule;
  return line;
}

namespace {

std::string format_all(const std::vector<InputProblem>& problems) {
  std::string text;
  for (const InputProblem& p : problems) {
    if (!text.empty()) text += '\n';
    text += format_problem(p);
  }
  return text;
}

}  // namespace

std::string cannot_write_message(const std::string& program, const std::string& path,
                                 const std::string& reason) {
  return program + ": cannot write " + path + ": " + reason +
         "\n  (choose a folder you can write with --out DIR; exit code 3)";
}

InputError::InputError(std::vector<InputProblem> problems)
    : std::runtime_error(format_all(problems)), problems_(std::move(problems)) {}

}  // namespace egress::io
