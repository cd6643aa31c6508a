// --set PATH=VALUE and apply_value on a resolved run (docs/input-spec.md, "--set PATH=VALUE").
#include <algorithm>
#include <optional>

#include "egress/io/load.hpp"
#include "io/validate.hpp"

namespace egress::io {

using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& pointer, std::string rule) {
  throw InputError({{kOverrideOrigin, pointer, "", std::move(rule)}});
}

std::vector<std::string> split_pointer(const std::string& pointer) {
  std::string error;
  std::optional<std::vector<std::string>> tokens = pointer_tokens(pointer, error);
  if (!tokens) fail(pointer, error);
  return std::move(*tokens);
}

std::string suggestion(const json& object, const std::string& key) {
  std::vector<std::string> keys;
  for (auto it = object.begin(); it != object.end(); ++it) keys.push_back(it.key());
  return did_you_mean(key, keys);
}

/// The node at `tokens[0..n-1)`: the parent of the target. Every step must exist.
json& parent_of(json& doc, const std::vector<std::string>& tokens, const std::string& pointer) {
  json* node = &doc;
  std::string here;
  for (std::size_t i = 0; i + 1 < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    const std::string next = child_pointer(here, t);
    if (node->is_object()) {
      const auto it = node->find(t);
      if (it == node->end()) {
        fail(pointer, "parent " + next + " does not exist" + suggestion(*node, t));
      }
      node = &*it;
    } else if (node->is_array()) {
      const std::optional<std::size_t> index = array_index(t);
      if (!index || *index >= node->size()) {
        fail(pointer, "parent " + next + " does not exist (" + (here.empty() ? "/" : here) +
                          " is an array of " + std::to_string(node->size()) + " elements)");
      }
      node = &(*node)[*index];
    } else {
      fail(pointer, "parent " + next + " does not exist (" + (here.empty() ? "/" : here) +
                        " is a " + node->type_name() + ")");
    }
    here = next;
  }
  if (!node->is_object() && !node->is_array()) {
    fail(pointer, (here.empty() ? std::string("/") : here) + " is a " + node->type_name() +
                      ", not an object or array");
  }
  return *node;
}

}  // namespace

std::string override_pointer(const std::string& path) {
  if (!path.empty() && path.front() == '/') return path;
  if (path.empty() || path.find('/') != std::string::npos) {
    fail(path, R"(must be a JSON Pointer ("/bank/parametric/slope_deg") or a dotted path )"
               R"(("bank.parametric.slope_deg"))");
  }
  std::string pointer;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string token = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (token.empty()) {
      fail(path, R"(dotted path has an empty part (use a JSON Pointer "/..." for keys with dots))");
    }
    pointer = child_pointer(pointer, token);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return pointer;
}

void apply_value(ResolvedRun& run, const std::string& pointer, const json& value,
                 const std::filesystem::path& base_dir) {
  const std::vector<std::string> tokens = split_pointer(pointer);
  json& parent = parent_of(run.doc, tokens, pointer);
  const std::string& last = tokens.back();

  // Set, remembering the old value so that a failed file reference leaves the run unchanged.
  std::optional<json> old;
  std::string target = pointer;
  if (parent.is_object()) {
    const auto it = parent.find(last);
    if (it != parent.end()) old = std::move(*it);
    parent[last] = value;
  } else if (last == "-") {
    target = child_pointer(pointer.substr(0, pointer.size() - 2), parent.size());
    parent.push_back(value);
  } else {
    const std::optional<std::size_t> index = array_index(last);
    if (!index || *index >= parent.size()) {
      fail(pointer, "array index " + last + " out of range (the array has " +
                        std::to_string(parent.size()) + R"( elements; "-" appends))");
    }
    old = std::move(parent[*index]);
    parent[*index] = value;
  }

  const auto saved_origins = run.origins;
  std::erase_if(run.origins, [&](const auto& o) { return pointer_has_prefix(o.first, target); });
  run.origins.emplace_back(target, kOverrideOrigin);
  try {
    resolve_references(run, target, base_dir);
  } catch (const InputError&) {
    run.origins = saved_origins;
    if (parent.is_object()) {
      if (old) {
        parent[last] = std::move(*old);
      } else {
        parent.erase(last);
      }
    } else if (old) {
      parent[*array_index(last)] = std::move(*old);
    } else {
      parent.erase(parent.size() - 1);
    }
    throw;
  }
}

void apply_override(ResolvedRun& run, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw InputError({{kOverrideOrigin, "", value_text(json(assignment)), "must be PATH=VALUE"}});
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  const std::string pointer = override_pointer(path);

  // VALUE is JSON if it parses as JSON, else a string; a number out of double range or a
  // nesting deeper than kMaxJsonDepth is an error, not a string.
  json value;
  std::vector<InputProblem> problems;
  if (std::optional<json> parsed = parse_json_text(text, kOverrideOrigin, problems)) {
    value = std::move(*parsed);
  } else if (problems.front().rule.rfind("malformed JSON", 0) == 0) {
    value = text;
  } else {
    throw InputError({{kOverrideOrigin, pointer, value_text(json(text)), problems.front().rule}});
  }
  // File references in an override are relative to the current directory.
  apply_value(run, pointer, value, std::filesystem::path());
}

}  // namespace egress::io
