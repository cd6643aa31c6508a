// CSV text for study outputs: RFC 4180 fields and a streaming record reader.
//
// Writing: a field is quoted when it contains a comma, a double quote, CR or LF; quotes inside
// are doubled. Records end with "\n". Reading accepts what writing produces (and "\r\n"), so
// that read_record then append_record gives back the same bytes.
#pragma once

#include <cstdint>
#include <istream>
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

/// Reads RFC 4180 records one at a time from a stream, keeping the byte offset of the end of
/// the last complete record (what a torn journal is truncated to).
class CsvReader {
 public:
  explicit CsvReader(std::istream& in, std::uint64_t start_offset = 0)
      : in_(in), offset_(start_offset), complete_end_(start_offset) {}

  /// Next record into `fields`. Returns false at the end of the stream; a last record that is
  /// not terminated by a newline (outside quotes) is torn: not returned, and torn() is true.
  bool next(std::vector<std::string>& fields);

  bool torn() const { return torn_; }
  /// Offset just past the last complete record returned.
  std::uint64_t complete_end() const { return complete_end_; }

 private:
  std::istream& in_;
  std::uint64_t offset_;
  std::uint64_t complete_end_;
  bool torn_ = false;
};

}  // namespace egress::study
