#pragma once
// Numbers from the command line, parsed strictly: the whole text must be one finite number
// ("1e-3x", "0x10", "nan", "inf", "" and "1e999" are refused), and the ArgumentError names the
// option and the text. CLI11's own conversion accepts "nan" and "inf", so numeric options are read
// as text and converted here.
//
//   const double t_end = parse_real("--t-end", "12.5");           // 12.5
//   const Vector x0 = parse_real_list("--x0", "1,-0.5");          // (1, -0.5)
//   parse_count("--max-jumps", "3");                              // 3
#include <string_view>

#include "hysim/core/types.hpp"

namespace hysim::runs {

/// A finite real number; throws ArgumentError "<what>: '<text>' is not a finite number ...".
double parse_real(std::string_view what, std::string_view text);
/// A non-negative integer (decimal digits only).
long parse_count(std::string_view what, std::string_view text);
/// Comma-separated finite reals, at least one.
Vector parse_real_list(std::string_view what, std::string_view text);

}  // namespace hysim::runs
