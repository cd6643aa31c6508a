// The study journal, DIR/journal.csv: every finished run appended and flushed as it completes.
//
// A plain CSV file (pandas.read_csv reads it without options): the summary.csv header plus
// wall_time_s, then one record per finished run, in completion order, with the summary.csv fields
// of the run and its wall time. A kill -9 can leave a torn last record (no final newline):
// readers ignore it and a resumed study truncates it. What --resume checks, the study's identity
// "egress-study journal v1 design_hash=H expanded_hash=H shard=K/N", is in DIR/journal.key,
// written before the journal. A journal of the former layout, that line as its first line after
// "# ", is still read (and resumed).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "study/csv.hpp"

namespace egress::study {

/// The identity of the study a journal belongs to.
struct JournalKey {
  std::string design_hash;
  std::string expanded_hash;
  int shard_index = 1, shard_count = 1;
};

/// "egress-study journal v1 design_hash=... expanded_hash=... shard=K/N".
std::string journal_key_line(const JournalKey& key);

/// Where the key of the journal at `journal` is kept: journal.key beside it.
std::filesystem::path journal_key_path(const std::filesystem::path& journal);

/// Appends records to a journal; each write is flushed to the operating system before it
/// returns (a kill -9 loses nothing written). Not thread-safe: the caller serialises writes.
class JournalWriter {
 public:
  /// Writes the key file (journal_key_path), then creates (or truncates) `path` with the column
  /// header.
  JournalWriter(const std::filesystem::path& path, const JournalKey& key,
                const std::vector<std::string>& columns);
  /// Opens an existing journal for appending, first truncating it to `size` bytes (drops a
  /// torn last record).
  JournalWriter(const std::filesystem::path& path, std::uint64_t size);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  /// Appends one record and flushes; std::runtime_error if the write fails.
  void write(const std::vector<std::string>& fields);

 private:
  void put(const std::string& text);
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
};

/// Reads a journal record by record.
class JournalReader {
 public:
  /// Opens `path` and reads the column header, and the key from journal_key_path (or from the
  /// first line of a journal of the former layout; empty if neither has one); std::runtime_error
  /// if the file cannot be opened or has no complete header.
  explicit JournalReader(const std::filesystem::path& path);

  const std::string& key_line() const { return key_line_; }
  const std::vector<std::string>& columns() const { return columns_; }

  /// Next complete record (false at the end; a torn last record is skipped, see torn()).
  /// A complete record with the wrong number of fields: std::runtime_error naming its line.
  bool next(std::vector<std::string>& fields);
  bool torn() const { return csv_.torn(); }
  /// Bytes up to the end of the last complete record.
  std::uint64_t complete_end() const { return csv_.complete_end(); }

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  CsvReader csv_;
  std::string key_line_;
  std::vector<std::string> columns_;
  long record_ = 1;  // the line number of the last record read
};

/// The value of "name=" in a key line ("" if absent), for messages.
std::string key_value(const std::string& key_line, const std::string& name);

}  // namespace egress::study
