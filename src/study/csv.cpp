// RFC 4180 fields and records (see study/csv.hpp).
#include "study/csv.hpp"

namespace egress::study {

void append_field(std::string& out, std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
    out.append(field);
    return;
  }
  out += '"';
  for (const char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

void append_record(std::string& out, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) out += ',';
    append_field(out, fields[i]);
  }
  out += '\n';
}

bool CsvReader::next(std::vector<std::string>& fields) {
  if (mode_ == Mode::strict) return next_strict(fields);
  fields.clear();
  std::streambuf* buf = in_.rdbuf();
  using traits = std::streambuf::traits_type;
  std::string field;
  bool quoted = false;  // inside a quoted field
  bool any = false;     // read at least one character of this record
  for (;;) {
    const traits::int_type ci = buf->sbumpc();
    if (traits::eq_int_type(ci, traits::eof())) {
      torn_ = any;  // a record without its final newline (kill -9 while writing)
      return false;
    }
    ++offset_;
    any = true;
    const char c = traits::to_char_type(ci);
    if (quoted) {
      if (c == '"') {
        if (traits::eq_int_type(buf->sgetc(), traits::to_int_type('"'))) {
          buf->sbumpc();
          ++offset_;
          field += '"';
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else if (c == '\r' && traits::eq_int_type(buf->sgetc(), traits::to_int_type('\n'))) {
      // "\r\n" ends the record like "\n": the '\n' comes next
    } else if (c == '\n') {
      fields.push_back(std::move(field));
      complete_end_ = offset_;
      return true;
    } else {
      field += c;
    }
  }
}

bool CsvReader::next_strict(std::vector<std::string>& fields) {
  fields.clear();
  std::streambuf* buf = in_.rdbuf();
  using traits = std::streambuf::traits_type;
  const auto peek = [&] { return buf->sgetc(); };
  const auto is = [&](traits::int_type c, char x) {
    return traits::eq_int_type(c, traits::to_int_type(x));
  };
  const auto eof = [&](traits::int_type c) { return traits::eq_int_type(c, traits::eof()); };
  const auto take = [&] {
    const traits::int_type c = buf->sbumpc();
    if (!eof(c)) ++offset_;
    if (is(c, '\n')) ++line_;
    return c;
  };
  const auto at_line_end = [&] { return is(peek(), '\n') || is(peek(), '\r'); };
  const auto skip_line_end = [&] {
    if (is(take(), '\r') && is(peek(), '\n')) take();
  };
  const auto fail = [](std::size_t line, const std::string& what) {
    throw CsvError("line " + std::to_string(line) + ": " + what);
  };
  if (!started_) {
    started_ = true;
    if (is(peek(), '\xEF')) {
      for (const char c : {'\xEF', '\xBB', '\xBF'}) {
        if (!is(peek(), c)) fail(1, "a damaged byte order mark");
        take();
      }
    }
  }
  while (at_line_end()) skip_line_end();
  if (eof(peek())) return false;
  record_line_ = line_;
  for (;;) {
    std::string field;
    if (is(peek(), '"')) {
      const std::size_t open_line = line_;
      take();
      for (;;) {
        const traits::int_type c = take();
        if (eof(c)) fail(open_line, "unterminated quoted field");
        if (is(c, '"')) {
          if (!is(peek(), '"')) break;
          take();
        }
        field += traits::to_char_type(c);
      }
      if (!eof(peek()) && !is(peek(), ',') && !at_line_end())
        fail(line_, "text after a closing quote");
    } else {
      while (!eof(peek()) && !is(peek(), ',') && !at_line_end()) {
        if (is(peek(), '"')) {
          fail(line_, "a quote in an unquoted field (quote the field and double the quote)");
        }
        field += traits::to_char_type(take());
      }
    }
    fields.push_back(std::move(field));
    if (is(peek(), ',')) {
      take();
      continue;
    }
    if (!eof(peek())) skip_line_end();
    complete_end_ = offset_;
    return true;
  }
}

}  // namespace egress::study
