// Scaling: a chain of N masses with a Coulomb contact each (l = N; springs between neighbours and
// to both walls), cost per simulated second versus N, for Moreau time-stepping and for the
// per-contact event-driven solver.
//
//   chain_scaling [--quick] [--out DIR] [--reps N]
//
// The chain is models::friction_chain_model (mass 0 forced by 1.5 sin 2t, Fc_i = 0.1 + 0.05 (i mod 3)),
// from rest, over t_end. Moreau: MoreauStepper at h = 1e-3 with a NullSink (nothing recorded).
// Event-driven: ContactEventDriven (CVODE BDF, rtol 1e-8, atol 1e-10, max_step 0.05 = 1/(10 omega),
// since a stuck contact's multiplier follows u(t) while x stands still), which holds the phase as
// a vector of per-contact regions and never enumerates the 3^N combinations. Each timing is the
// median CPU time of `reps` runs (the event-driven solver is built once; its first run, which
// creates CVODE and names the region vectors, is a warm-up and not timed).
//
// For each N the JSON also holds: events of each paradigm, whether their label sequences agree,
// the largest event-time difference and the final-state distance (Moreau's O(h) error sets the
// scale), and the region vectors the event-driven run visited. The fitted exponent p of
// cost ~ N^p is a least-squares line in log-log over N >= 4.
// Writes DIR/chain_scaling.json, DIR/chain_scaling.dat and DIR/chain_scaling.png (gnuplot).
//
// The former event-driven side, couple() of one stick/slip automaton per mass (3^N product modes
// built up front), cannot run this chain: couple() wires inputs from earlier components only and
// refuses the symmetric springs as an algebraic loop. It is kept as a comparison on the
// feed-forward chain it can run (mass i pulled towards mass i - 1 only; mass 0 tied to the wall
// and forced), N = 1 ... 6, against the per-contact solver on the same chain written as one
// LureSystem, with the same CVODE settings: "product_comparison" in the JSON.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "hysim/core/coupling.hpp"
#include "hysim/core/run_comparison.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/models/friction_chain.hpp"
#include "hysim/solvers/contact_event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using json = nlohmann::json;

