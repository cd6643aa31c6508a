// Problem collection, pointer helpers and the object reader (see io/validate.hpp).
#include "io/validate.hpp"

#include <algorithm>
#include <cmath>

#include "io/number.hpp"

namespace egress::io {

using nlohmann::json;

// ---------------------------------------------------------------- problems and pointers

void Problems::add(std::string pointer, std::string value, std::string rule) {
  items_.push_back({std::move(pointer), std::move(value), std::move(rule)});
}

void Problems::add(std::string pointer, const json* value, std::string rule) {
  add(std::move(pointer), value ? value_text(*value) : std::string(), std::move(rule));
}

namespace {

/// Appends the compact JSON text of v to out, stopping soon after out passes `limit`
/// characters: a huge or deeply nested value costs no more than its first characters (each
/// nesting level writes one, so the recursion is at most `limit` deep).
void dump_prefix(const json& v, std::string& out, std::size_t limit) {
  if (out.size() > limit) return;
  if (v.is_array()) {
    out += '[';
    bool first = true;
    for (const json& e : v) {
      if (out.size() > limit) return;
      if (!first) out += ',';
      first = false;
      dump_prefix(e, out, limit);
    }
    out += ']';
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (out.size() > limit) return;
      if (!first) out += ',';
      first = false;
      out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace);
      out += ':';
      dump_prefix(it.value(), out, limit);
    }
    out += '}';
  } else if (v.is_string() && v.get_ref<const std::string&>().size() > limit) {
    out += json(v.get_ref<const std::string&>().substr(0, limit))
               .dump(-1, ' ', false, json::error_handler_t::replace);
  } else {
    // Invalid UTF-8 (a command-line string) is replaced, not thrown on.
    out += v.dump(-1, ' ', false, json::error_handler_t::replace);
  }
}

}  // namespace

std::string value_text(const json& value) {
  constexpr std::size_t kMax = 60;
  std::string text;
  dump_prefix(value, text, kMax);
  if (text.size() > kMax) {
    std::size_t cut = kMax - 3;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // UTF-8
    text = text.substr(0, cut) + "...";
  }
  return text;
}

std::string child_pointer(const std::string& pointer, std::string_view key) {
  std::string p;
  p.reserve(pointer.size() + key.size() + 1);
  p += pointer;
  p += '/';
  for (char c : key) {
    switch (c) {
      case '~':
        p += "~0";
        break;
      case '/':
        p += "~1";
        break;
      default:
        p += c;
    }
  }
  return p;
}

std::string child_pointer(const std::string& pointer, std::size_t index) {
  return pointer + '/' + std::to_string(index);
}

bool pointer_has_prefix(std::string_view pointer, std::string_view prefix) {
  if (pointer.size() < prefix.size() || pointer.substr(0, prefix.size()) != prefix) return false;
  return pointer.size() == prefix.size() || pointer[prefix.size()] == '/';
}

std::pair<std::string, std::string> locate(const Origins& origins, const std::string& pointer) {
  const std::pair<std::string, std::string>* best = nullptr;
  for (const auto& origin : origins) {
    if (pointer_has_prefix(pointer, origin.first) &&
        (best == nullptr || origin.first.size() >= best->first.size())) {
      best = &origin;
    }
  }
  if (best == nullptr) return {"<input>", pointer};
  if (best->second == kOverrideOrigin) return {best->second, pointer};
  return {best->second, pointer.substr(best->first.size())};
}

