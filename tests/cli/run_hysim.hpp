#pragma once
// Runs the built `hysim` from a test and hands back its exit code, stdout and stderr: shared by the
// CLI tests (tests/cli/*_test.cpp) and the design CLI test (tests/lmi/lmi_design_cli_test.cpp).
//
//   const Run run = run_hysim({"observe", "beam", "--t-end", "0.1", "--json"});
//   REQUIRE(run.exit_code == 0);
//   const nlohmann::json out = nlohmann::json::parse(run.out);
//
// No shell is involved (the arguments go to execve as they are). Every run has a hang guard: a
// deadline far beyond any run of the suite (under the sanitizers included) at which the process
// group is killed; it only keeps a hang from stalling the suite, and a run that reaches it fails
// (timed_out, exit code -1). It is not a measure of speed.
#include <catch2/catch.hpp>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hysim/core/types.hpp"

extern char** environ;

namespace hysim::test {

struct Run {
  int exit_code = -1;      ///< -1: killed by a signal (the trigger's, or the hang guard's SIGKILL)
  bool timed_out = false;  ///< the hang guard fired
  bool signalled = false;  ///< the trigger held and its signal was sent
  std::string out, err;
};

// When to interrupt a run: once `ready()` holds (polled every 10 ms), the process group gets
// `signal_number`.
struct SignalTrigger {
  std::function<bool()> ready;
  int signal_number = SIGTERM;
};

// Environment variables to set (or, with an empty value, to remove) for the run; the rest of the
// test's environment is passed on.
using EnvironmentChanges = std::map<std::string, std::string>;

inline std::string hysim_binary() { return std::string(HYSIM_BINARY_DIR) + "/apps/hysim"; }

// Runs build/apps/hysim with exactly these arguments.
inline Run run_hysim(const std::vector<std::string>& arguments, const SignalTrigger& trigger = {},
                     const EnvironmentChanges& environment = {}) {
  constexpr double hang_guard_s = 300.0;
  const std::string binary = hysim_binary();
  // argv and envp are built here, before fork: the child only calls async-signal-safe functions
  // (the test process may have threads, e.g. a FifoReader).
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    if (!environment.contains(name)) env_strings.push_back(entry);
  }
  for (const auto& [name, value] : environment)
    if (!value.empty()) env_strings.push_back(name + "=" + value);
  std::vector<char*> envp;
  for (std::string& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> arg_strings = arguments;
  std::string binary_copy = binary;
  std::vector<char*> argv{binary_copy.data()};
  for (std::string& a : arg_strings) argv.push_back(a.data());
  argv.push_back(nullptr);

  int out_pipe[2], err_pipe[2];
  REQUIRE(::pipe(out_pipe) == 0);
  REQUIRE(::pipe(err_pipe) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::setpgid(0, 0);
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    ::execve(binary.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: the trigger may fire before the child has run setpgid itself
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  Run run;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(hang_guard_s);
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  char buffer[4096];
  while (open_fds > 0) {
    if (trigger.ready && !run.signalled && trigger.ready()) {
      run.signalled = true;
      ::kill(-pid, trigger.signal_number);
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0 && !run.timed_out) {
      run.timed_out = true;
      ::kill(-pid, SIGKILL);
    }
    int wait_ms = run.timed_out ? 10000 : static_cast<int>(left);
    if (trigger.ready && !run.signalled) wait_ms = std::min(wait_ms, 10);
    if (::poll(fds, 2, wait_ms) <= 0) {
      if (run.timed_out) break;
      continue;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP))) continue;
      const ssize_t n = ::read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        (k == 0 ? run.out : run.err).append(buffer, static_cast<std::size_t>(n));
      } else {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int status = 0;
  ::waitpid(pid, &status, 0);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

// "hysim 'a' 'b' ...", for INFO messages.
inline std::string show(const std::vector<std::string>& arguments) {
  std::string text = "hysim";
  for (const std::string& a : arguments) text += " '" + a + "'";
  return text;
}

// A fresh, empty directory for one case's output files (each case names its own).
inline std::filesystem::path scratch_directory(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(HYSIM_BINARY_DIR) / "tests" / "cli_scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::vector<std::string> directory_entries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  return names;
}

inline std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A run that must succeed: exit code 0, no hang, else the test fails showing its output.
inline Run run_ok(const std::vector<std::string>& arguments) {
  const Run run = run_hysim(arguments);
  INFO(show(arguments) << "\nstdout: " << run.out << "\nstderr: " << run.err);
  REQUIRE_FALSE(run.timed_out);
  REQUIRE(run.exit_code == 0);
  return run;
}

// The JSON object a successful run with --json added prints (the test fails if it is not one).
inline nlohmann::json run_json(std::vector<std::string> arguments) {
  arguments.push_back("--json");
  const Run run = run_ok(arguments);
  INFO(show(arguments) << "\nstdout: " << run.out);
  const nlohmann::json j = nlohmann::json::parse(run.out, nullptr, /*allow_exceptions=*/false);
  REQUIRE_FALSE(j.is_discarded());
  return j;
}

// The number that follows `marker` in `text` (the test fails if `marker` is not there).
inline double number_after(const std::string& text, const std::string& marker) {
  const std::size_t at = text.find(marker);
  INFO("'" << marker << "' in:\n" << text);
  REQUIRE(at != std::string::npos);
  return std::stod(text.substr(at + marker.size()));
}

// Whether the file at p starts with the PNG signature (a plot was written, not an empty file).
inline bool is_png(const std::filesystem::path& p) {
  const std::string bytes = file_text(p);
  return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0;
}

inline constexpr double eps = std::numeric_limits<double>::epsilon();

// A matrix printed as JSON rows ([[a, b], [c, d]]), and a vector printed as a JSON array.
inline Matrix matrix_from_json(const nlohmann::json& j) {
  Matrix M(static_cast<int>(j.size()), static_cast<int>(j.at(0).size()));
  for (int i = 0; i < M.rows(); ++i)
    for (int k = 0; k < M.cols(); ++k) M(i, k) = j.at(i).at(k).get<double>();
  return M;
}
inline Matrix column_from_json(const nlohmann::json& j) {
  Matrix v(static_cast<int>(j.size()), 1);
  for (int i = 0; i < v.rows(); ++i) v(i, 0) = j.at(i).get<double>();
  return v;
}

}  // namespace hysim::test
