// RFC 4180 fields and records (see egress/study/csv.hpp).
#include "egress/study/csv.hpp"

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
  fields.clear();
  std::streambuf* buf = in_.rdbuf();
  using traits = std::streambuf::traits_type;
  std::string field;
  bool quoted = false;    // inside a quoted field
  bool any = false;       // read at least one character of this record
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

}  // namespace egress::study
