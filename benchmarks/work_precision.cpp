// Work-precision diagrams: error at the final time and in the event times against a tight
// reference, versus CPU time, for the event-driven solver (rtol 1e-4 ... 1e-12), Moreau
// time-stepping (h 1e-2 ... 1e-6, theta = 1 and 1/2) and, for the PWL beam, exact propagation.
//
//   work_precision [--quick] [--out DIR] [--reps N] [--budget SECONDS]
//
// Systems: "rotor" (the plant of Doris et al. 2008, Sec. IV, u = 2 V, 20 s), "rotor_observer"
// (plant + Lur'e observer (10), paper gains, 20 s) and "beam_observer" (the beam of Sec. III and
// its switched observer (2), 12 states, 2 s). The reference of each system is an event-driven run
// at rtol 1e-12, cross-checked against an independent method (Moreau at the finest step that fits
// the budget for the rotor, exact propagation for the beam); both references and their distance
// are written to the JSON, so a reader sees how far the reference itself can be trusted.
//
// Timing: each configuration runs `reps` times; CPU time of the process (the machine is shared,
// so CPU time is steadier than wall time) and wall time, median/min/max. A Moreau step size whose
// predicted time (10x the previous one) exceeds the budget is skipped and listed as capped.
// Writes DIR/work_precision.json and, through gnuplot when it is installed, DIR/wp_<system>.png.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hysim/core/input.hpp"
#include "hysim/core/run_comparison.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer.hpp"
#include "hysim/observers/lure_observer_automaton.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"
#include "hysim/solvers/pwl_exact.hpp"
#include "bench_support.hpp"

using namespace hysim;
using json = nlohmann::json;