namespace {

struct Measured {
  std::vector<double> cpu;
  bool ok = true;
  std::string message;
  Vector x_final;
  HybridArc log;  ///< the event log of one run
  long events = 0;
};

// Least-squares slope of log(cost) against log(N).
double fitted_exponent(const std::vector<std::pair<int, double>>& points, int min_n) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int k = 0;
  for (auto [n, c] : points) {
    if (n < min_n || !(c > 0.0)) continue;
    const double x = std::log(static_cast<double>(n)), y = std::log(c);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++k;
  }
  if (k < 2) return std::nan("");
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

constexpr double kSpring = 1.0, kDamping = 0.05;

void feed_forward_forcing(double t, VectorRef u) { u[0] = 1.5 * std::sin(2.0 * t); }

// The feed-forward chain as one Lur'e inclusion, state [q0 v0 q1 v1 ...].
LureInclusion feed_forward_chain(int N) {
  Matrix A = Matrix::Zero(2 * N, 2 * N), B = Matrix::Zero(2 * N, 1), G = Matrix::Zero(2 * N, N), H = Matrix::Zero(N, 2 * N);
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> contacts;
  for (int i = 0; i < N; ++i) {
    A(2 * i, 2 * i + 1) = 1.0;
    A(2 * i + 1, 2 * i) = -kSpring;
    A(2 * i + 1, 2 * i + 1) = -kDamping;
    if (i > 0) A(2 * i + 1, 2 * (i - 1)) = kSpring;
    G(2 * i + 1, i) = 1.0;
    H(i, 2 * i + 1) = 1.0;
    contacts.push_back(std::make_shared<const SignMap>(-models::friction_chain_bound(i), models::friction_chain_bound(i)));
  }
  B(1, 0) = 1.0;
  return {.system = {.A = A, .B = B, .C = Matrix::Zero(0, 2 * N), .G = G, .H = H}, .map = DiagonalMap(contacts)};
}

// The same chain as couple()d stick/slip automata (input: F for mass 0, q_{i-1} otherwise).
HybridAutomaton feed_forward_product(int N) {
  std::vector<Component> parts;
  for (int i = 0; i < N; ++i) {
    Matrix A(2, 2), B(2, 1), C(1, 2), G(2, 1), H(1, 2);
    A << 0, 1, -kSpring, -kDamping;
    B << 0, (i == 0 ? 1.0 : kSpring);
    C << 1, 0;
    G << 0, 1;
    H << 0, 1;
    const LureSystem mass{.A = A, .B = B, .C = C, .G = G, .H = H};
    Component c{.name = "m" + std::to_string(i),
                .automaton = make_stick_slip_automaton(
                    LureInclusion{mass, std::make_shared<const SignMap>(-models::friction_chain_bound(i), models::friction_chain_bound(i))})};
    if (i > 0)
      c.input = [i](double, ConstVectorRef, const ComponentOutputs& y, VectorRef u) { u[0] = y[static_cast<std::size_t>(i - 1)][0]; };
    parts.push_back(std::move(c));
  }
  return couple(std::move(parts), 1).automaton;
}

json product_comparison(int max_n, double t_end, const EventDrivenOptions& o, int reps) {
  std::vector<json> rows;
  for (int N = 1; N <= max_n; ++N) {
    std::vector<double> cpu_product, cpu_contacts;
    long jumps_product = 0, jumps_contacts = 0;
    Vector x_product, x_contacts;
    const double b0 = bench::cpu_seconds();
    const HybridAutomaton product = feed_forward_product(N);
    const double build_s = bench::cpu_seconds() - b0;
    for (int r = 0; r < reps; ++r) {
      Context ctx = product.make_context(Vector::Zero(2 * N), 0.0, feed_forward_forcing);
      HybridArc arc;
      const double c0 = bench::cpu_seconds();
      const EventDrivenSummary s = simulate_event_driven(product, ctx, o, arc);
      cpu_product.push_back(bench::cpu_seconds() - c0);
      jumps_product = s.ok() ? s.jumps : -1;
      x_product = ctx.state();
    }
    const LureInclusion chain = feed_forward_chain(N);
    EventDrivenOptions per_contact = o;
    per_contact.interior_guard_checks = 0;  // the per-contact solver compares roots at step ends only
    ContactEventDriven solver(chain, per_contact);
    const ContactState start = solver.make_state(Vector::Zero(2 * N), 0.0, feed_forward_forcing);
    HybridArc arc;
    {
      ContactState s = start;
      solver.run(s, arc);  // warm-up
    }
    for (int r = 0; r < reps; ++r) {
      ContactState s = start;
      arc.clear();
      const double c0 = bench::cpu_seconds();
      const EventDrivenSummary sum = solver.run(s, arc);
      cpu_contacts.push_back(bench::cpu_seconds() - c0);
      jumps_contacts = sum.ok() ? sum.jumps : -1;
      x_contacts = s.x;
    }
    // The product's state is [q0 v0 q1 v1 ...] as well (components in order).
    const double distance = (x_product - x_contacts).cwiseAbs().maxCoeff();
    const double product_per_s = bench::median(cpu_product) / t_end, contacts_per_s = bench::median(cpu_contacts) / t_end;
    std::printf("feed-forward N=%d: couple() product (%.0f modes, build %.3f s) %9.3f ms per simulated s, %ld jumps; per-contact "
                "%7.3f ms, %ld jumps; ratio %.1f; final |dx| %.2g\n",
                N, std::pow(3.0, N), build_s, 1e3 * product_per_s, jumps_product, 1e3 * contacts_per_s, jumps_contacts,
                product_per_s / contacts_per_s, distance);
    rows.push_back({{"N", N}, {"product_modes", std::pow(3.0, N)}, {"product_build_cpu_s", build_s},
                    {"product_cpu_per_simulated_s", product_per_s}, {"product_jumps", jumps_product},
                    {"per_contact_cpu_per_simulated_s", contacts_per_s}, {"per_contact_jumps", jumps_contacts},
                    {"product_over_per_contact", product_per_s / contacts_per_s}, {"final_state_distance", distance}});
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string out = ".";
  int reps = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true, reps = 1;
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--reps" && i + 1 < argc) reps = std::stoi(argv[++i]);
    else {
      std::cerr << "usage: chain_scaling [--quick] [--out DIR] [--reps N]\n";
      return 2;
    }
  }
  const double t_end = quick ? 2.0 : 10.0, h = 1e-3, rtol = 1e-8, atol = 1e-10, max_step = 0.05;
  bench::make_output_directory(out, "chain_scaling");
  const std::vector<int> ns = quick ? std::vector<int>{1, 4, 16} : std::vector<int>{1, 2, 4, 8, 16, 32, 64};
  json doc;
  doc["machine"] = bench::machine_json();
  doc["settings"] = {{"t_end", t_end},           {"moreau_h", h},
                     {"event_driven_rtol", rtol}, {"event_driven_atol", atol},
                     {"event_driven_max_step", max_step}, {"repetitions", reps},
                     {"chain", "models::friction_chain_model: symmetric springs between neighbours and to both walls"}};
  std::vector<json> rows;
  std::vector<std::pair<int, double>> moreau_pts, event_pts;

  for (int N : ns) {
    const models::InclusionModel chain = models::friction_chain_model({.N = N});

    Measured mo;
    {
      MoreauOptions o;
      o.h = h;
      MoreauStepper stepper(chain.inclusion, o);
      NullSink nothing;
      for (int r = 0; r < reps && mo.ok; ++r) {
        MoreauState s = make_moreau_state(chain.inclusion, chain.x0, 0.0, chain.input);
        const double c0 = bench::cpu_seconds();
        const MoreauSummary sum = stepper.advance_to(t_end, s, nothing);
        mo.cpu.push_back(bench::cpu_seconds() - c0);
        mo.ok = sum.ok();
        mo.message = sum.brief_report();
        mo.events = sum.jumps;
        mo.x_final = s.x;
      }
      // The event log, from one untimed run with an events-only recorder.
      MoreauState s = make_moreau_state(chain.inclusion, chain.x0, 0.0, chain.input);
      HybridArc arc;
      ArcRecorder events_only(arc, chain.inclusion.map, chain.inclusion.state_dim(), 0);
      stepper.advance_to(t_end, s, events_only);
      mo.log = std::move(arc);
    }

    Measured ed;
    long region_vectors = 0, steps = 0, missed = 0, rhs = 0, jacobians = 0;
    try {
      EventDrivenOptions o;
      o.t_end = t_end;
      o.rtol = rtol;
      o.atol = atol;
      o.max_step = max_step;
      o.interior_guard_checks = 0;  // the per-contact solver compares roots at step ends only
      ContactEventDriven solver(chain.inclusion, o);
      const ContactState start = solver.make_state(chain.x0, 0.0, chain.input);
      HybridArc arc;
      {
        ContactState s = start;
        solver.run(s, arc);  // warm-up: CVODE is created, region vectors named
      }
      for (int r = 0; r < reps && ed.ok; ++r) {
        ContactState s = start;
        arc.clear();
        const double c0 = bench::cpu_seconds();
        const EventDrivenSummary sum = solver.run(s, arc);
        ed.cpu.push_back(bench::cpu_seconds() - c0);
        ed.ok = sum.ok();
        ed.message = sum.brief_report();
        ed.events = sum.jumps;
        ed.x_final = s.x;
        steps = sum.steps;
        missed = sum.interior_crossings;
        rhs = sum.rhs_evaluations;
        jacobians = sum.jacobian_evaluations;
      }
      ed.log = std::move(arc);
      region_vectors = solver.stats().region_vectors_visited;
    } catch (const std::exception& e) {
      ed.ok = false;
      ed.message = e.what();
    }

    const double mo_per_s = bench::median(mo.cpu) / t_end;
    json row_mo = {{"N", N}, {"paradigm", "moreau"}, {"h", h}, {"ok", mo.ok}, {"cpu_s", bench::stats(mo.cpu)},
                   {"cpu_per_simulated_s", mo_per_s}, {"phase_changes", mo.events}, {"repetitions", mo.cpu.size()}};
    if (!mo.ok) row_mo["message"] = mo.message;
    rows.push_back(row_mo);
    if (mo.ok) moreau_pts.emplace_back(N, mo_per_s);
    std::printf("chain N=%-3d moreau h=%.0e          cpu per simulated s %10.3f ms  (%ld phase changes, median of %zu)%s\n", N, h,
                1e3 * mo_per_s, mo.events, mo.cpu.size(), mo.ok ? "" : (" FAILED: " + mo.message).c_str());

    json row_ed = {{"N", N}, {"paradigm", "event_driven_per_contact"}, {"rtol", rtol}, {"ok", ed.ok}, {"phase_combinations", std::pow(3.0, N)},
                   {"region_vectors_visited", region_vectors}};
    if (!ed.cpu.empty()) {
      const double per_s = bench::median(ed.cpu) / t_end;
      const EventMatch match = match_events(ed.log, mo.log);
      const bool same_labels = match.same_sequence;
      const double worst_dt = same_labels ? match.max_gap : std::nan("");
      const double distance = ed.x_final.size() == mo.x_final.size() ? (ed.x_final - mo.x_final).cwiseAbs().maxCoeff() : std::nan("");
      row_ed["cpu_s"] = bench::stats(ed.cpu);
      row_ed["cpu_per_simulated_s"] = per_s;
      row_ed["events"] = ed.events;
      row_ed["cvode_steps"] = steps;
      row_ed["rhs_evaluations"] = rhs;
      row_ed["jacobian_evaluations"] = jacobians;
      row_ed["step_end_catches"] = missed;  // roots CVODE missed, caught by the step-end check
      row_ed["repetitions"] = ed.cpu.size();
      row_ed["same_event_labels_as_moreau"] = same_labels;
      if (same_labels) row_ed["max_event_time_difference_to_moreau"] = worst_dt;
      row_ed["distance_to_moreau_final"] = distance;
      std::printf("chain N=%-3d event-driven rtol=%.0e cpu per simulated s %10.3f ms  (%ld events, %ld CVODE steps, %ld region vectors "
                  "of 3^%d; labels %s Moreau's, max |dt| %.2g, final |dx| %.2g)%s\n",
                  N, rtol, 1e3 * per_s, ed.events, steps, region_vectors, N, same_labels ? "=" : "!=", worst_dt, distance,
                  ed.ok ? "" : (" FAILED: " + ed.message).c_str());
      if (ed.ok) event_pts.emplace_back(N, per_s);
    } else {
      std::printf("chain N=%-3d event-driven FAILED: %s\n", N, ed.message.c_str());
    }
    if (!ed.ok) row_ed["message"] = ed.message;
    rows.push_back(row_ed);
  }

  {
    EventDrivenOptions o;
    o.t_end = t_end;
    o.rtol = rtol;
    o.atol = atol;
    o.max_step = max_step;
    doc["product_comparison"] = product_comparison(quick ? 3 : 6, t_end, o, reps);
  }

  const double p_mo = fitted_exponent(moreau_pts, 4), p_ed = fitted_exponent(event_pts, 4);
  doc["runs"] = rows;
  doc["fitted_exponent_N_ge_4"] = {{"moreau", p_mo}, {"event_driven_per_contact", p_ed}};
  std::printf("fitted exponent p (cost ~ N^p, N >= 4): Moreau %.2f, event-driven %.2f\n", p_mo, p_ed);
  std::ofstream(out + "/chain_scaling.json") << doc.dump(2) << "\n";

  std::ofstream dat(out + "/chain_scaling.dat");
  dat << "# moreau: N cpu_per_simulated_s\n";
  for (auto [n, c] : moreau_pts) dat << n << " " << c << "\n";
  dat << "\n\n# event_driven (per contact)\n";
  for (auto [n, c] : event_pts) dat << n << " " << c << "\n";
  dat.close();
  const std::string script = out + "/chain_scaling.gp";
  std::ofstream g(script);
  char title_mo[64], title_ed[64];
  std::snprintf(title_mo, sizeof title_mo, "Moreau h = 1e-3 (p = %.2f)", p_mo);
  std::snprintf(title_ed, sizeof title_ed, "event-driven per contact (p = %.2f)", p_ed);
  const double anchor = moreau_pts.empty() ? 1.0 : moreau_pts.front().second;
  g << "set terminal pngcairo size 720,480 noenhanced\nset output '" << out << "/chain_scaling.png'\nset logscale xy\n"
    << "set xlabel 'N (masses = friction contacts)'\nset ylabel 'CPU s per simulated s (median)'\nset grid\nset key top left\n"
    << "set title 'symmetric friction chain: cost vs N (event-driven rtol = 1e-8)'\n"
    << "plot '" << out << "/chain_scaling.dat' index 0 with linespoints title '" << title_mo << "', '" << out
    << "/chain_scaling.dat' index 1 with linespoints title '" << title_ed << "', x*" << anchor
    << " dashtype 2 title 'linear in N', x*x*" << anchor << " dashtype 3 title 'quadratic in N'\n";
  g.close();
  if (!bench::run_gnuplot(script)) std::printf("gnuplot not run (not installed or failed)\n");
  std::printf("wrote %s/chain_scaling.json\n", out.c_str());
  return 0;
}
