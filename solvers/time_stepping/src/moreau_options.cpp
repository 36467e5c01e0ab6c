// The Moreau stepper's options and summaries: what a valid MoreauOptions is, and how a run's
// MoreauSummary reads (brief_report, full_report).
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "hysim/solvers/moreau.hpp"

namespace hysim {

std::string MoreauOptions::validate() const {
  std::string problems;
  auto complain = [&](std::string what) { problems += (problems.empty() ? "" : "\n") + what; };
  if (!std::isfinite(t_end)) complain(fmt::format("MoreauOptions: t_end = {} is not finite", t_end));
  if (!(h > 0.0) || !std::isfinite(h)) complain(fmt::format("MoreauOptions: h must be finite and > 0, got {}", h));
  if (!(theta >= 0.5 && theta <= 1.0)) complain(fmt::format("MoreauOptions: theta must be in [0.5, 1], got {}", theta));
  if (law != MoreauLaw::split && law != MoreauLaw::implicit)
    complain(fmt::format("MoreauOptions: law = {} is not split or implicit", static_cast<int>(law)));
  if (record_every < 0)
    complain(fmt::format("MoreauOptions: record_every must be >= 1, or 0 for events only, got {}", record_every));
  if (!(progress_interval_s > 0.0))
    complain(fmt::format("MoreauOptions: progress_interval_s must be > 0, got {}", progress_interval_s));
  if (max_steps < 1) complain(fmt::format("MoreauOptions: max_steps must be >= 1, got {}", max_steps));
  if (newton_max_iterations < 1)
    complain(fmt::format("MoreauOptions: newton_max_iterations must be >= 1, got {}", newton_max_iterations));
  if (!(newton_tolerance > 0.0)) complain(fmt::format("MoreauOptions: newton_tolerance must be > 0, got {}", newton_tolerance));
  if (!(monotonicity.v_min < monotonicity.v_max))
    complain(fmt::format("MoreauOptions: monotonicity scan needs v_min < v_max, got [{}, {}]", monotonicity.v_min,
                         monotonicity.v_max));
  if (linear_algebra != MoreauLinearAlgebra::automatic && linear_algebra != MoreauLinearAlgebra::dense &&
      linear_algebra != MoreauLinearAlgebra::sparse)
    complain(fmt::format("MoreauOptions: linear_algebra = {} is not automatic, dense or sparse", static_cast<int>(linear_algebra)));
  if (monotonicity.samples_per_branch < 3)
    complain(fmt::format("MoreauOptions: monotonicity.samples_per_branch must be >= 3, got {}", monotonicity.samples_per_branch));
  return problems;
}

std::string_view to_string(MoreauLaw law) {
  switch (law) {
    case MoreauLaw::split: return "split";
    case MoreauLaw::implicit: return "implicit";
  }
  return "unknown";
}

std::string MoreauSummary::brief_report() const {
  // The law is named only where it makes a difference, so reports of the default read as before.
  const std::string law = theta_used < 1.0 && law_used == MoreauLaw::implicit ? ", whole law implicit" : "";
  return fmt::format(
      "Moreau (theta = {}{}, h = {}): {} at t = {} - {}; {} steps, {} phase changes, {} stick steps, max step residual {:.3g}, "
      "{} Newton iterations, {:.3g} s",
      theta_used, law, h_used, to_string(termination), t_final, message, steps, jumps, stick_steps, max_step_residual,
      newton_iterations, wall_time_s);
}

std::string MoreauSummary::full_report() const {
  return fmt::format(
      "Moreau time-stepping summary\n"
      "  termination        {}\n"
      "  message            {}\n"
      "  t_final            {}\n"
      "  h, theta, law      {}, {}, {}\n"
      "  steps              {}\n"
      "  stick steps        {}\n"
      "  phase changes      {}\n"
      "  max step residual  {:.3g}\n"
      "  Newton iterations  {}\n"
      "  wall time          {:.3g} s\n",
      to_string(termination), message, t_final, h_used, theta_used, to_string(law_used), steps, stick_steps, jumps, max_step_residual,
      newton_iterations, wall_time_s);
}

}  // namespace hysim
