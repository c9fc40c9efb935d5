#include "io/out_dir.h"

#include <climits>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <pwd.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "io/experiment.h"
#include "io/run_dir.h"
#include "util/error.h"
#include "util/version.h"

namespace accattack {

namespace fs = std::filesystem;

namespace {

constexpr OutKind kAllKinds[] = {OutKind::kRun, OutKind::kSweep, OutKind::kDataset,
                                 OutKind::kReport, OutKind::kOptimize, OutKind::kRoc,
                                 OutKind::kFigures, OutKind::kSynthesize};

// A path for a message: very long ones are cut (the user knows what they typed).
std::string Shown(const fs::path& p) {
  const std::string s = p.string();
  if (s.size() <= 160) return "'" + s + "'";
  return "'" + s.substr(0, 80) + "..." + s.substr(s.size() - 40) + "' (" +
         std::to_string(s.size()) + " characters)";
}

std::string Article(OutKind kind) {
  return kind == OutKind::kOptimize ? "an optimize" : std::string("a ") + ToString(kind);
}

// True if `inner` is `outer` or lies below it (both absolute and normal).
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // the empty last element of "a/b/"
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

fs::path Canonical(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  if (ec) c = fs::absolute(p, ec).lexically_normal();
  return c;
}

// "DIR/", ".", "..", "a/./b", "a/../b": a path whose folder is not simply its last name.
bool HasDotParts(const fs::path& p) {
  if (p.filename().empty()) return true;
  for (const auto& part : p) {
    if (part == "." || part == "..") return true;
  }
  return false;
}

std::vector<fs::path> HomeFolders() {
  std::vector<fs::path> homes;
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') homes.push_back(Canonical(h));
  if (const passwd* pw = ::getpwuid(::getuid()); pw != nullptr && pw->pw_dir != nullptr) {
    homes.push_back(Canonical(pw->pw_dir));
  }
  return homes;
}

std::string FirstLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

bool IsAccAttackJson(const fs::path& file, const char* tool) {
  std::ifstream in(file);
  if (!in) return false;
  const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return j.is_object() && j.contains("tool") && j["tool"] == tool;
}

bool IsLegacyFigures(const fs::path& dir);
bool IsLegacyReport(const fs::path& dir);

// Folders written before the marker existed (acc-attack 0.x): recognised by their files.
bool LooksLikeLegacy(const fs::path& dir, OutKind kind) {
  std::error_code ec;
  switch (kind) {
    case OutKind::kRun:
      return IsAccAttackJson(dir / "summary.json", "acc-attack");
    case OutKind::kSweep:
    case OutKind::kDataset:  // a dataset is a sweep with its runs kept (+ samples, manifest)
      return fs::is_regular_file(dir / "study-grid.txt", ec) && fs::is_directory(dir / "runs.d", ec);
    case OutKind::kReport:
      return IsLegacyReport(dir);
    case OutKind::kOptimize:
      return IsAccAttackJson(dir / "optimum.json", "acc-attack optimize") ||
             StartsWith(FirstLine(dir / "evaluations.csv"), "eval,phase,");
    case OutKind::kRoc:
      return StartsWith(FirstLine(dir / "roc.csv"), "detector,attacks,threshold,fpr,tpr");
    case OutKind::kFigures:
      return IsLegacyFigures(dir);
    case OutKind::kSynthesize:  // newer than the marker: never without one
      return false;
  }
  return false;
}

// plot's folder: figures (.png, .svg), their gnuplot scripts and data, roc_<sweep>/ folders.
bool IsLegacyFigures(const fs::path& dir) {
  std::error_code ec;
  bool any = false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const fs::path& p = e.path();
    const std::string ext = p.extension().string();
    const bool figure_file = e.is_regular_file(ec) && (ext == ".png" || ext == ".svg" ||
                                                        ext == ".gp" || ext == ".dat");
    const bool roc_folder = e.is_directory(ec) && StartsWith(p.filename().string(), "roc_") &&
                            LooksLikeLegacy(p, OutKind::kRoc);
    if (!figure_file && !roc_folder) return false;
    any = true;
  }
  return any;
}

// reproduce's folder: report.md, or (stopped before it) only run folders, figures/, detect/.
bool IsLegacyReport(const fs::path& dir) {
  if (StartsWith(FirstLine(dir / "report.md"), "# acc-attack report")) return true;
  std::error_code ec;
  bool any_run = false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool run = e.is_directory(ec) && LooksLikeLegacy(e.path(), OutKind::kRun);
    if (!run && !(e.is_directory(ec) && (name == "figures" || name == "detect"))) return false;
    any_run = any_run || run;
  }
  return any_run;
}