namespace {

using bench::cpu_seconds;
using bench::median;
using bench::machine_json;

// What a run produces: its arc (the final state is its last sample) and whether it ran.
struct Outcome {
  bool ok = false;
  std::string message;
  HybridArc arc;
  bool events_comparable = true;  ///< false: this run's event labels do not match the reference's
};

Outcome outcome_of(HybridArc arc, bool ok, std::string message) {
  Outcome o;
  o.ok = ok && !arc.empty();
  o.message = std::move(message);
  o.arc = std::move(arc);
  return o;
}

// Largest |t_k - t_ref,k| over the k-th events of each label (match_events with no time
// tolerance); events missing or extra on either side are counted (a method that misses a stick
// phase shows it here, not as a small error).
struct EventError {
  double max_gap = 0.0;
  long matched = 0, unmatched = 0;
};

EventError event_error(const Outcome& run, const Outcome& ref) {
  if (!run.events_comparable) return {std::nan(""), 0, 0};
  const EventMatch m = match_events(run.arc, ref.arc);
  return {m.max_gap, static_cast<long>(m.pairs.size()), static_cast<long>(m.unmatched_run.size() + m.unmatched_reference.size())};
}

double state_error(const Outcome& run, const Outcome& ref) {
  if (!run.ok || run.arc.state_dim() != ref.arc.state_dim()) return std::nan("");
  return final_state_error(run.arc, ref.arc);
}

struct Timing {
  std::vector<double> cpu, wall;
};

json timing_json(const Timing& t) {
  return json{{"cpu_s", bench::stats(t.cpu)}, {"wall_s", bench::stats(t.wall)}, {"repetitions", t.cpu.size()}};
}

// Runs `once` reps times (the outcome of the last run is kept).
Outcome timed(const std::function<Outcome()>& once, int reps, Timing& timing) {
  Outcome out;
  for (int r = 0; r < reps; ++r) {
    const double c0 = cpu_seconds();
    const auto w0 = std::chrono::steady_clock::now();
    out = once();
    timing.cpu.push_back(cpu_seconds() - c0);
    timing.wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
    if (!out.ok) break;
  }
  return out;
}

struct Settings {
  bool quick = false;
  std::string out = ".";
  int reps = 5;
  double budget_s = 20.0;  ///< per Moreau configuration (one repetition)
};

// A system under test: how to run each paradigm once.
struct System {
  std::string name;
  double t_end = 0.0;
  double atol_scale = 1e-2;  ///< atol = rtol * atol_scale
  std::function<Outcome(double rtol, double atol)> event_driven;
  std::function<Outcome(double h, double theta)> moreau;  ///< empty: no Moreau formulation here
  std::function<Outcome()> exact;                         ///< empty: not a PWL system
};

System rotor_system() {
  const models::PaperRotor rotor = models::paper_rotor();
  const LureInclusion plant = rotor.inclusion();
  const LoopTransformation loop = loop_transform(plant);
  const Vector u = Vector::Constant(1, rotor.input_voltage);
  System s;
  s.name = "rotor";
  s.t_end = 20.0;
  const auto automaton = std::make_shared<const HybridAutomaton>(make_stick_slip_automaton(plant));
  s.event_driven = [=](double rtol, double atol) {
    Context ctx = automaton->make_context(rotor.x0, 0.0, constant_input(u));
    EventDrivenOptions o;
    o.t_end = 20.0;
    o.rtol = rtol;
    o.atol = atol;
    HybridArc arc;
    const EventDrivenSummary r = simulate_event_driven(*automaton, ctx, o, arc);
    return outcome_of(std::move(arc), r.ok(), r.brief_report());
  };
  s.moreau = [=](double h, double theta) {
    MoreauOptions o;
    o.h = h;
    o.theta = theta;
    o.t_end = 20.0;
    o.record_every = 0;  // events only
    MoreauState st = make_moreau_state(loop.inclusion, rotor.x0, 0.0, constant_input(u));
    HybridArc arc;
    const MoreauSummary r = simulate_moreau(loop.inclusion, st, o, arc);
    return outcome_of(std::move(arc), r.ok(), r.brief_report());
  };
  return s;
}

System rotor_observer_system() {
  const models::PaperRotor rotor = models::paper_rotor();
  const LureInclusion plant = rotor.inclusion();
  const LoopTransformation loop = loop_transform(plant);
  const Vector u = Vector::Constant(1, rotor.input_voltage);
  const LureObserver observer(loop.inclusion, rotor.paper_L, rotor.paper_K);
  const HybridAutomaton plant_automaton = make_stick_slip_automaton(plant);
  const auto both = std::make_shared<const HybridAutomaton>(couple_lure_plant_and_observer(plant_automaton, observer).automaton);
  Vector z0(6);
  z0 << rotor.x0, rotor.xhat0;
  const std::string start = both->mode(both->initial_mode(0.0, z0, constant_input(u))).name;  // from the invariants
  const auto joint = std::make_shared<const LurePlantAndObserver>(plant_and_observer(observer));
  System s;
  s.name = "rotor_observer";
  s.t_end = 20.0;
  s.event_driven = [=](double rtol, double atol) {
    Context ctx = both->make_context(start, z0);
    ctx.set_input(constant_input(u));
    EventDrivenOptions o;
    o.t_end = 20.0;
    o.rtol = rtol;
    o.atol = atol;
    HybridArc arc;
    const EventDrivenSummary r = simulate_event_driven(*both, ctx, o, arc);
    return outcome_of(std::move(arc), r.ok(), r.brief_report());
  };
  s.moreau = [=](double h, double theta) {
    MoreauOptions o;
    o.h = h;
    o.theta = theta;
    o.t_end = 20.0;
    o.record_every = 0;
    MoreauState st = make_moreau_state(joint->inclusion, z0, 0.0, constant_input(u));
    HybridArc arc;
    const MoreauSummary r = simulate_moreau(joint->inclusion, st, o, arc);
    Outcome out = outcome_of(std::move(arc), r.ok(), r.brief_report());
    // Moreau labels a phase change of the l = 2 map per component; they are not the automaton's
    // product labels, so only the final state is compared for this system.
    out.events_comparable = false;
    return out;
  };
  return s;
}

System beam_observer_system() {
  const models::PaperBeam beam = models::paper_beam();
  const PwlSystem plant = PwlSystem::from(beam.system());
  const auto coupled = std::make_shared<const HybridAutomaton>(couple_pwl_plant_and_observer(plant, {beam.paper_L1, beam.paper_L2}).automaton);
  Vector z0(12);
  z0 << beam.x0, beam.xhat0;
  System s;
  s.name = "beam_observer";
  s.t_end = 2.0;
  s.atol_scale = 1e-4;
  s.event_driven = [=](double rtol, double atol) {
    // The start mode follows from the state under the input, as pwl_exact decides it: the plant at
    // rest on the plane moves into mode2 (u'(0) > 0). Choosing by region alone (mode1) made the
    // reference switch at t = 2.2e-6 s, one event pwl_exact does not have.
    const auto u = [beam](double t, VectorRef out) { out[0] = beam.input(t); };
    Context ctx = coupled->make_context(z0, 0.0, u);
    ctx.set_input(u);
    EventDrivenOptions o;
    o.t_end = 2.0;
    o.rtol = rtol;
    o.atol = atol;
    HybridArc arc;
    const EventDrivenSummary r = simulate_event_driven(*coupled, ctx, o, arc);
    return outcome_of(std::move(arc), r.ok(), r.brief_report());
  };
  const SignSwitchedLinearSystem stacked = sign_switched_plant_and_observer(plant, {beam.paper_L1, beam.paper_L2});
  const SinusoidalInput input{.amplitude = beam.excitation_amplitude_N, .angular_frequency = 2.0 * M_PI * beam.excitation_frequency_hz};
  s.exact = [=]() {
    ExactPwlOptions o;
    o.t_end = 2.0;
    ExactPwlSimulator sim(stacked, input, o);
    HybridArc arc;
    const ExactPwlSummary r = sim.run(0.0, z0, arc);
    return outcome_of(std::move(arc), r.ok(), r.brief_report());
  };
  return s;
}

void print_line(const std::string& system, const std::string& config, double err, const EventError& ev, const Timing& t) {
  std::printf("%-15s %-26s err(x_end) %9.2e  err(t_event) %9.2e (%ld unmatched)  cpu %9.3f ms (median of %zu)\n", system.c_str(),
              config.c_str(), err, ev.max_gap, ev.unmatched, 1e3 * median(t.cpu), t.cpu.size());
  std::fflush(stdout);
}

json evaluate(const System& s, const Settings& set) {
  json out;
  out["t_end"] = s.t_end;
  // Reference: event-driven at rtol 1e-12.
  Timing ref_timing;
  const double ref_rtol = 1e-12;
  const Outcome ref = timed([&] { return s.event_driven(ref_rtol, ref_rtol * s.atol_scale); }, 1, ref_timing);
  out["reference"] = {{"method", "event_driven"}, {"rtol", ref_rtol}, {"atol", ref_rtol * s.atol_scale}, {"ok", ref.ok}, {"message", ref.message},
                      {"cpu_s", ref_timing.cpu[0]}};
  if (!ref.ok) {
    std::printf("%-15s reference FAILED: %s\n", s.name.c_str(), ref.message.c_str());
    return out;
  }
  std::vector<json> rows;
  auto record = [&](const std::string& paradigm, const std::string& config, json params, const Outcome& o, const Timing& t) {
    const double err = state_error(o, ref);
    const EventError ev = event_error(o, ref);
    print_line(s.name, config, err, ev, t);
    json row = {{"paradigm", paradigm}, {"config", config}, {"ok", o.ok}, {"error_final", err}, {"error_event_times", ev.max_gap},
                {"events_matched", ev.matched}, {"events_unmatched", ev.unmatched}, {"timing", timing_json(t)}};
    if (!o.ok) row["message"] = o.message;
    row.update(params);
    rows.push_back(row);
  };

  // Independent cross-check of the reference.
  if (s.exact) {
    Timing t;
    const Outcome o = timed(s.exact, set.reps, t);
    record("pwl_exact", "exact", json::object(), o, t);
    out["cross_check"] = {{"method", "pwl_exact"}, {"distance_final", state_error(o, ref)}, {"distance_event_times", event_error(o, ref).max_gap}};
  }

  const std::vector<double> rtols = set.quick ? std::vector<double>{1e-4, 1e-8} : std::vector<double>{1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  for (double rtol : rtols) {
    Timing t;
    const Outcome o = timed([&] { return s.event_driven(rtol, rtol * s.atol_scale); }, set.reps, t);
    char config[64];
    std::snprintf(config, sizeof config, "event_driven rtol=%.0e", rtol);
    record("event_driven", config, {{"rtol", rtol}, {"atol", rtol * s.atol_scale}}, o, t);
  }

  if (s.moreau) {
    const std::vector<double> hs = set.quick ? std::vector<double>{1e-2, 1e-3} : std::vector<double>{1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
    std::vector<double> capped;
    double finest_h = 0.0;
    Outcome finest;
    for (double theta : {1.0, 0.5}) {
      double previous_cpu = 0.0;
      for (double h : hs) {
        if (previous_cpu * 10.0 > set.budget_s) {
          if (theta == 1.0) capped.push_back(h);
          std::printf("%-15s moreau theta=%.1f h=%.0e   skipped: predicted %.1f s > budget %.1f s\n", s.name.c_str(), theta, h,
                      previous_cpu * 10.0, set.budget_s);
          continue;
        }
        Timing t;
        const int reps = previous_cpu * 10.0 * set.reps > set.budget_s ? 1 : set.reps;
        const Outcome o = timed([&] { return s.moreau(h, theta); }, reps, t);
        previous_cpu = median(t.cpu);
        char config[64];
        std::snprintf(config, sizeof config, "moreau theta=%.1f h=%.0e", theta, h);
        record("moreau", config, {{"h", h}, {"theta", theta}}, o, t);
        if (theta == 0.5 && o.ok) finest_h = h, finest = o;
      }
    }
    out["moreau_capped_h"] = capped;
    if (finest.ok)
      out["cross_check"] = {{"method", "moreau theta=1/2"}, {"h", finest_h}, {"distance_final", state_error(finest, ref)},
                            {"distance_event_times", event_error(finest, ref).max_gap},
                            {"note", "Moreau theta = 1/2 with the split law is second order in the state (event times: "
                                     "within one step): the distance bounds the reference's error plus O(h^2)"}};
  }
  out["runs"] = rows;
  return out;
}

void plot(const std::string& dir, const std::string& name, const json& system) {
  const std::string data = dir + "/wp_" + name + ".dat";
  {
    std::ofstream f(data);
    // One gnuplot index block per series (paradigm + theta).
    std::map<std::string, std::vector<std::pair<double, double>>> series;
    for (const json& r : system["runs"]) {
      if (!r["ok"].get<bool>() || !r["error_final"].is_number() || r["error_final"].get<double>() <= 0.0) continue;
      std::string key = r["paradigm"].get<std::string>();
      if (r.contains("theta")) key += r["theta"].get<double>() == 1.0 ? " theta=1" : " theta=1/2";
      series[key].emplace_back(r["timing"]["cpu_s"]["median"].get<double>(), r["error_final"].get<double>());
    }
    std::string plot_cmd;
    int index = 0;
    for (const auto& [key, points] : series) {
      f << "# " << key << "\n";
      for (const auto& [cpu, err] : points) f << cpu << " " << err << "\n";
      f << "\n\n";
      plot_cmd += (index ? ", " : "") + std::string("'") + data + "' index " + std::to_string(index) + " with linespoints title '" + key + "'";
      ++index;
    }
    f.close();
    if (plot_cmd.empty()) return;
    const std::string script = dir + "/wp_" + name + ".gp";
    std::ofstream g(script);
    g << "set terminal pngcairo size 720,480 noenhanced\nset output '" << dir << "/wp_" << name << ".png'\n"
      << "set logscale xy\nset format y '10^{%L}'\nset xlabel 'CPU time per run [s] (median)'\nset ylabel 'max |x(t_end) - x_ref(t_end)|'\n"
      << "set title 'work-precision: " << name << " (t_end = " << system["t_end"].get<double>() << " s)'\nset key bottom left\nset grid\n"
      << "plot " << plot_cmd << "\n";
    g.close();
    if (!bench::run_gnuplot(script))
      std::printf("gnuplot not run for %s (not installed or failed): data in %s\n", name.c_str(), data.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  Settings set;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--quick") set.quick = true, set.reps = 1, set.budget_s = 2.0;
    else if (a == "--out") set.out = value();
    else if (a == "--reps") set.reps = std::stoi(value());
    else if (a == "--budget") set.budget_s = std::stod(value());
    else {
      std::cerr << "usage: work_precision [--quick] [--out DIR] [--reps N] [--budget SECONDS]\n";
      return 2;
    }
  }
  bench::make_output_directory(set.out, "work_precision");
  json doc;
  doc["machine"] = machine_json();
  doc["settings"] = {{"quick", set.quick}, {"repetitions", set.reps}, {"moreau_budget_s", set.budget_s}};
  for (const auto& make : {rotor_system, rotor_observer_system, beam_observer_system}) {
    System s;
    try {
      s = make();
      doc["systems"][s.name] = evaluate(s, set);
      plot(set.out, s.name, doc["systems"][s.name]);
    } catch (const std::exception& e) {
      std::printf("%-15s FAILED: %s\n", s.name.c_str(), e.what());
      doc["systems"][s.name.empty() ? "unknown" : s.name]["error"] = e.what();
    }
  }
  std::ofstream(set.out + "/work_precision.json") << doc.dump(2) << "\n";
  std::printf("wrote %s/work_precision.json\n", set.out.c_str());
  return 0;
}
