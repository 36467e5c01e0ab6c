// Scaling: a chain of N masses with a Coulomb contact each (l = N), cost per simulated second
// versus N, for Moreau time-stepping and for the event-driven counterpart.
//
//   chain_scaling [--quick] [--out DIR] [--reps N]
//
// The chain is feed-forward: mass 0 is tied to the wall by a spring and forced, F(t) = 1.5 sin 2t;
// mass i > 0 is pulled by a spring towards mass i - 1 (force k (q_{i-1} - q_i)), damping c,
// friction bound 0.1 + 0.05 (i mod 3):
//   q_i'' = -k q_i - c q_i' + k q_{i-1} (i > 0) or + F(t) (i = 0) - lambda_i,  lambda_i in bound_i Sign(q_i')
// Feed-forward because couple(), which builds the event-driven model from one stick/slip automaton
// per contact, wires a component's input from EARLIER components only (a symmetric spring between
// neighbours would be refused as an algebraic loop, although it is not one). Both paradigms
// simulate this same system, so their costs compare. couple() enumerates the 3^N product modes
// up front and refuses more than 1e5 (N >= 11); the event-driven runs stop at N = event_max_n.
// Writes DIR/chain_scaling.json and DIR/chain_scaling.png (gnuplot).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "hysim/core/coupling.hpp"
#include "hysim/core/set_valued/diagonal_map.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using json = nlohmann::json;

namespace {

constexpr double kSpring = 1.0, kDamping = 0.05;

double bound(int i) { return 0.1 + 0.05 * (i % 3); }

void forcing(double t, VectorRef u) { u[0] = 1.5 * std::sin(2.0 * t); }

// The whole chain as one Lur'e inclusion, state [q0 v0 q1 v1 ...].
std::pair<LureSystem, DiagonalMap> moreau_chain(int N) {
  Matrix A = Matrix::Zero(2 * N, 2 * N), B = Matrix::Zero(2 * N, 1), G = Matrix::Zero(2 * N, N), H = Matrix::Zero(N, 2 * N);
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> contacts;
  for (int i = 0; i < N; ++i) {
    A(2 * i, 2 * i + 1) = 1.0;
    A(2 * i + 1, 2 * i) = -kSpring;
    A(2 * i + 1, 2 * i + 1) = -kDamping;
    if (i > 0) A(2 * i + 1, 2 * (i - 1)) = kSpring;
    G(2 * i + 1, i) = 1.0;
    H(i, 2 * i + 1) = 1.0;
    contacts.push_back(std::make_shared<const SignMap>(-bound(i), bound(i)));
  }
  B(1, 0) = 1.0;
  return {LureSystem{.A = A, .B = B, .C = Matrix::Zero(0, 2 * N), .G = G, .H = H}, DiagonalMap(contacts)};
}

// One stick/slip automaton per mass (input: F for mass 0, q_{i-1} otherwise; output q_i), coupled.
HybridAutomaton event_driven_chain(int N) {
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
                .automaton = make_stick_slip_automaton(mass, std::make_shared<const SignMap>(-bound(i), bound(i)))};
    if (i > 0)
      c.input = [i](double, ConstVectorRef, const ComponentOutputs& y, VectorRef u) { u[0] = y[static_cast<std::size_t>(i - 1)][0]; };
    parts.push_back(std::move(c));
  }
  return couple(std::move(parts), 1).automaton;
}

