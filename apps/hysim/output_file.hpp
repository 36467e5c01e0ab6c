#pragma once
// The command line's output files: hysim::experiments::OutputFile (output_file.hpp there says how a
// regular file, a symbolic link, a FIFO or a device is written), with the option as the file's name
// in messages, and the check that two options do not name the same file.
//
//   require_distinct_paths({{"--out", args.out}, {"--events-out", args.events}});
//   OutputFile out("--out", "arc.csv");          // throws ArgumentError: empty path, a directory, no such directory, not writable
//   ... run ...
//   out.commit([&](std::ostream& o) { write_samples_csv(o, arc, states); });
#include <string>
#include <utility>
#include <vector>

#include "hysim/experiments/output_file.hpp"

namespace hysim::cli {

using experiments::OutputFile;

/// Throws ArgumentError if two of the (option, path) pairs name the same file, also through
/// different spellings ("a.csv", "./a.csv", "d/../a.csv") or links.
void require_distinct_paths(const std::vector<std::pair<std::string, std::string>>& option_paths);

}  // namespace hysim::cli