InputError to_input_error(const Problems& problems, const Origins& origins) {
  std::vector<InputProblem> out;
  out.reserve(problems.size());
  for (const DocProblem& p : problems.items()) {
    auto [file, inner] = locate(origins, p.pointer);
    out.push_back({std::move(file), std::move(inner), p.value, p.rule});
  }
  return InputError(std::move(out));
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string nearest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

/// RFC 6901 tokens of a pointer; nullopt (with `error`) if malformed.
std::optional<std::vector<std::string>> pointer_tokens(const std::string& pointer,
                                                       std::string& error) {
  if (pointer.empty() || pointer.front() != '/') {
    error = R"(must be a JSON Pointer starting with "/")";
    return std::nullopt;
  }
  std::vector<std::string> tokens;
  std::string token;
  for (std::size_t i = 1; i <= pointer.size(); ++i) {
    if (i == pointer.size() || pointer[i] == '/') {
      tokens.push_back(std::move(token));
      token.clear();
    } else if (pointer[i] == '~') {
      const char next = i + 1 < pointer.size() ? pointer[i + 1] : '\0';
      if (next != '0' && next != '1') {
        error = R"(bad escape in JSON Pointer: "~" must be followed by 0 or 1)";
        return std::nullopt;
      }
      token += next == '0' ? '~' : '/';
      ++i;
    } else {
      token += pointer[i];
    }
  }
  return tokens;
}

std::optional<std::size_t> array_index(const std::string& token) {
  if (token.empty() || token.size() > 9 || (token.size() > 1 && token[0] == '0')) {
    return std::nullopt;
  }
  if (!std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  return std::stoul(token);
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string best = nearest(word, candidates);
  if (best.empty()) return "";
  if (edit_distance(word, best) <= std::max<std::size_t>(2, word.size() / 3))
    return "; did you mean \"" + best + "\"?";
  std::string all = "; valid keys: ";
  for (std::size_t i = 0; i < candidates.size(); ++i) all += (i ? ", " : "") + candidates[i];
  return all;
}

// ---------------------------------------------------------------- ranges

bool Range::contains(double x) const {
  const bool lo_ok = lo_open ? x > lo : x >= lo;
  const bool hi_ok = hi_open ? x < hi : x <= hi;
  return lo_ok && hi_ok;
}

std::string Range::rule() const {
  const bool lo_inf = std::isinf(lo);
  const bool hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "must be a number";
  if (hi_inf) return std::string(lo_open ? "must be > " : "must be >= ") + format_double(lo);
  if (lo_inf) return std::string(hi_open ? "must be < " : "must be <= ") + format_double(hi);
  return std::string("must be in ") + (lo_open ? "(" : "[") + format_double(lo) + ", " +
         format_double(hi) + (hi_open ? ")" : "]");
}

std::string IntRange::rule() const {
  constexpr long long kMin = std::numeric_limits<int>::min();
  constexpr long long kMax = std::numeric_limits<int>::max();
  if (lo <= kMin && hi >= kMax) return "must be an integer";
  if (hi >= kMax) return "must be an integer >= " + std::to_string(lo);
  if (lo <= kMin) return "must be an integer <= " + std::to_string(hi);
  return "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

// ---------------------------------------------------------------- bare values

namespace {

std::string type_rule(const char* wanted, const json& v) {
  return std::string("must be ") + wanted + " (is " + v.type_name() + ")";
}

}  // namespace

std::optional<double> read_number(const json& v, const std::string& pointer, Problems& problems,
                                  const Range& range) {
  if (!v.is_number()) {
    problems.add(pointer, &v, type_rule("a number", v));
    return std::nullopt;
  }
  const double x = v.get<double>();
  if (!std::isfinite(x)) {
    problems.add(pointer, &v, "must be a finite number");
    return std::nullopt;
  }
  if (!range.contains(x)) {
    problems.add(pointer, &v, range.rule());
    return std::nullopt;
  }
  return x;
}

std::optional<long long> read_integer(const json& v, const std::string& pointer, Problems& problems,
                                      const IntRange& range) {
  long long i = 0;
  if (v.is_number_integer() && !v.is_number_unsigned()) {
    i = v.get<long long>();
  } else if (v.is_number_unsigned()) {
    const auto u = v.get<unsigned long long>();
    if (u > static_cast<unsigned long long>(std::numeric_limits<long long>::max())) {
      problems.add(pointer, &v, "must be <= " + std::to_string(range.hi));
      return std::nullopt;
    }
    i = static_cast<long long>(u);
  } else if (v.is_number_float()) {
    // 2e6 or 3.0 (from a generated sweep) are integers; 2.5 is not.
    const double x = v.get<double>();
    if (!std::isfinite(x) || std::trunc(x) != x || std::fabs(x) > 9.0e15) {
      problems.add(pointer, &v, "must be an integer");
      return std::nullopt;
    }
    i = static_cast<long long>(x);
  } else {
    problems.add(pointer, &v, type_rule("an integer", v));
    return std::nullopt;
  }
  if (!range.contains(i)) {
    const bool too_big_for_int = i > range.hi && range.hi >= std::numeric_limits<int>::max();
    problems.add(pointer, &v,
                 too_big_for_int ? "must be <= " + std::to_string(range.hi) : range.rule());
    return std::nullopt;
  }
  return i;
}

// ---------------------------------------------------------------- object reader

ObjectReader::ObjectReader(const json& node, std::string pointer, Problems& problems)
    : pointer_(std::move(pointer)), problems_(&problems) {
  if (node.is_object()) {
    object_ = &node;
    known_.reserve(node.size() + 2);
  } else {
    problems_->add(pointer_, &node, type_rule("an object", node));
    finished_ = true;
  }
}

ObjectReader::~ObjectReader() { finish(); }

void ObjectReader::mark(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
}

void ObjectReader::allow(std::string_view key) { mark(key); }

const json* ObjectReader::find(std::string_view key) {
  mark(key);
  if (object_ == nullptr) return nullptr;
  const auto it = object_->find(key);
  return it == object_->end() ? nullptr : &*it;
}

const json* ObjectReader::require(std::string_view key) {
  const json* v = find(key);
  if (v == nullptr && object_ != nullptr) {
    problems_->add(pointer_to(key), "", "required key missing");
  }
  return v;
}

std::optional<double> ObjectReader::number(std::string_view key, const Range& range) {
  const json* v = require(key);
  if (v == nullptr) return std::nullopt;
  return read_number(*v, pointer_to(key), *problems_, range);
}

std::optional<long long> ObjectReader::integer(std::string_view key, const IntRange& range) {
  const json* v = require(key);
  if (v == nullptr) return std::nullopt;
  return read_integer(*v, pointer_to(key), *problems_, range);
}

std::optional<bool> ObjectReader::boolean(std::string_view key) {
  const json* v = require(key);
  if (v == nullptr) return std::nullopt;
  if (!v->is_boolean()) {
    problems_->add(pointer_to(key), v, type_rule("a boolean", *v));
    return std::nullopt;
  }
  return v->get<bool>();
}

std::optional<std::string> ObjectReader::string(std::string_view key) {
  const json* v = require(key);
  if (v == nullptr) return std::nullopt;
  if (!v->is_string()) {
    problems_->add(pointer_to(key), v, type_rule("a string", *v));
    return std::nullopt;
  }
  return v->get<std::string>();
}

double ObjectReader::number_or(std::string_view key, double fallback, const Range& range) {
  if (find(key) == nullptr) return fallback;
  return number(key, range).value_or(fallback);
}

long long ObjectReader::integer_or(std::string_view key, long long fallback,
                                   const IntRange& range) {
  if (find(key) == nullptr) return fallback;
  return integer(key, range).value_or(fallback);
}

bool ObjectReader::boolean_or(std::string_view key, bool fallback) {
  if (find(key) == nullptr) return fallback;
  return boolean(key).value_or(fallback);
}

std::string ObjectReader::string_or(std::string_view key, std::string fallback) {
  if (find(key) == nullptr) return fallback;
  return string(key).value_or(std::move(fallback));
}

std::string ObjectReader::choice_or(std::string_view key, std::string fallback,
                                    const std::vector<std::string>& choices) {
  if (find(key) == nullptr) return fallback;
  std::optional<std::string> s = string(key);
  if (!s) return fallback;
  if (std::find(choices.begin(), choices.end(), *s) != choices.end()) return *s;
  std::string rule = "must be one of";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    rule += (i == 0 ? " \"" : ", \"") + choices[i] + '"';
  }
  problem(key, std::move(rule));
  return fallback;
}

const json* ObjectReader::array(std::string_view key, std::size_t min_size) {
  const json* v = require(key);
  if (v == nullptr) return nullptr;
  if (!v->is_array()) {
    problems_->add(pointer_to(key), v, type_rule("an array", *v));
    return nullptr;
  }
  if (v->size() < min_size) {
    problems_->add(pointer_to(key), v,
                   "must have at least " + std::to_string(min_size) +
                       (min_size == 1 ? " element" : " elements"));
    return nullptr;
  }
  return v;
}

void ObjectReader::problem(std::string_view key, std::string rule) {
  problems_->add(pointer_to(key), find(key), std::move(rule));
}

void ObjectReader::problem_here(std::string rule) { problems_->add(pointer_, "", std::move(rule)); }

void ObjectReader::finish() {
  if (finished_) return;
  finished_ = true;
  for (const char* meta : {"description", "source"}) {
    const json* v = find(meta);
    if (v != nullptr && !v->is_string()) {
      problems_->add(pointer_to(meta), v, type_rule("a string", *v));
    }
  }
  for (auto it = object_->begin(); it != object_->end(); ++it) {
    if (std::find(known_.begin(), known_.end(), it.key()) != known_.end()) continue;
    problems_->add(pointer_to(it.key()), &it.value(),
                   "unknown key" + did_you_mean(it.key(), known_));
  }
}

}  // namespace egress::io
