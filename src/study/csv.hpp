// CSV text: RFC 4180 fields and the one record reader of the project (journals, shard
// summaries, list designs' CSV files).
//
// Writing: a field is quoted when it contains a comma, a double quote, CR or LF; quotes inside
// are doubled. Records end with "\n". Reading accepts what writing produces (and "\r\n"), so
// that read_record then append_record gives back the same bytes. The strict mode (files a user
// wrote) also skips a UTF-8 byte order mark and empty lines, accepts a last record without a
// final newline, and rejects malformed quoting with the line (CsvError).
#pragma once

#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace egress::study {

/// Appends one field, quoted only if needed (RFC 4180).
void append_field(std::string& out, std::string_view field);

/// Appends the fields separated by commas and a final "\n".
void append_record(std::string& out, const std::vector<std::string>& fields);

/// One record as a string (append_record to an empty string).
inline std::string csv_line(const std::vector<std::string>& fields) {
  std::string out;
  append_record(out, fields);
  return out;
}

/// Malformed CSV in strict mode: "line N: <what is wrong>".
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads RFC 4180 records one at a time from a stream, keeping the byte offset of the end of
/// the last complete record (what a torn journal is truncated to).
class CsvReader {
 public:
  enum class Mode {
    stream,  ///< what the study writes: a record without its final newline is torn
    strict   ///< a user's file: BOM and empty lines skipped, malformed quoting is a CsvError
  };
  explicit CsvReader(std::istream& in, std::uint64_t start_offset = 0, Mode mode = Mode::stream)
      : in_(in), offset_(start_offset), complete_end_(start_offset), mode_(mode) {}

  /// Next record into `fields`. Returns false at the end of the stream; a last record that is
  /// not terminated by a newline (outside quotes) is torn: not returned, and torn() is true.
  bool next(std::vector<std::string>& fields);

  bool torn() const { return torn_; }
  /// 1-based line of the first character of the last record returned.
  std::size_t line() const { return record_line_; }
  /// Offset just past the last complete record returned.
  std::uint64_t complete_end() const { return complete_end_; }

 private:
  std::istream& in_;
  std::uint64_t offset_;
  std::uint64_t complete_end_;
  bool torn_ = false;
  Mode mode_;
  std::size_t line_ = 1, record_line_ = 0;
  bool started_ = false;
  bool next_strict(std::vector<std::string>& fields);
};

}  // namespace egress::study
