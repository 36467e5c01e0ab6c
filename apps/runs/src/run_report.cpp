#include "hysim/runs/run_report.hpp"

#include <fmt/format.h>

#include <ostream>

namespace hysim::runs {
namespace {

nlohmann::json named_state(const std::vector<StateVariable>& states, ConstVectorRef x) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t k = 0; k < states.size() && static_cast<Eigen::Index>(k) < x.size(); ++k)
    out[states[k].name] = x[static_cast<Eigen::Index>(k)];
  return out;
}

std::string state_text(const std::vector<StateVariable>& states, ConstVectorRef x) {
  std::string out;
  for (std::size_t k = 0; k < states.size() && static_cast<Eigen::Index>(k) < x.size(); ++k)
    out += fmt::format("{}{} = {:.10g}{}", out.empty() ? "" : ", ", states[k].name, x[static_cast<Eigen::Index>(k)],
                       states[k].unit.empty() ? std::string() : fmt::format(" {}", states[k].unit));
  return out;
}

}  // namespace

nlohmann::json run_json(const RunReport& run) {
  nlohmann::json states = nlohmann::json::array();
  for (const StateVariable& s : run.states) states.push_back({{"name", s.name}, {"unit", s.unit}});
  nlohmann::json parameters = nlohmann::json::object();
  for (std::size_t i = 0; i < run.parameter_table.size(); ++i) parameters[run.parameter_table[i].name] = run.parameters[i];
  nlohmann::json events = nlohmann::json::array();
  for (std::size_t k = 0; k < run.arc.events().size(); ++k) {
    const EventRecord& e = run.arc.events()[k];
    events.push_back({{"t", e.time},
                      {"j", e.jump_index},
                      {"from", run.arc.mode_names()[e.from]},
                      {"to", run.arc.mode_names()[e.to]},
                      {"guard", run.arc.event_label(k)},
                      {"x_minus", named_state(run.states, run.arc.state_before(k))},
                      {"x_plus", named_state(run.states, run.arc.state_after(k))}});
  }
  nlohmann::json out = {{"model", run.model},
                        {"solver", run.solver},
                        {"status", run.status},
                        {"message", run.message},
                        {"t_final", run.t_final},
                        {"final_mode", run.final_mode},
                        {"final_state", named_state(run.states, run.final_state)},
                        {"jumps", run.jumps},
                        {"steps", run.steps},
                        {"wall_time_s", run.wall_time_s},
                        {"state", states},
                        {"initial_state", named_state(run.states, run.initial_state)},
                        {"parameters", parameters},
                        {"events", events}};
  out.update(run.extra);
  return out;
}

std::string run_text(const RunReport& run) {
  std::string out = fmt::format("{}: {}\n", run.model, run.solver_text);
  out += fmt::format("  status       {}\n", run.status);
  if (!run.message.empty()) out += fmt::format("  message      {}\n", run.message);
  out += fmt::format("  final time   {:.17g}\n", run.t_final);
  out += fmt::format("  final mode   {}\n", run.final_mode);
  out += fmt::format("  final state  {}\n", state_text(run.states, run.final_state));
  out += fmt::format("  jumps        {}\n", run.jumps);
  out += fmt::format("  steps        {}\n", run.steps);
  out += fmt::format("  wall time    {:.6f} s\n", run.wall_time_s);
  for (const auto& [label, value] : run.solver_figures) out += fmt::format("  {:<12} {}\n", label, value);
  const auto& events = run.arc.events();
  constexpr std::size_t head = 20, tail = 5;
  out += fmt::format("events ({}){}\n", events.size(), events.empty() ? ": none" : ":");
  for (std::size_t k = 0; k < events.size(); ++k) {
    if (events.size() > head + tail && k == head)
      out += fmt::format("  ... {} more (--events-out or --json lists them all)\n", events.size() - head - tail);
    if (events.size() > head + tail && k >= head && k < events.size() - tail) continue;
    const EventRecord& e = events[k];
    out += fmt::format("  t = {:<20} j = {:<5} {} -> {} ({}): {}\n", e.time, e.jump_index, run.arc.mode_names()[e.from],
                       run.arc.mode_names()[e.to], run.arc.event_label(k), state_text(run.states, run.arc.state_after(k)));
  }
  return out;
}

void write_samples_csv(std::ostream& out, const HybridArc& arc, const std::vector<StateVariable>& states) {
  out << "t,j,mode";
  for (const StateVariable& s : states) out << ',' << s.name;
  out << '\n';
  for (std::size_t i = 0; i < arc.size(); ++i) {
    out << fmt::format("{},{},{}", arc.time(i), arc.jump_index(i), arc.mode_names().at(arc.mode(i)));
    const auto x = arc.state(i);
    for (Eigen::Index k = 0; k < x.size(); ++k) out << fmt::format(",{}", x[k]);
    out << '\n';
  }
}

void write_events_csv(std::ostream& out, const HybridArc& arc, const std::vector<StateVariable>& states) {
  out << "t,j,from,to,guard";
  for (const StateVariable& s : states) out << ',' << s.name << "_minus";
  for (const StateVariable& s : states) out << ',' << s.name << "_plus";
  out << '\n';
  for (std::size_t e = 0; e < arc.events().size(); ++e) {
    const EventRecord& ev = arc.events()[e];
    out << fmt::format("{},{},{},{},{}", ev.time, ev.jump_index, arc.mode_names().at(ev.from), arc.mode_names().at(ev.to),
                       arc.event_label(e));
    for (const auto& x : {arc.state_before(e), arc.state_after(e)})
      for (Eigen::Index k = 0; k < x.size(); ++k) out << fmt::format(",{}", x[k]);
    out << '\n';
  }
}

void fill_event_driven_report(RunReport& run, const EventDrivenSummary& summary, const HybridAutomaton& automaton,
                              const Context& ctx, double rtol, double atol) {
  run.solver = "event";
  run.solver_text = fmt::format("event-driven (CVODE {}, rtol = {}, atol = {})", to_string(summary.method_used), rtol, atol);
  run.status = std::string(to_string(summary.termination));
  run.message = summary.message;
  run.usable = summary.termination == Termination::reached_end_time || summary.termination == Termination::zeno ||
               summary.termination == Termination::jump_limit;
  run.t_final = summary.t_final;
  run.final_mode = automaton.mode(ctx.mode()).name;
  run.final_state = ctx.state();
  run.jumps = summary.jumps;
  run.steps = summary.steps;
  run.wall_time_s = summary.wall_time_s;
  run.solver_figures = {{"jacobian", summary.jacobian_used ? "analytic" : "difference quotients"},
                        {"crossings", fmt::format("{} found inside a step by the dense-output check", summary.interior_crossings)}};
  // Undeclared time dependence of a guard: the solver cannot promise it saw every crossing.
  for (const std::string& warning : summary.warnings) run.solver_figures.emplace_back("warning", warning);
  run.extra["rtol"] = rtol;
  run.extra["atol"] = atol;
  run.extra["method"] = std::string(to_string(summary.method_used));
  run.extra["interior_crossings"] = summary.interior_crossings;
  run.extra["warnings"] = summary.warnings;
}

}  // namespace hysim::runs
