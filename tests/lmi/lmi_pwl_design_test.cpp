// LMI design and verification of the PWL (beam) observer, Theorem II.1 / LMIs (4a)-(4b).
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdlib>

#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/observers/pwl_observer_design.hpp"

using namespace hysim;

TEST_CASE("scratch beam", "[lmi][pwl][.scratch]") {
  const auto beam = models::paper_beam();
  const auto sys = beam.system();
  PwlDesignOptions options;
  if (const char* k = std::getenv("KAPPA")) options.conditioning_bound = std::atof(k);
  if (const char* g = std::getenv("GAIN")) options.gain_bound = std::atof(g);
  if (std::getenv("NOBAL")) options.balance = false;
  auto v = verify_pwl_gains(sys, {beam.paper_L1, beam.paper_L2}, options);
  fmt::print("verify: {}\n{}\n", v.brief_report(), v.solver.brief_report());
  for (const auto& b : v.certificate.lmis) fmt::print("  {} lambda {:.4g} maxeig {:.3g} scale {:.3g} mu_limit {:.4g}\n", b.name, b.lambda, b.max_eigenvalue, b.scale, b.mu_limit);
  for (double a : v.certificate.closed_loop_abscissa) fmt::print("  abscissa {:.4g}\n", a);
  auto d = design_pwl_observer(sys, options);
  fmt::print("design: {}\n{}\n", d.brief_report(), d.solver.brief_report());
  for (const auto& L : d.L) fmt::print("  L = {}\n", fmt::join(L.reshaped().begin(), L.reshaped().end(), ", "));
  for (const auto& b : d.certificate.lmis) fmt::print("  {} lambda {:.4g} maxeig {:.3g} scale {:.3g} mu_limit {:.4g}\n", b.name, b.lambda, b.max_eigenvalue, b.scale, b.mu_limit);
  for (double a : d.certificate.closed_loop_abscissa) fmt::print("  abscissa {:.4g}\n", a);
  fmt::print("scaling {} omega {}\n", fmt::join(d.state_scaling.begin(), d.state_scaling.end(), ", "), d.time_scaling);
}

#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer_design.hpp"

TEST_CASE("scratch rotor", "[lmi][lure][.scratch]") {
  const auto rotor = models::paper_rotor();
  LureDesignOptions options;
  options.loop_slope = rotor.loop_slope;
  options.map_min_slope = rotor.loop_slope;
  if (const char* k = std::getenv("KAPPA")) options.conditioning_bound = std::atof(k);
  if (const char* g = std::getenv("GAIN")) options.gain_bound = std::atof(g);
  auto v = verify_lure_gains(rotor.system(), rotor.paper_L, rotor.paper_K, options);
  fmt::print("verify: {}\n{}\n", v.brief_report(), v.solver.brief_report());
  fmt::print("P = {}\n", fmt::join(v.certificate.P.reshaped().begin(), v.certificate.P.reshaped().end(), ", "));
  fmt::print("abscissa {:.4g} lminQ {:.4g}\n", v.certificate.closed_loop_abscissa, v.certificate.lambda_min_Q);
  auto d = design_lure_observer(rotor.system(), options);
  fmt::print("design: {}\n{}\n", d.brief_report(), d.solver.brief_report());
  fmt::print("L = {} K = {}\n", fmt::join(d.L.reshaped().begin(), d.L.reshaped().end(), ", "), fmt::join(d.K.reshaped().begin(), d.K.reshaped().end(), ", "));
}
