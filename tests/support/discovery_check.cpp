// suite_discovery: ctest runs exactly the test cases Catch2 lists, each once.
//
//   hysim_discovery_check <ctest> <build-dir> <executable> <prefix> [<executable> <prefix> ...]
//
// For each test executable it compares `<executable> --list-test-names-only` with the entries of
// `ctest --show-only=json-v1` that run it: every listed case must have exactly one entry, named
// <prefix><case>, whose filter (Catch2's test spec, with the escapes catch_discover_tests adds)
// is the case's name; and every entry must run a listed case. A name that discovery split,
// swallowed or mangled fails here, as does an executable whose discovery did not run. And a filter
// that matches no case must make the executable fail (catch_main.cpp), so that an entry whose
// case has gone cannot pass. Prints one line per executable: cases listed, ctest entries. Exit 0
// when everything holds, 1 otherwise.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

// Runs a command through the shell and appends its standard output; false if it could not run or
// exited non-zero (its exit status in *status when given, and then a non-zero exit is no failure).
bool capture(const std::string& command, std::string& output, int* status = nullptr) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return false;
  char buffer[65536];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int rc = ::pclose(pipe);
  if (rc == -1) return false;
  if (status != nullptr) {
    *status = rc;
    return true;
  }
  return rc == 0;
}

std::string shell_quote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

// catch_discover_tests escapes ',', '[' and ']' with a backslash in the spec it passes.
std::string unescape_spec(const std::string& spec) {
  std::string name;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    if (spec[i] == '\\' && i + 1 < spec.size()) ++i;
    name += spec[i];
  }
  return name;
}

std::string canonical(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : p.string();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || (argc - 3) % 2 != 0) {
    std::cerr << "usage: hysim_discovery_check <ctest> <build-dir> <executable> <prefix> [<executable> <prefix> ...]\n";
    return 2;
  }
  const std::string ctest = argv[1], build_dir = argv[2];
  std::string listing;
  if (!capture(shell_quote(ctest) + " --test-dir " + shell_quote(build_dir) + " --show-only=json-v1", listing)) {
    std::cerr << "cannot run " << ctest << "\n";
    return 1;
  }
  nlohmann::json tests;
  try {
    tests = nlohmann::json::parse(listing).at("tests");
  } catch (const std::exception& e) {
    std::cerr << "cannot read ctest's --show-only=json-v1 output: " << e.what() << "\n";
    return 1;
  }
  // Entries by executable: (ctest name, the case name its filter selects).
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> entries;
  for (const auto& test : tests) {
    if (!test.contains("command") || test["command"].size() < 2) continue;
    const auto& command = test["command"];
    entries[canonical(command[0].get<std::string>())].emplace_back(test["name"].get<std::string>(),
                                                                   unescape_spec(command[1].get<std::string>()));
  }

  int problems = 0;
  long total_listed = 0, total_entries = 0;
  for (int k = 3; k + 1 < argc; k += 2) {
    const std::string executable = argv[k], prefix = argv[k + 1];
    const std::string label = std::filesystem::path(executable).filename().string();
    std::string names_output;
    int list_status = 0;  // Catch2 exits with the number of cases listed
    if (!capture(shell_quote(executable) + " --list-test-names-only", names_output, &list_status)) {
      std::cerr << label << ": cannot run --list-test-names-only\n";
      ++problems;
      continue;
    }
    std::string ignored;
    int no_match_status = 0;
    if (!capture(shell_quote(executable) + " 'hysim: a filter that matches no test case' > /dev/null", ignored, &no_match_status) ||
        no_match_status == 0) {
      std::cerr << label << ": a filter that matches no test case exits 0, so an entry whose case is gone would pass\n";
      ++problems;
    }
    std::map<std::string, int> listed;  // case name -> ctest entries that run it
    for (const std::string& name : lines_of(names_output)) ++listed[name];
    for (const auto& [name, count] : listed)
      if (count > 1) {
        std::cerr << label << ": the case \"" << name << "\" is listed " << count << " times\n";
        ++problems;
      }
    const auto& runs = entries[canonical(executable)];
    for (const auto& [ctest_name, case_name] : runs) {
      const auto it = listed.find(case_name);
      if (it == listed.end()) {
        std::cerr << label << ": the ctest entry \"" << ctest_name << "\" runs the filter \"" << case_name
                  << "\", which is no listed case (a name split or swallowed by discovery?)\n";
        ++problems;
        continue;
      }
      if (ctest_name != prefix + case_name) {
        std::cerr << label << ": the ctest entry \"" << ctest_name << "\" runs \"" << case_name
                  << "\" but is not named \"" << prefix + case_name << "\"\n";
        ++problems;
      }
      ++it->second;
    }
    for (const auto& [name, count] : listed) {
      // count was 1 from the listing; each entry that runs it added one.
      if (count == 1) {
        std::cerr << label << ": the case \"" << name << "\" has no ctest entry, so it never runs\n";
        ++problems;
      } else if (count > 2) {
        std::cerr << label << ": the case \"" << name << "\" is run by " << count - 1 << " ctest entries\n";
        ++problems;
      }
    }
    std::cout << label << ": " << listed.size() << " cases listed, " << runs.size() << " ctest entries\n";
    total_listed += static_cast<long>(listed.size());
    total_entries += static_cast<long>(runs.size());
  }
  std::cout << "all: " << total_listed << " cases listed, " << total_entries << " ctest entries\n";
  if (problems > 0) {
    std::cerr << problems << " problem(s): ctest would not run exactly the listed cases\n";
    return 1;
  }
  return 0;
}
