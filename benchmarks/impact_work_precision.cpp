// Work-precision of the three impact strategies (event-driven with Zeno completion, Moreau–Jean,
// the hybrid of the two) on the bouncing ball and the impact oscillator, each error against a
// closed form: plain executable, JSON + a gnuplot PNG.
//
//   impact_work_precision [--quick] [--reps R] [--out DIR]
//
// Ball (h0 = 1 m, e = 0.9, 12 s): the error is |t_rest - t_inf|, t_rest the time the run puts
//   the ball at rest (event-driven: its accumulation's t_inf; Moreau–Jean and hybrid: the last
//   free->contact), t_inf = t1 (1 + 2 e / (1 - e)). The hybrid runs with completion off, so
//   Moreau–Jean takes every accumulation.
// Oscillator (omega = 2.5, r = 0.8, sigma = 0, 150 periods from rest): the error is the larger of
//   the last impact's phase and velocity errors against impact_oscillator_period_one_orbits.
// Cost: the run's process CPU time, median of R repetitions (a shared machine: compare within one
// run). Event-driven sweeps rtol (atol = rtol / 1e4, at least 1e-15); the others sweep h.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "hysim/models/bouncing_ball.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/impact_event_driven.hpp"
#include "hysim/solvers/impact_hybrid.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

namespace {

struct Point {
  std::string model, strategy;
  double knob = 0.0;  // rtol or h
  double error = 0.0, cpu_s = 0.0;
  long events = 0;
};

double last_time_of(const HybridArc& arc, const std::string& label) {
  for (std::size_t i = arc.events().size(); i-- > 0;)
    if (arc.event_label(i) == label) return arc.event_time(i);
  return NAN;
}

// The last impact's (phase error, velocity error) combined.
double orbit_error(const HybridArc& arc, const models::ImpactOscillatorOrbit& orbit, double T) {
  for (std::size_t i = arc.events().size(); i-- > 0;)
    if (arc.event_label(i) == "impact")
      return std::max(std::abs(std::fmod(arc.event_time(i), T) - orbit.phase), std::abs(arc.state_before(i)[1] - orbit.V));
  return NAN;
}

EventDrivenOptions tolerances(double rtol, double t_end) {
  EventDrivenOptions o;
  o.t_end = t_end;
  o.rtol = rtol;
  o.atol = std::max(1e-15, rtol * 1e-4);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int reps = 3;
  std::string out = ".";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--reps" && i + 1 < argc) reps = std::atoi(argv[++i]);
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else {
      std::fprintf(stderr, "usage: impact_work_precision [--quick] [--reps R] [--out DIR]\n");
      return 2;
    }
  }
  if (quick) reps = 1;
  bench::make_output_directory(out, "impact_work_precision");
  std::vector<Point> points;
  // Runs `run` reps times; keeps the median CPU time and the last error.
  const auto measure = [&](Point p, const std::function<std::pair<double, long>()>& run) {
    std::vector<double> times;
    for (int r = 0; r < reps; ++r) {
      const double t0 = bench::cpu_seconds();
      const auto [error, events] = run();
      times.push_back(bench::cpu_seconds() - t0);
      p.error = error;
      p.events = events;
    }
    p.cpu_s = bench::median(times);
    std::printf("%-10s %-12s %-8g error %.3e  cpu %.3e s  events %ld\n", p.model.c_str(), p.strategy.c_str(), p.knob, p.error, p.cpu_s,
                p.events);
    points.push_back(p);
  };
  const std::vector<double> rtols = quick ? std::vector<double>{1e-8} : std::vector<double>{1e-6, 1e-8, 1e-10, 1e-12};
  const std::vector<double> steps = quick ? std::vector<double>{1e-3} : std::vector<double>{1e-2, 1e-3, 1e-4, 1e-5};

