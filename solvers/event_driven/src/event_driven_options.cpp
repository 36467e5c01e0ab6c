#include <fmt/format.h>

#include <cmath>

#include "hysim/solvers/event_driven.hpp"

namespace hysim {

std::string_view to_string(MultistepMethod method) {
  switch (method) {
    case MultistepMethod::bdf: return "bdf";
    case MultistepMethod::adams: return "adams";
  }
  return "unknown";
}

std::string EventDrivenOptions::validate() const {
  std::string problems;
  auto complain = [&](const std::string& text) {
    if (!problems.empty()) problems += '\n';
    problems += text;
  };
  if (!std::isfinite(t_end)) complain(fmt::format("t_end = {} is not finite", t_end));
  if (!(rtol > 0.0) || rtol >= 1.0) complain(fmt::format("rtol = {} must be in (0, 1)", rtol));
  if (!(atol > 0.0) || !std::isfinite(atol)) complain(fmt::format("atol = {} must be positive and finite", atol));
  if (!(max_step >= 0.0)) complain(fmt::format("max_step = {} must be >= 0 (0: no limit)", max_step));
  if (max_steps < 1) complain(fmt::format("max_steps = {} must be >= 1", max_steps));
  if (!(output_interval >= 0.0) || !std::isfinite(output_interval))
    complain(fmt::format("output_interval = {} must be >= 0 and finite", output_interval));
  for (double t : output_times)
    if (!std::isfinite(t)) complain(fmt::format("output_times contains {} which is not finite", t));
  if (interior_guard_checks && (*interior_guard_checks < 0 || *interior_guard_checks > 1000))
    complain(fmt::format("interior_guard_checks = {} must be in [0, 1000]", *interior_guard_checks));
  if (!(guard_zero_band >= 0.0)) complain(fmt::format("guard_zero_band = {} must be >= 0", guard_zero_band));
  if (!(event_time_tolerance >= 0.0))
    complain(fmt::format("event_time_tolerance = {} must be >= 0 (0: CVODE's default)", event_time_tolerance));
  if (max_jumps < 0) complain(fmt::format("max_jumps = {} must be >= 0", max_jumps));
  if (zeno_events < 2) complain(fmt::format("zeno_events = {} must be >= 2", zeno_events));
  if (!(zeno_window >= 0.0)) complain(fmt::format("zeno_window = {} must be >= 0", zeno_window));
  if (!(invariant_tolerance >= 0.0)) complain(fmt::format("invariant_tolerance = {} must be >= 0", invariant_tolerance));
  if (!(progress_interval_s > 0.0)) complain(fmt::format("progress_interval_s = {} must be > 0", progress_interval_s));
  return problems;
}

std::string EventDrivenSummary::brief_report() const {
  std::string text = fmt::format("{}: t = {:.9g}, {} jumps, {} steps ({}). {}", to_string(termination), t_final, jumps,
                                 steps, to_string(method_used), message);
  for (const std::string& w : warnings) text += fmt::format("\nwarning: {}", w);
  return text;
}

std::string EventDrivenSummary::full_report() const {
  return fmt::format(
      "Event-driven simulation (CVODE {})\n"
      "  termination          {}\n"
      "  message              {}\n"
      "  final time           {:.17g}\n"
      "  jumps                {}\n"
      "  CVODE steps          {}\n"
      "  rhs evaluations      {}\n"
      "  Jacobian evaluations {} ({})\n"
      "  guard evaluations    {} by CVODE\n"
      "  interior crossings   {} (found inside a step by the dense-output check)\n"
      "  Zeno stops           {}\n"
      "  wall time            {:.6f} s\n",
      to_string(method_used), to_string(termination), message, t_final, jumps, steps, rhs_evaluations,
      jacobian_evaluations, jacobian_used ? "analytic" : "difference quotients", root_function_calls,
      interior_crossings, zeno_stops, wall_time_s) +
         [this] {
           std::string text;
           for (const std::string& w : warnings) text += fmt::format("  warning              {}\n", w);
           return text;
         }();
}

}  // namespace hysim
