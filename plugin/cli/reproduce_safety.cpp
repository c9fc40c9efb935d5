#include "cli/reproduce_safety.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <iostream>
#include <sstream>

#include "cli/reproduce_mitigation.h"  // RunInMemory
#include "io/experiment.h"
#include "util/error.h"

namespace accattack::cli {

namespace {

// "v1 brakes at 8 m/s² from 150 s to 10 m/s".
std::string DescribeProbe(const ProbeSpec& p) {
  std::ostringstream s;
  const VehicleSelector& sel = p.select;
  for (size_t i = 0; i < sel.vehicles.size(); ++i) s << (i ? " " : "") << sel.vehicles[i];
  if (!sel.vtype.empty()) s << "vType " << sel.vtype;
  if (sel.share) s << "a share " << *sel.share << " of the vehicles";
  s << " brakes at " << p.decel_mps2 << " m/s² from " << p.at_s << " s to " << p.until_mps << " m/s";
  return s.str();
}

// Writes all of `text` to `fd` (the child's end of the pipe).
void WriteAll(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

// One run kept in memory, in a forked child that sends its summary back through a pipe: SUMO
// 1.15's SSM device keeps state between two simulations of one process (libsumo), and the
// second run with <safety> in a process fails to write its ssm.xml (measured: "Could not build
// output file", or an empty file), so every run with it gets a process of its own.
nlohmann::ordered_json RunForked(const Experiment& exp, const std::string& command_line) {
  int fds[2];
  if (::pipe(fds) != 0) throw SimulationError("reproduce: pipe failed");
  std::cout.flush();
  const pid_t pid = ::fork();
  if (pid < 0) throw SimulationError("reproduce: fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    int code = 0;
    std::string out;
    try {
      out = RunInMemory(exp, command_line).dump();
    } catch (const std::exception& e) {
      out = std::string("!") + e.what();
      code = 1;
    }
    WriteAll(fds[1], out);
    ::close(fds[1]);
    ::_exit(code);
  }
  ::close(fds[1]);
  std::string text;
  char buf[65536];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    text.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (!text.empty() && text.front() == '!') throw SimulationError(text.substr(1));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || text.empty()) {
    throw SimulationError("reproduce: the run's process ended without a summary");
  }
  return nlohmann::ordered_json::parse(text);
}

}  // namespace

std::vector<SafetyCase> RunSafetyCases(const std::filesystem::path& experiment,
                                       const std::vector<std::filesystem::path>& cases,
                                       const std::string& command_line, std::string& probe) {
  // Load every run's experiment first: bad input stops before any run.
  std::vector<Experiment> exps;
  std::vector<SafetyCase> out;
  for (const auto& c : cases) {
    for (const bool with_probe : {false, true}) {
      Experiment exp = LoadExperiment(experiment, c);
      if (!exp.safety || exp.probes.size() != 1) {
        throw InvalidInput(experiment.string() + ": reproduce's safety section needs a <safety> "
                           "element and exactly one <probe> (it has " +
                           std::to_string(exp.probes.size()) + ")");
      }
      SafetyCase sc;
      sc.name = c.stem().string();
      sc.brake_at_s = exp.probes.front().at_s;
      probe = DescribeProbe(exp.probes.front());
      sc.probe = with_probe ? "brake" : "none";
      if (!with_probe) exp.probes.clear();
      exps.push_back(std::move(exp));
      out.push_back(std::move(sc));
    }
  }
  for (size_t i = 0; i < exps.size(); ++i) {
    out[i].summary = RunForked(exps[i], command_line);
    std::cout << "ran " << out[i].name << " with probe " << out[i].probe << "\n";
  }
  return out;
}

}  // namespace accattack::cli