std::optional<OutKind> KindNamed(const std::string& name) {
  for (OutKind k : kAllKinds) {
    if (name == ToString(k)) return k;
  }
  return std::nullopt;
}

// "3 entries: a, b, c" (at most three named).
std::string DescribeContent(const fs::path& dir) {
  std::error_code ec;
  std::vector<std::string> names;
  long n = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (n++ < 3) names.push_back(e.path().filename().string());
  }
  std::string s = std::to_string(n) + (n == 1 ? " entry: " : " entries: ");
  for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s + (n > 3 ? ", ..." : "");
}

std::string TypeName(fs::file_type t) {
  switch (t) {
    case fs::file_type::regular: return "a regular file";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    case fs::file_type::fifo: return "a named pipe";
    case fs::file_type::socket: return "a socket";
    default: return "not a folder";
  }
}

// Throws when the path itself cannot be an output folder: empty, too long, unreadable.
void CheckPathText(const fs::path& out) {
  if (out.empty()) throw InvalidInput("--out is empty: expected a folder");
  const size_t length = out.native().size();
  if (length >= PATH_MAX) {
    throw InvalidInput("--out is " + std::to_string(length) + " characters long; a path has at most " +
                       std::to_string(PATH_MAX - 1) + " (PATH_MAX)");
  }
  for (const auto& part : out) {
    if (part.native().size() > NAME_MAX) {
      throw InvalidInput("--out " + Shown(out) + ": the name " + Shown(part) + " is " +
                         std::to_string(part.native().size()) + " bytes long; a file name has at most " +
                         std::to_string(NAME_MAX));
    }
  }
}

// The refusals no --force overrides (/, the home folder, the inputs) and the current folder.
void CheckPlace(const fs::path& shown, const fs::path& dir, const OutDirRules& rules) {
  const fs::path c = Canonical(dir);
  if (c == c.root_path()) throw InvalidInput("--out " + Shown(shown) + " is the root folder /");
  for (const auto& home : HomeFolders()) {
    if (IsWithin(home, c)) {
      throw InvalidInput("--out " + Shown(shown) + (c == home ? " is" : " holds") +
                         " the home folder " + home.string() + "; use a folder of its own");
    }
  }
  for (const auto& input : rules.inputs) {
    std::error_code exists_ec;
    if (input.empty() || !fs::exists(input, exists_ec)) continue;
    if (IsWithin(Canonical(input), c)) {
      throw InvalidInput("--out " + Shown(shown) + (Canonical(input) == c ? " is" : " holds") +
                         " the input " + input.string() +
                         ": acc-attack never writes over its inputs; use another --out");
    }
  }
  std::error_code ec;
  const fs::path cwd = Canonical(fs::current_path(ec));
  if (!ec && IsWithin(cwd, c) && !rules.force) {
    throw InvalidInput("--out " + Shown(shown) + (c == cwd ? " is" : " holds") +
                       " the current folder; use a folder of its own, or pass --force to write there");
  }
}

// Throws unless the existing folder `dir` is empty or an acc-attack folder of `kind`.
void CheckContent(const fs::path& shown, const fs::path& dir, OutKind kind) {
  std::error_code ec;
  if (fs::is_empty(dir, ec) && !ec) return;
  if (ec) throw InvalidInput("cannot read --out " + Shown(shown) + ": " + ec.message());
  std::optional<OutKind> found = OutKindOf(dir);
  const bool marked = fs::exists(dir / kOutMarkerFile, ec);
  if (!marked && LooksLikeLegacy(dir, kind)) return;
  if (found == kind) return;
  if (found) {
    throw InvalidInput("--out " + Shown(shown) + " holds " + Article(*found) + " folder of acc-attack" +
                       (marked ? " (its .acc-attack marker says so)" : "") + ", not " + Article(kind) +
                       " folder: use another --out");
  }
  throw InvalidInput("--out " + Shown(shown) + " is a folder with content acc-attack did not write (" +
                     DescribeContent(dir) + ") and no " + kOutMarkerFile +
                     " marker; acc-attack writes only into an empty or new folder or one it made: "
                     "use another --out");
}

}  // namespace

