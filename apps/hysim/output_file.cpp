#include "output_file.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "hysim/core/errors.hpp"

namespace hysim::cli {

namespace fs = std::filesystem;

void require_distinct_paths(const std::vector<std::pair<std::string, std::string>>& option_paths) {
  std::vector<fs::path> resolved;
  for (const auto& [option, path] : option_paths) {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
    if (ec) canonical = fs::absolute(path).lexically_normal();
    resolved.push_back(canonical);
  }
  for (std::size_t i = 0; i < option_paths.size(); ++i)
    for (std::size_t k = 0; k < i; ++k) {
      std::error_code ec;
      const bool same = resolved[i] == resolved[k] || fs::equivalent(option_paths[i].second, option_paths[k].second, ec);
      if (same)
        throw ArgumentError(fmt::format("{} {} and {} {} name the same file", option_paths[k].first, option_paths[k].second,
                                        option_paths[i].first, option_paths[i].second));
    }
}

}  // namespace hysim::cli
