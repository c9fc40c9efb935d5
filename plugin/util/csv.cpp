#include "util/csv.h"

#include "util/error.h"

namespace accattack {

void AppendCsvField(std::string& line, std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
    line += field;
    return;
  }
  line += '"';
  for (const char c : field) {
    if (c == '"') line += '"';
    line += c;
  }
  line += '"';
}

std::string CsvField(std::string_view field) {
  std::string out;
  AppendCsvField(out, field);
  return out;
}

CsvReader::CsvReader(std::istream& in, std::filesystem::path file)
    : in_(in), file_(std::move(file)) {}

bool CsvReader::Next(std::vector<std::string>& cells) {
  if (!std::getline(in_, buf_)) return false;
  record_line_ = ++lines_read_;
  // The cells' strings are reused from record to record (no allocation in steady state).
  size_t used = 1;
  if (cells.empty()) cells.emplace_back();
  cells[0].clear();
  bool quoted = false;
  while (true) {
    for (size_t i = 0; i < buf_.size(); ++i) {
      const char c = buf_[i];
      if (quoted) {
        if (c != '"') {
          cells[used - 1] += c;
        } else if (i + 1 < buf_.size() && buf_[i + 1] == '"') {
          cells[used - 1] += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        if (++used > cells.size()) cells.emplace_back();
        cells[used - 1].clear();
      } else if (c != '\r' || i + 1 != buf_.size()) {
        cells[used - 1] += c;
      }
    }
    if (!quoted) {
      cells.resize(used);
      return true;
    }
    // A line break inside quotes belongs to the field.
    if (!std::getline(in_, buf_)) {
      throw InvalidInput(file_.string() + ":" + std::to_string(record_line_) +
                         ": unterminated quoted field");
    }
    ++lines_read_;
    cells[used - 1] += '\n';
  }
}

}  // namespace accattack
