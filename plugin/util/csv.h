#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace accattack {

// CSV as RFC 4180 writes it, for every CSV file acc-attack writes (trajectories.csv,
// vehicles.csv, results.csv, roc.csv, samples.csv, evaluations.csv) and reads back.

// Appends `field` to `line` as one field: as it is, or, when it holds a comma, a double quote,
// a carriage return or a line feed, between double quotes with each quote doubled. Ids from
// the user's files (vehicle, attack, detector ids) may hold any of these.
void AppendCsvField(std::string& line, std::string_view field);
// The same as a string.
std::string CsvField(std::string_view field);

// Reads the records of a CSV file one at a time; a quoted field may hold commas, doubled
// quotes and line breaks, so one record may span several lines.
class CsvReader {
 public:
  // `file` names the input in messages.
  CsvReader(std::istream& in, std::filesystem::path file);
  // The next record's fields into `cells`; false at the end of the input. A CR before a line
  // break outside quotes is dropped. Throws InvalidInput "<file>:<line>: unterminated quoted
  // field" when the input ends inside quotes.
  bool Next(std::vector<std::string>& cells);
  // Line on which the last record read starts (1-based).
  long line() const { return record_line_; }

 private:
  std::istream& in_;
  std::filesystem::path file_;
  std::string buf_;
  long lines_read_ = 0;
  long record_line_ = 0;
};

}  // namespace accattack