struct Measured {
  std::vector<double> cpu;
  bool ok = true;
  std::string message;
  Vector x_final;
  long events = 0;
};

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
  const double t_end = quick ? 2.0 : 10.0, h = 1e-3, rtol = 1e-8, atol = 1e-10;
  const std::vector<int> moreau_ns = quick ? std::vector<int>{1, 4, 16} : std::vector<int>{1, 2, 4, 8, 16, 32, 64};
  const int event_max_n = quick ? 4 : 8;
  json doc;
  doc["machine"] = bench::machine_json();
  doc["settings"] = {{"t_end", t_end}, {"moreau_h", h}, {"event_driven_rtol", rtol}, {"event_driven_atol", atol}, {"repetitions", reps},
                     {"event_driven_max_n", event_max_n}};
  std::vector<json> rows;
  std::ofstream dat(out + "/chain_scaling.dat");
  std::vector<std::pair<int, double>> moreau_pts, event_pts;
  std::vector<Vector> moreau_final(65);

  for (int N : moreau_ns) {
    const auto [system, map] = moreau_chain(N);
    MoreauOptions o;
    o.h = h;
    MoreauStepper stepper(system, map, o);
    NullSink nothing;
    Measured m;
    for (int r = 0; r < reps && m.ok; ++r) {
      MoreauState s = make_moreau_state(system, map, Vector::Zero(2 * N), 0.0, forcing);
      const double c0 = bench::cpu_seconds();
      const MoreauSummary sum = stepper.advance_to(t_end, s, nothing);
      m.cpu.push_back(bench::cpu_seconds() - c0);
      m.ok = sum.ok();
      m.message = sum.brief_report();
      m.events = sum.phase_changes;
      m.x_final = s.x;
    }
    moreau_final[static_cast<std::size_t>(N)] = m.x_final;
    const double per_s = bench::median(m.cpu) / t_end;
    std::printf("chain N=%-3d moreau h=%.0e         cpu per simulated s %10.3f ms  (%ld phase changes, median of %zu)%s\n", N, h, 1e3 * per_s,
                m.events, m.cpu.size(), m.ok ? "" : (" FAILED: " + m.message).c_str());
    rows.push_back({{"N", N}, {"paradigm", "moreau"}, {"h", h}, {"ok", m.ok}, {"cpu_s", bench::stats(m.cpu)}, {"cpu_per_simulated_s", per_s},
                    {"phase_changes", m.events}, {"repetitions", m.cpu.size()}});
    if (m.ok) moreau_pts.emplace_back(N, per_s);
  }

  for (int N = 1; N <= event_max_n; ++N) {
    Measured m;
    double build_s = 0.0;
    try {
      const double b0 = bench::cpu_seconds();
      const HybridAutomaton chain = event_driven_chain(N);
      build_s = bench::cpu_seconds() - b0;
      EventDrivenOptions o;
      o.t_end = t_end;
      o.rtol = rtol;
      o.atol = atol;
      for (int r = 0; r < reps && m.ok; ++r) {
        Context ctx = chain.make_context(Vector::Zero(2 * N), 0.0, forcing);
        HybridArc arc;
        const double c0 = bench::cpu_seconds();
        const EventDrivenSummary sum = simulate_event_driven(chain, ctx, o, arc);
        m.cpu.push_back(bench::cpu_seconds() - c0);
        m.ok = sum.ok();
        m.message = sum.brief_report();
        m.events = sum.jumps;
        m.x_final = ctx.state();
      }
    } catch (const std::exception& e) {
      m.ok = false;
      m.message = e.what();
    }
    json row = {{"N", N}, {"paradigm", "event_driven"}, {"rtol", rtol}, {"ok", m.ok}, {"product_modes", std::pow(3.0, N)}, {"build_cpu_s", build_s}};
    if (!m.cpu.empty()) {
      const double per_s = bench::median(m.cpu) / t_end;
      row["cpu_s"] = bench::stats(m.cpu);
      row["cpu_per_simulated_s"] = per_s;
      row["events"] = m.events;
      row["repetitions"] = m.cpu.size();
      // Sanity: the two paradigms simulate the same chain (Moreau's O(h) error sets the scale).
      if (m.ok && moreau_final[static_cast<std::size_t>(N)].size() == 2 * N)
        row["distance_to_moreau_final"] = (m.x_final - moreau_final[static_cast<std::size_t>(N)]).cwiseAbs().maxCoeff();
      std::printf("chain N=%-3d event_driven rtol=%.0e cpu per simulated s %10.3f ms  (%ld events, %.0f modes, build %.3f s)%s\n", N, rtol,
                  1e3 * per_s, m.events, std::pow(3.0, N), build_s, m.ok ? "" : (" FAILED: " + m.message).c_str());
      if (m.ok) event_pts.emplace_back(N, per_s);
    } else {
      std::printf("chain N=%-3d event_driven FAILED: %s\n", N, m.message.c_str());
      row["message"] = m.message;
    }
    rows.push_back(row);
  }
  doc["runs"] = rows;
  doc["event_driven_limit"] = "couple() enumerates 3^N product modes and refuses more than 1e5 (N >= 11); not run above N = " +
                              std::to_string(event_max_n);
  std::ofstream(out + "/chain_scaling.json") << doc.dump(2) << "\n";

  dat << "# moreau: N cpu_per_simulated_s\n";
  for (auto [n, c] : moreau_pts) dat << n << " " << c << "\n";
  dat << "\n\n# event_driven\n";
  for (auto [n, c] : event_pts) dat << n << " " << c << "\n";
  dat.close();
  const std::string script = out + "/chain_scaling.gp";
  std::ofstream g(script);
  g << "set terminal pngcairo size 720,480 noenhanced\nset output '" << out << "/chain_scaling.png'\nset logscale xy\n"
    << "set xlabel 'N (masses = friction contacts)'\nset ylabel 'CPU s per simulated s (median)'\nset grid\nset key top left\n"
    << "set title 'friction chain: cost vs N (Moreau h = 1e-3; event-driven rtol = 1e-8)'\n"
    << "plot '" << out << "/chain_scaling.dat' index 0 with linespoints title 'Moreau', '" << out
    << "/chain_scaling.dat' index 1 with linespoints title 'event-driven (3^N product modes)', x*" << (moreau_pts.empty() ? 1.0 : moreau_pts.front().second)
    << " dashtype 2 title 'linear in N'\n";
  g.close();
  if (!bench::run_gnuplot(script)) std::printf("gnuplot not run (not installed or failed)\n");
  std::printf("wrote %s/chain_scaling.json\n", out.c_str());
  return 0;
}
