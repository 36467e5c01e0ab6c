#pragma once
// The validated arguments of one `hysim simulate` run, in the form the runners take them. Every
// number here has been parsed strictly and checked against what it means (t_end > 0, ...); which
// options apply to which paradigm is checked by simulate_command.cpp before a runner sees them.
#include <functional>
#include <optional>
#include <string>

#include "hysim/core/types.hpp"
#include "hysim/solvers/moreau.hpp"

namespace hysim::runs {

struct SimulateRequest {
  std::string solver = "event";   ///< "event", "moreau" (inclusions, circuits), "moreau-jean" or "hybrid" (mechanical models)
  std::optional<double> t_end;    ///< empty: the model's default
  double rtol = 1e-8;             ///< event-driven
  double atol = 1e-10;            ///< event-driven
  std::string method = "bdf";     ///< event-driven: "bdf" or "adams"
  std::optional<long> max_jumps;  ///< event-driven
  std::optional<long> max_steps;  ///< event-driven
  std::optional<int> max_held_contacts;  ///< event-driven impacts: stop (hybrid: hand over) above this many held contacts
  std::optional<double> h;        ///< Moreau / Moreau–Jean step; empty: 1e-3, or a circuit's own default
  std::optional<double> theta;    ///< Moreau theta (default 1), Moreau–Jean theta (default 1/2)
  double gamma = 0.5;             ///< Moreau–Jean: contacts active when g + gamma h U <= 0
  MoreauLaw law = MoreauLaw::split;  ///< Moreau: where theta < 1 puts the set-valued law
  double output_interval = 0.0;   ///< sample spacing (Moreau: record every round(interval / h) steps); 0: events only
  bool samples_wanted = false;    ///< --out was given: the arc's samples are needed
  std::optional<Vector> x0;       ///< empty: the model's default
  /// Called about every progress_interval_s of wall time during a long run: time, events, steps.
  /// Empty: a line on stderr. A front end that must stop a run (Python's Ctrl-C) throws from it,
  /// and the run ends by that exception.
  std::function<void(double t, long events, long steps)> progress;
  double progress_interval_s = 2.0;
};

/// The solver's progress callback for `request`: request.progress, or else a line on stderr
/// "hysim simulate: t = ... of t_end (..%), N <events>, M steps".
std::function<void(double, long, long)> progress_of(const SimulateRequest& request, double t_end, const char* events);

}  // namespace hysim::runs
