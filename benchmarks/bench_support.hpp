#pragma once
// Shared by the plain (non-Google-Benchmark) executables: process CPU time, medians, the machine
// description written into every JSON file, and a log-log gnuplot helper.
#include <sys/utsname.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "hysim/experiments/output_file.hpp"

namespace hysim::bench {

/// CPU time of the whole process: steadier than wall time on a shared machine.
inline double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// {"median", "min", "max"} of a non-empty sample.
inline nlohmann::json stats(const std::vector<double>& v) {
  return {{"median", median(v)}, {"min", *std::min_element(v.begin(), v.end())}, {"max", *std::max_element(v.begin(), v.end())}};
}

inline nlohmann::json machine_json() {
  utsname u{};
  uname(&u);
  return {{"uname", std::string(u.sysname) + " " + u.release + " " + u.machine},
          {"host", u.nodename},
          {"nproc", std::thread::hardware_concurrency()},
          {"note", "shared machine: compare ratios and medians from the same run"}};
}

/// The --out directory, created if it is missing (experiments::prepare_output_directory, the rule
/// of the command line), so that the JSON, data and plots are written rather than silently
/// dropped; exits with code 2 and the message if it cannot.
inline void make_output_directory(const std::string& dir, const char* program) {
  try {
    hysim::experiments::prepare_output_directory("--out", dir);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    std::exit(2);
  }
}

/// Runs gnuplot on `script` if it is installed; false if it is not or it failed.
inline bool run_gnuplot(const std::string& script) {
  return std::system(("command -v gnuplot >/dev/null && gnuplot '" + script + "'").c_str()) == 0;
}

}  // namespace hysim::bench
