// Certified common-gain observers for the finite-element beam without an SDP
// (pwl_circle_design.hpp): for modal reductions of 3, 6, 12, 24 modes (6 ... 48 states) and the
// full 112-mode, 224-state model, the circle design's alpha and solve time, and for the
// reductions CSDP's largest alpha for the same gain (verify_pwl_gains_rate, kappa as given).
//
//   circle_certificate [--sdp-max-states N] [--kappa K]     (defaults 48 and 1e4)
//
// Prints one line per order; wall-clock times on a shared machine.
#include <fmt/format.h>

#include <cstdlib>
#include <cstring>

#include "hysim/models/fe_beam.hpp"
#include "hysim/observers/pwl_circle_design.hpp"

using namespace hysim;

int main(int argc, char** argv) {
  int sdp_max_states = 48;
  double kappa = 1e4;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--sdp-max-states") == 0) sdp_max_states = std::atoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--kappa") == 0) kappa = std::atof(argv[i + 1]);
    else {
      fmt::print(stderr, "usage: circle_certificate [--sdp-max-states N] [--kappa K]\n");
      return 2;
    }
  }
  const models::FeBeam beam = models::fe_beam();
  fmt::print("{:>6} {:>6} {:>10} {:>22} {:>9} {:>10} {:>10} {:>8}  verdicts\n", "modes", "states", "alpha", "bracket", "time_s",
             "sdp_alpha", "sdp_time_s", "rel_diff");
  for (int modes : {3, 6, 12, 24, beam.dof()}) {
    const PwlSystem plant = PwlSystem::from(beam.modal_reduction(modes));
    const CircleObserverDesign d = design_pwl_observer_circle(plant);
    std::string sdp = "-", sdp_time = "-", diff = "-", verdict = std::string(to_string(d.design.status));
    if (plant.state_dim() <= sdp_max_states && !d.design.L.empty()) {
      PwlDesignOptions options;
      options.conditioning_bound = kappa;
      const PwlObserverDesign v = verify_pwl_gains_rate(plant, d.design.L, options);
      sdp = v.ok() ? fmt::format("{:.6g}", v.certificate.alpha) : "none";
      sdp_time = fmt::format("{:.3f}", v.solve_time_s);
      if (v.ok() && d.ok()) diff = fmt::format("{:+.2e}", (d.design.certificate.alpha - v.certificate.alpha) / v.certificate.alpha);
      verdict += std::string(" / CSDP ") + std::string(to_string(v.status));
    }
    fmt::print("{:>6} {:>6} {:>10.6g} [{:>9.6g}, {:>9.6g}] {:>9.3f} {:>10} {:>10} {:>8}  {}\n", modes, plant.state_dim(),
               d.ok() ? d.design.certificate.alpha : 0.0, d.search.alpha_feasible, d.search.alpha_infeasible, d.design.solve_time_s, sdp,
               sdp_time, diff, verdict);
    if (!d.ok()) fmt::print("       {}\n", d.design.message);
  }
}
