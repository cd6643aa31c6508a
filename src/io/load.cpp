// File reading, reference resolution with origins, parse_run and load_run.
#include "egress/io/load.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <optional>

#include "io/readers.hpp"
#include "io/validate.hpp"

namespace egress::io {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string label_of(const fs::path& path) { return path.lexically_normal().generic_string(); }

/// 1-based line and column of nlohmann's parse_error::byte (the last character read).
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t byte) {
  const std::size_t pos = std::min(byte == 0 ? 0 : byte - 1, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < pos; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, pos - line_start + 1};
}

/// nlohmann's message without its "[json.exception.parse_error.101] parse error at ...: " head.
std::string parse_detail(const std::string& what) {
  const std::size_t head = what.find("parse error");
  if (head == std::string::npos) return what;
  const std::size_t colon = what.find(": ", head);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

/// Builds the document from nlohmann's SAX events (as its DOM parser does) and keeps the JSON
/// Pointer of the value being read, so that a number out of double range or a nesting deeper
/// than kMaxJsonDepth is reported at its place instead of as an exception without one.
class CheckedDomBuilder {
 public:
  explicit CheckedDomBuilder(json& root) : root_(root) {}

  bool null() { return value(nullptr); }
  bool boolean(bool b) { return value(b); }
  bool number_integer(json::number_integer_t i) { return value(i); }
  bool number_unsigned(json::number_unsigned_t u) { return value(u); }
  bool number_float(json::number_float_t f, const std::string&) { return value(f); }
  bool string(std::string& s) { return value(std::move(s)); }
  bool binary(json::binary_t& b) { return value(std::move(b)); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool key(std::string& k) {
    frames_.back().token = k;
    element_ = &(*frames_.back().node)[k];
    return true;
  }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool parse_error(std::size_t byte, const std::string& token,
                   const nlohmann::detail::exception& e) {
    error_byte_ = byte;
    error_token_ = token;
    error_id_ = e.id;
    error_what_ = e.what();
    return false;
  }

  /// Pointer of the value being read (the next element of an array, the current key's value).
  std::string pointer() const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      if (f.node->is_array()) {
        // The top frame's next element; an outer frame's last (the one being read).
        const std::size_t size = f.node->size();
        p = child_pointer(p, i + 1 == frames_.size() || size == 0 ? size : size - 1);
      } else {
        p = child_pointer(p, f.token);
      }
    }
    return p;
  }

  bool too_deep = false;
  std::string too_deep_pointer;
  std::size_t error_byte_ = 0;
  std::string error_token_, error_what_;
  int error_id_ = 0;

 private:
  struct Frame {
    json* node;
    std::string token;  ///< current key of an object
  };

  template <typename Value>
  json* place(Value&& v) {
    if (frames_.empty()) {
      root_ = json(std::forward<Value>(v));
      return &root_;
    }
    json& top = *frames_.back().node;
    if (top.is_array()) {
      top.emplace_back(std::forward<Value>(v));
      return &top.back();
    }
    *element_ = json(std::forward<Value>(v));
    return element_;
  }
  template <typename Value>
  bool value(Value&& v) {
    place(std::forward<Value>(v));
    return true;
  }
  bool open(json&& container) {
    if (frames_.size() >= kMaxJsonDepth) {
      too_deep = true;
      too_deep_pointer = pointer();
      return false;
    }
    json* node = place(std::move(container));
    frames_.push_back({node, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }

  json& root_;
  json* element_ = nullptr;
  std::vector<Frame> frames_;
};

/// Reads and parses a file. On failure appends a problem: against `reference` (the place that
/// names the file) if given, else against the file itself.
std::optional<json> parse_file(const fs::path& path, const std::string& label,
                               const InputProblem* reference, std::vector<InputProblem>& problems) {
  auto fail = [&](const std::string& rule) {
    if (reference != nullptr) {
      problems.push_back(
          {reference->file, reference->json_path, reference->value, rule + ": " + label});
    } else {
      problems.push_back({label, "", "", rule});
    }
  };
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    fail("file not found");
    return std::nullopt;
  }
  if (fs::is_directory(path, ec)) {
    fail("is a directory, not a file");
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    fail("cannot open file");
    return std::nullopt;
  }
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return parse_json_text(text, label, problems);
}

enum class SlotKind { vehicle, bank, driver, soil };

/// Inlines file references of a run document, recording origins and problems.
class Resolver {
 public:
  Resolver(ResolvedRun& run, std::string only_under)
      : run_(run), only_under_(std::move(only_under)) {}

  void run_slots(const fs::path& base_dir) {
    if (!run_.doc.is_object()) return;
    for (auto [key, kind] :
         {std::pair{"vehicle", SlotKind::vehicle}, std::pair{"bank", SlotKind::bank},
          std::pair{"driver", SlotKind::driver}}) {
      const auto it = run_.doc.find(key);
      if (it != run_.doc.end()) slot(*it, kind, std::string("/") + key, base_dir);
    }
  }

  std::vector<InputProblem>& problems() { return problems_; }

 private:
  /// A place where an object of `kind` is expected: a string there is a file path.
  void slot(json& node, SlotKind kind, const std::string& pointer, const fs::path& base_dir) {
    fs::path children_base = base_dir;
    if (node.is_string() && pointer_has_prefix(pointer, only_under_)) {
      const fs::path path = base_dir / node.get<std::string>();
      const std::string label = label_of(path);
      auto [file, inner] = locate(run_.origins, pointer);
      const InputProblem reference{std::move(file), std::move(inner), value_text(node), ""};
      std::optional<json> content = parse_file(path, label, &reference, problems_);
      if (!content) return;
      std::erase_if(run_.origins,
                    [&](const auto& origin) { return pointer_has_prefix(origin.first, pointer); });
      run_.origins.emplace_back(pointer, label);
      node = std::move(*content);
      children_base = path.parent_path();
    }
    if (kind == SlotKind::bank) bank_soils(node, pointer, children_base);
  }

  void bank_soils(json& bank, const std::string& pointer, const fs::path& base_dir) {
    if (!bank.is_object()) return;
    const auto zones = bank.find("soil_zones");
    if (zones == bank.end() || !zones->is_array()) return;
    const std::string zones_pointer = pointer + "/soil_zones";
    for (std::size_t i = 0; i < zones->size(); ++i) {
      json& zone = (*zones)[i];
      if (!zone.is_object()) continue;
      const auto soil = zone.find("soil");
      if (soil != zone.end()) {
        slot(*soil, SlotKind::soil, child_pointer(zones_pointer, i) + "/soil", base_dir);
      }
    }
  }

  ResolvedRun& run_;
  std::string only_under_;
  std::vector<InputProblem> problems_;
};

}  // namespace