  // The ball.
  const models::MechanicalModel ball = models::ball_on_floor({.gravity = 9.81, .restitution = 0.9, .h0 = 1.0});
  const double t_inf = models::bouncing_ball_zeno_time({.gravity = 9.81, .restitution = 0.9}, 1.0);
  for (double rtol : rtols)
    measure({"ball", "event", rtol}, [&] {
      ImpactEventDriven solver(ball.system, tolerances(rtol, 12.0));
      ImpactState s = solver.make_state(ball.q0, ball.v0);
      HybridArc arc;
      solver.run(s, arc);
      const double rest = solver.accumulations().empty() ? NAN : solver.accumulations().front().t_inf;
      return std::pair{std::abs(rest - t_inf), static_cast<long>(arc.events().size())};
    });
  for (double h : steps) {
    measure({"ball", "moreau-jean", h}, [&] {
      MoreauJeanOptions o;
      o.h = h;
      o.t_end = 12.0;
      o.record_every = 0;
      MoreauJeanState s = make_moreau_jean_state(ball.system, ball.q0, ball.v0);
      HybridArc arc;
      simulate_moreau_jean(ball.system, s, o, arc);
      return std::pair{std::abs(last_time_of(arc, "free->contact") - t_inf), static_cast<long>(arc.events().size())};
    });
    measure({"ball", "hybrid", h}, [&] {
      HybridImpactOptions o;
      o.event = tolerances(1e-10, 12.0);
      o.impact.complete_zeno = false;
      o.moreau_jean.h = h;
      o.moreau_jean.record_every = 0;
      HybridArc arc;
      simulate_impacts_hybrid(ball.system, ball.q0, ball.v0, o, arc);
      return std::pair{std::abs(last_time_of(arc, "free->contact") - t_inf), static_cast<long>(arc.events().size())};
    });
  }

  // The oscillator.
  const models::ImpactOscillatorParameters p{.omega = 2.5, .r = 0.8, .sigma = 0.0};
  models::ImpactOscillatorOrbit orbit;
  for (const auto& o : models::impact_oscillator_period_one_orbits(p))
    if (o.stable) orbit = o;
  const double T = 2.0 * M_PI / p.omega;
  const models::MechanicalModel osc = models::impact_oscillator(p);
  for (double rtol : rtols)
    measure({"oscillator", "event", rtol}, [&] {
      ImpactEventDriven solver(osc.system, tolerances(rtol, 150 * T));
      ImpactState s = solver.make_state(osc.q0, osc.v0, 0.0, osc.input, osc.input_time_scale);
      HybridArc arc;
      solver.run(s, arc);
      return std::pair{orbit_error(arc, orbit, T), static_cast<long>(arc.events().size())};
    });
  for (double h : steps) {
    measure({"oscillator", "moreau-jean", h}, [&] {
      MoreauJeanOptions o;
      o.h = h;
      o.t_end = 150 * T;
      o.record_every = 0;
      MoreauJeanState s = make_moreau_jean_state(osc.system, osc.q0, osc.v0, 0.0, osc.input, osc.input_time_scale);
      HybridArc arc;
      simulate_moreau_jean(osc.system, s, o, arc);
      return std::pair{orbit_error(arc, orbit, T), static_cast<long>(arc.events().size())};
    });
  }

  nlohmann::json j = {{"machine", bench::machine_json()}, {"reps", reps}, {"points", nlohmann::json::array()}};
  for (const Point& q : points)
    j["points"].push_back({{"model", q.model}, {"strategy", q.strategy}, {"knob", q.knob}, {"error", q.error}, {"cpu_s", q.cpu_s}, {"events", q.events}});
  std::ofstream(out + "/impact_work_precision.json") << j.dump(2) << "\n";
  for (const std::string model : {"ball", "oscillator"}) {
    std::ofstream data(out + "/impact_work_precision_" + model + ".dat");
    for (const std::string strategy : {"event", "moreau-jean", "hybrid"}) {
      data << "# " << strategy << "\n";
      for (const Point& q : points)
        if (q.model == model && q.strategy == strategy && std::isfinite(q.error) && q.error > 0) data << q.cpu_s << " " << q.error << "\n";
      data << "\n\n";
    }
  }
  const std::string script = out + "/impact_work_precision.gp";
  std::ofstream(script) << "set terminal pngcairo size 1000,450\nset output '" << out << "/impact_work_precision.png'\n"
                        << "set multiplot layout 1,2\nset logscale xy\nset xlabel 'CPU time [s]'\nset format y '%.0e'\n"
                        << "set title 'bouncing ball: |t_rest - t_inf| [s]'\n"
                        << "plot for [i=0:2] '" << out << "/impact_work_precision_ball.dat' index i with linespoints title word('event moreau-jean hybrid', i+1)\n"
                        << "set title 'impact oscillator: orbit error'\n"
                        << "plot for [i=0:1] '" << out << "/impact_work_precision_oscillator.dat' index i with linespoints title word('event moreau-jean', i+1)\n"
                        << "unset multiplot\n";
  if (bench::run_gnuplot(script)) std::printf("plot: %s/impact_work_precision.png\n", out.c_str());
  return 0;
}
