#pragma once
// Helpers of the study tests: run the CLI, read files, parse results.csv.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace accattack::test {

inline std::filesystem::path StudyData(const std::string& name) {
  return std::filesystem::path(ACC_ATTACK_SOURCE_DIR) / "tests/study/data" / name;
}

// A fresh folder under the build tree's temp area.
inline std::filesystem::path FreshDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("acc-attack-study-test-" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d.parent_path());
  return d;
}

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Cmd {
  int code = -1;
  std::string out;  // stdout and stderr
};

// Runs `args` through the shell with the CLI binary in front (or `prefix` before it).
inline Cmd RunCli(const std::string& args, const std::string& prefix = "") {
  const auto log = std::filesystem::temp_directory_path() / ("acc-attack-study-cmd-" + std::to_string(::getpid()) + ".log");
  const std::string cmd = prefix + (prefix.empty() ? "" : " ") + "'" ACC_ATTACK_BINARY "' " + args + " > '" +
                          log.string() + "' 2>&1";
  const int st = std::system(cmd.c_str());
  Cmd c;
  c.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  c.out = ReadText(log);
  std::filesystem::remove(log);
  return c;
}

// results.csv as rows of cells keyed by the header (simple CSV: quoted cells may hold commas).
inline std::vector<std::map<std::string, std::string>> ReadCsv(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  const auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cur;
    bool quoted = false;
    for (size_t i = 0; i < l.size(); ++i) {
      const char c = l[i];
      if (quoted) {
        if (c == '"' && i + 1 < l.size() && l[i + 1] == '"') {
          cur += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          cur += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        cells.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    cells.push_back(cur);
    return cells;
  };
  while (std::getline(in, line)) {
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    row["#cells"] = std::to_string(cells.size()) + "/" + std::to_string(header.size());
    rows.push_back(row);
  }
  return rows;
}

}  // namespace accattack::test
