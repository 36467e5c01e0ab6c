#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hysim/experiments/experiment_log.hpp"

namespace hysim::experiments {
namespace {

std::vector<std::string> names_of(const nlohmann::json& value, const std::string& key, const std::string& source) {
  if (value.is_string()) {
    return {value.get<std::string>()};
  }
  if (value.is_array() && std::all_of(value.begin(), value.end(), [](const auto& v) { return v.is_string(); })) {
    return value.get<std::vector<std::string>>();
  }
  throw ArgumentError(fmt::format("{}: \"{}\" must be a column name or an array of column names", source, key));
}

}  // namespace

LogSpec LogSpec::from_json(const std::string& json_text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ArgumentError(fmt::format("{}: not JSON: {}", source, e.what()));
  }
  if (!j.is_object()) {
    throw ArgumentError(fmt::format("{}: expected a JSON object with \"time\", \"inputs\", \"outputs\", ...", source));
  }
  LogSpec spec;
  for (const auto& [key, value] : j.items()) {
    if (key == "time") {
      if (!value.is_string()) {
        throw ArgumentError(fmt::format("{}: \"time\" must be a column name", source));
      }
      spec.columns.time = value.get<std::string>();
    } else if (key == "inputs") {
      spec.columns.inputs = names_of(value, key, source);
    } else if (key == "outputs") {
      spec.columns.outputs = names_of(value, key, source);
    } else if (key == "validation") {
      spec.columns.validation = names_of(value, key, source);
    } else if (key == "gap_factor" || key == "max_gap_factor") {
      if (!value.is_number()) {
        throw ArgumentError(fmt::format("{}: \"{}\" must be a number", source, key));
      }
      (key == "gap_factor" ? spec.options.gap_factor : spec.options.max_gap_factor) = value.get<double>();
    } else {
      throw ArgumentError(fmt::format("{}: unknown key \"{}\" (known: time, inputs, outputs, validation, "
                                      "gap_factor, max_gap_factor)",
                                      source, key));
    }
  }
  if (spec.columns.outputs.empty()) {
    throw ArgumentError(fmt::format("{}: \"outputs\" is required (the measured columns)", source));
  }
  spec.options.validate();
  return spec;
}

LogSpec LogSpec::from_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    throw ArgumentError(fmt::format("{}: cannot open the log spec", path.string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return from_json(text.str(), path.string());
}

std::string LogSpec::to_json() const {
  const nlohmann::json j = {{"time", columns.time},
                            {"inputs", columns.inputs},
                            {"outputs", columns.outputs},
                            {"validation", columns.validation},
                            {"gap_factor", options.gap_factor},
                            {"max_gap_factor", options.max_gap_factor}};
  return j.dump(2) + "\n";
}

}  // namespace hysim::experiments