std::optional<json> parse_json_text(const std::string& text, const std::string& label,
                                    std::vector<InputProblem>& problems) {
  json doc;
  CheckedDomBuilder builder(doc);
  if (json::sax_parse(text, &builder)) return doc;
  if (builder.too_deep) {
    problems.push_back({label, builder.too_deep_pointer, "",
                        "nested deeper than " + std::to_string(kMaxJsonDepth) +
                            " arrays or objects (no input format needs more than 10)"});
    return std::nullopt;
  }
  const auto [line, column] = line_column(text, builder.error_byte_);
  const std::string where = "line " + std::to_string(line) + ", column " + std::to_string(column);
  if (builder.error_id_ == 406) {  // out_of_range: a number beyond the range of a double
    problems.push_back(
        {label, builder.pointer(), builder.error_token_,
         "number out of the range of a double (magnitude above 1.8e308) at " + where});
    return std::nullopt;
  }
  problems.push_back(
      {label, "", "", "malformed JSON at " + where + ": " + parse_detail(builder.error_what_)});
  return std::nullopt;
}

json read_json_file(const fs::path& path, const std::string& label) {
  std::vector<InputProblem> problems;
  std::optional<json> doc = parse_file(path, label, nullptr, problems);
  if (!doc) throw InputError(std::move(problems));
  return std::move(*doc);
}

void resolve_references(ResolvedRun& run, const std::string& pointer, const fs::path& base_dir) {
  Resolver resolver(run, pointer);
  resolver.run_slots(base_dir);
  if (!resolver.problems().empty()) throw InputError(std::move(resolver.problems()));
}

ResolvedRun resolve_run_document(json doc, const fs::path& run_file) {
  ResolvedRun run;
  run.doc = std::move(doc);
  run.run_file = run_file;
  run.origins.emplace_back("", label_of(run_file));
  resolve_references(run, "", run_file.parent_path());
  return run;
}

ResolvedRun resolve_run_file(const fs::path& run_file) {
  return resolve_run_document(read_json_file(run_file, label_of(run_file)), run_file);
}

RunInputs parse_run(const ResolvedRun& run) {
  Problems problems;
  RunInputs inputs = read_run(run.doc, problems);
  if (!problems.empty()) throw to_input_error(problems, run.origins);
  return inputs;
}

ResolvedRun resolve_run_file(const fs::path& run_file, const std::vector<std::string>& overrides) {
  ResolvedRun run = resolve_run_file(run_file);
  std::vector<InputProblem> problems;
  for (const std::string& assignment : overrides) {
    try {
      apply_override(run, assignment);
    } catch (const InputError& e) {
      problems.insert(problems.end(), e.problems().begin(), e.problems().end());
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return run;
}

RunInputs load_run(const fs::path& run_file, const std::vector<std::string>& overrides) {
  return parse_run(resolve_run_file(run_file, overrides));
}

}  // namespace egress::io