const char* ToString(OutKind kind) {
  switch (kind) {
    case OutKind::kRun: return "run";
    case OutKind::kSweep: return "sweep";
    case OutKind::kDataset: return "dataset";
    case OutKind::kReport: return "report";
    case OutKind::kOptimize: return "optimize";
    case OutKind::kRoc: return "roc";
    case OutKind::kFigures: return "figures";
    case OutKind::kSynthesize: return "synthesize";
  }
  return "?";
}

std::optional<OutKind> OutKindOf(const fs::path& dir) {
  std::error_code ec;
  const fs::path marker = dir / kOutMarkerFile;
  if (fs::exists(marker, ec)) {
    std::ifstream in(marker);
    std::string text(4096, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<size_t>(in.gcount()));
    const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || !j.contains("tool") || j["tool"] != "acc-attack" || !j.contains("kind") ||
        !j["kind"].is_string() || !KindNamed(j["kind"].get<std::string>())) {
      throw InvalidInput(marker.string() + ": not an acc-attack marker (expected {\"tool\": "
                         "\"acc-attack\", \"kind\": \"run\"|\"sweep\"|...}); remove the folder or "
                         "use another --out");
    }
    return KindNamed(j["kind"].get<std::string>());
  }
  for (OutKind k : kAllKinds) {
    if (LooksLikeLegacy(dir, k)) return k;
  }
  return std::nullopt;
}

fs::path CheckOutDir(const fs::path& out, OutKind kind, const OutDirRules& rules) {
  CheckPathText(out);
  std::error_code ec;
  fs::path dir = out;
  const fs::file_status link = fs::symlink_status(out, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    throw InvalidInput("cannot use --out " + Shown(out) + ": " + ec.message());
  }
  if (fs::is_symlink(link)) {
    dir = fs::canonical(out, ec);  // followed: the folder it points to is the output
    if (ec) {
      throw InvalidInput("--out " + Shown(out) + " is a symlink to " +
                         fs::read_symlink(out, ec).string() + ", which does not exist");
    }
  } else if (HasDotParts(out)) {
    dir = Canonical(out);  // "DIR/", ".", "a/../b": the folder by its own name, to rename it
  }
  CheckPlace(out, dir, rules);
  const fs::file_status st = fs::status(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    throw InvalidInput("cannot use --out " + Shown(out) + ": " + ec.message());
  }
  if (!fs::exists(st)) return dir;
  if (!fs::is_directory(st)) {
    throw InvalidInput("--out " + Shown(out) + " is " + TypeName(st.type()) +
                       ", not a folder: acc-attack writes folders and never replaces a file; "
                       "use another --out");
  }
  CheckContent(out, dir, kind);
  return dir;
}

void WriteOutMarker(const fs::path& dir, OutKind kind) {
  nlohmann::ordered_json j;
  j["tool"] = "acc-attack";
  j["kind"] = ToString(kind);
  j["version"] = kVersion;
  WriteFileAtomically(dir / kOutMarkerFile, j.dump() + "\n");
}

std::vector<fs::path> ExperimentInputs(const Experiment& exp) {
  std::vector<fs::path> files{exp.file, exp.attacks.file, exp.sumo_config};
  files.insert(files.end(), exp.sumo_additional.begin(), exp.sumo_additional.end());
  return files;
}

fs::path MakeOutDir(const fs::path& out, OutKind kind, const OutDirRules& rules) {
  const fs::path dir = CheckOutDir(out, kind, rules);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InvalidInput("cannot create --out " + Shown(out) + ": " + ec.message());
  if (!fs::exists(dir / kOutMarkerFile, ec)) {
    try {
      WriteOutMarker(dir, kind);
    } catch (const SimulationError& e) {
      throw InvalidInput("cannot write into --out " + Shown(out) + ": " + e.what());
    }
  }
  return dir;
}

}  // namespace accattack
