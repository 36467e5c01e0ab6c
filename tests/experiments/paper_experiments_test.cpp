// Virtual experiments on the paper's beam and rotor and the observers run over their logs: the
// estimate from a log against the coupled continuous plant + observer run on the same data, the
// log written and read back giving the same estimate, and gains read from design JSON re-checked.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hysim/core/errors.hpp"
#include "hysim/experiments/paper_experiments.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;
using namespace hysim::experiments;

TEST_CASE("paper experiments: the beam estimate from a noise-free nominal virtual log tracks the coupled continuous run (O(h))",
          "[experiments][paper][beam]") {
  const models::PaperBeam beam = models::paper_beam();
  const ObserverGains gains{.source = "paper", .L = {beam.paper_L1, beam.paper_L2}};
  const double t_end = 0.2;
  std::vector<double> gaps;
  for (const double rate : {1e4, 2e4}) {
    const VirtualExperiment run = run_virtual_experiment({.system = PaperSystem::beam, .t_end = t_end, .rate_hz = rate, .noise_std = 0.0});
    const LogEstimate est = estimate_on_log(PaperSystem::beam, run.log, gains);
    REQUIRE_FALSE(est.held);
    // Independently: plant + observer as one continuous hybrid automaton (no sampling at all).
    const HybridAutomaton coupled = couple_pwl_plant_and_observer(PwlSystem::from(beam.system()), gains.L).automaton;
    Vector z0(12);
    z0 << beam.x0, beam.xhat0;
    Context ctx = coupled.make_context("mode1|mode2", z0);
    ctx.set_input([&beam](double t, VectorRef u) { u[0] = beam.input(t); });
    EventDrivenOptions options;
    options.t_end = t_end;
    options.rtol = 1e-10;
    options.atol = 1e-14;
    options.output_interval = 1.0 / rate;
    HybridArc arc;
    REQUIRE(simulate_event_driven(coupled, ctx, options, arc).ok());
    double gap = 0.0, peak = 0.0;
    std::size_t matched = 0;
    for (std::size_t i = 0; i < arc.size(); ++i) {
      const double k = arc.time(i) * rate;
      const long r = std::lround(k);
      if (std::abs(k - double(r)) > 1e-6 || r >= est.trace.time.size()) continue;
      const double yhat2_coupled = (beam.C2 * arc.state(i).tail(6))(0);
      const double yhat2_log = (beam.C2 * est.trace.estimates.col(r))(0);
      gap = std::max(gap, std::abs(yhat2_log - yhat2_coupled));
      peak = std::max(peak, std::abs(yhat2_coupled));
      ++matched;
    }
    REQUIRE(matched >= static_cast<std::size_t>(t_end * rate));
    INFO("rate " << rate << ": max |yhat2_log - yhat2_coupled| = " << gap << ", peak " << peak);
    CHECK(gap < 0.01 * peak);
    gaps.push_back(gap);
  }
  // The gap is the sampling's (hold of u and y, switch at the next sample): it halves with h.
  INFO("gap ratio " << gaps[0] / gaps[1]);
  CHECK(gaps[0] / gaps[1] > 1.6);
  CHECK(gaps[0] / gaps[1] < 2.5);
}

TEST_CASE("paper experiments: a virtual log written and read back gives the same estimate, a non-uniform log is held and said so",
          "[experiments][paper][beam]") {
  const models::PaperBeam beam = models::paper_beam();
  const ObserverGains gains{.source = "paper", .L = {beam.paper_L1, beam.paper_L2}};
  const VirtualExperiment run = run_virtual_experiment({.system = PaperSystem::beam, .t_end = 0.05, .rate_hz = 1e4,
                                                        .perturb = {{"K_r", 2.0}}, .seed = 3});
  REQUIRE(run.perturbation.parameters.size() == 1);
  CHECK(std::abs(run.perturbation.parameters[0].deviation_percent) <= 2.0);
  const auto path = std::filesystem::temp_directory_path() / "hysim_paper_experiment_test.csv";
  write_experiment_log(path, run.log);
  const ExperimentLog back = read_experiment_log(path, run.spec);
  std::filesystem::remove(path);
  const LogEstimate a = estimate_on_log(PaperSystem::beam, run.log, gains);
  const LogEstimate b = estimate_on_log(PaperSystem::beam, back, gains);
  CHECK((a.trace.estimates.array() == b.trace.estimates.array()).all());

  ExperimentLog sparse = back;  // drop every third sample after the first 100: non-uniform
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < back.time.size(); ++k)
    if (k < 100 || k % 3 != 0) keep.push_back(k);
  sparse.time = back.time(keep);
  sparse.inputs = back.inputs(Eigen::all, keep);
  sparse.outputs = back.outputs(Eigen::all, keep);
  sparse.validation = back.validation(Eigen::all, keep);
  sparse.lines.clear();
  for (Eigen::Index k : keep) sparse.lines.push_back(back.lines[static_cast<std::size_t>(k)]);
  const LogEstimate held = estimate_on_log(PaperSystem::beam, sparse, gains);
  CHECK(held.held);
  CHECK(held.hold.repeated > 0);
  CHECK(held.trace.time.size() == back.time.size());
}

TEST_CASE("paper experiments: the virtual rotor's encoders quantise to 1e-3 rad and its velocities come from filtered differences",
          "[experiments][paper][rotor]") {
  const VirtualExperiment run = run_virtual_experiment({.system = PaperSystem::rotor, .t_end = 2.0});
  CHECK(run.options.resolution == 1e-3);
  CHECK(run.log.columns.validation == std::vector<std::string>{"x2", "x3"});
  // x1 is the difference of two quantised angles: a multiple of 1e-3 (to rounding).
  for (Eigen::Index k = 0; k < run.log.time.size(); ++k) {
    const double q = run.log.outputs(0, k) / 1e-3;
    REQUIRE(std::abs(q - std::round(q)) < 1e-6);
  }
  const ObserverGains gains = paper_gains(PaperSystem::rotor);
  REQUIRE(gains.certified);
  const LogEstimate est = estimate_on_log(PaperSystem::rotor, run.log, gains);
  const RotorComparison c = compare_rotor(run.log, est, gains);
  // From xhat0 = (3, 3, 3) the error shrinks by orders of magnitude over 2 s.
  const double e0 = (est.trace.estimates.col(0) - Eigen::Vector3d(run.log.outputs(0, 0), run.log.validation(0, 0), run.log.validation(1, 0))).squaredNorm();
  CHECK(c.final_squared_error < 1e-2 * e0);
}

namespace {

nlohmann::json column_array(const Matrix& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) a.push_back(m(i, 0));
  return a;
}

// A gains file as `hysim design beam --json` writes it: the gains and the design's certificate.
nlohmann::json beam_design_file(const ObserverGains& designed) {
  const PwlObserverDesign d = design_pwl_observer(PwlSystem::from(models::paper_beam().system()));
  REQUIRE(d.ok());
  REQUIRE(d.L[0] == designed.L[0]);
  nlohmann::json P = nlohmann::json::array();
  for (Eigen::Index r = 0; r < d.certificate.P.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < d.certificate.P.cols(); ++c) row.push_back(d.certificate.P(r, c));
    P.push_back(row);
  }
  return {{"system", "beam"},
          {"gains", {{"L1", column_array(d.L[0])}, {"L2", column_array(d.L[1])}}},
          {"certificate", {{"P", P}, {"mu", d.certificate.mu}, {"lambda1", d.certificate.lmis.at(0).lambda},
                           {"lambda2", d.certificate.lmis.at(1).lambda}}}};
}

}  // namespace

TEST_CASE("paper experiments: a gains file's certificate is re-checked, a false one refused, gains without one verified",
          "[experiments][paper][gains]") {
  const models::PaperBeam beam = models::paper_beam();
  const ObserverGains designed = designed_gains(PaperSystem::beam);
  REQUIRE(designed.certified);
  nlohmann::json file = beam_design_file(designed);

  // The design's own file: its certificate holds, re-checked from the model, not an LMI solve.
  const ObserverGains read = gains_from_json(PaperSystem::beam, file.dump(), "g.json");
  CHECK(read.certified);
  CHECK(read.certificate_given);
  CHECK(read.L == designed.L);
  CHECK(read.bound.rate == Approx(designed.bound.rate).epsilon(1e-9));

  // One entry of L1 changed: the certificate no longer holds; load_gains refuses the file.
  file["gains"]["L1"][0] = 1e6;
  const ObserverGains tampered = gains_from_json(PaperSystem::beam, file.dump(), "g.json");
  CHECK_FALSE(tampered.certified);
  CHECK_THAT(tampered.certificate, Catch::Contains("certificate FAILS the re-check"));
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "hysim_tampered_gains.json";
  std::ofstream(path) << file.dump();
  CHECK_THROWS_WITH(load_gains(PaperSystem::beam, path.string()), Catch::Contains("refusing gains whose certificate is false"));

  // The paper's gains written by hand, no certificate: verified by an LMI solve, which they fail
  // ((4a)-(4b) do not hold for them); they are loaded, as not certified, exactly as "paper" is.
  const nlohmann::json plain = {{"gains", {{"L1", column_array(beam.paper_L1)}, {"L2", column_array(beam.paper_L2)}}}};
  std::ofstream(path) << plain.dump();
  const ObserverGains hand = load_gains(PaperSystem::beam, path.string());
  const ObserverGains paper = paper_gains(PaperSystem::beam);
  CHECK_FALSE(hand.certificate_given);
  CHECK_FALSE(hand.certified);
  CHECK(hand.certified == paper.certified);
  CHECK(hand.failure == paper.failure);
  std::filesystem::remove(path);

  // Malformed files name the problem.
  CHECK_THROWS_WITH(gains_from_json(PaperSystem::beam, "{not json", "g.json"), Catch::Contains("g.json: not JSON"));
  CHECK_THROWS_WITH(gains_from_json(PaperSystem::beam, R"({"system": "rotor"})", "g.json"), Catch::Contains("not beam"));
  CHECK_THROWS_WITH(gains_from_json(PaperSystem::beam, R"({"system": "beam", "gains": {}})", "g.json"),
                    Catch::Contains("holds no gains"));
  CHECK_THROWS_WITH(gains_from_json(PaperSystem::beam, R"({"L1": [1, 2, 3, 4, 5, 6], "L2": [1, 2, 3, 4, 5, 6]})", "g.json"),
                    Catch::Contains("a gains file holds them as {\"gains\": {\"L1\""));
  CHECK_THROWS_WITH(gains_from_json(PaperSystem::beam, R"({"gains": {"L1": [1, 2, 3], "L2": [1, 2, 3, 4, 5, 6]}})", "g.json"),
                    Catch::Contains("gain 'L1' has 3 entries, expected 6x1"));
  CHECK_THROWS_WITH(gains_from_json(PaperSystem::rotor, R"({"gains": {"L": [1, 2, 3]}})", "g.json"), Catch::Contains("no gain 'K'"));
  CHECK_THROWS_WITH(load_gains(PaperSystem::rotor, "/no/such/gains.json"), Catch::Contains("cannot read"));
}

TEST_CASE("paper experiments: a rate or duration of 0 and a negative noise or resolution are refused and never taken for the defaults",
          "[experiments][paper][errors]") {
  // Unset options take each system's defaults.
  const VirtualExperimentOptions beam = VirtualExperimentOptions{.system = PaperSystem::beam}.resolved();
  CHECK(beam.t_end == 1.0);
  CHECK(beam.rate_hz == 1e4);
  CHECK(beam.noise_std == 1e-6);
  CHECK(beam.resolution == 0.0);
  const VirtualExperimentOptions rotor = VirtualExperimentOptions{.system = PaperSystem::rotor}.resolved();
  CHECK(rotor.t_end == 10.0);
  CHECK(rotor.rate_hz == 1e3);
  CHECK(rotor.noise_std == 0.0);
  CHECK(rotor.resolution == 1e-3);
  // A value given is that value, checked, whatever it is; 0 is no sentinel. Each message names the option.
  for (const PaperSystem system : {PaperSystem::beam, PaperSystem::rotor}) {
    VirtualExperimentOptions o{.system = system};
    o.rate_hz = 0.0;
    CHECK_THROWS_WITH(o.resolved(), Catch::Contains("--rate: 0 is not a positive rate"));
    o = {.system = system};
    o.t_end = 0.0;
    CHECK_THROWS_WITH(o.resolved(), Catch::Contains("--t-end: 0 is not a positive time"));
    o = {.system = system};
    o.noise_std = -1.0;
    CHECK_THROWS_WITH(o.resolved(), Catch::Contains("--noise"));
    o = {.system = system};
    o.resolution = -1.0;
    CHECK_THROWS_WITH(o.resolved(), Catch::Contains("--resolution"));
    // 0 noise and 0 resolution mean what they say: none.
    o = {.system = system};
    o.noise_std = 0.0;
    o.resolution = 0.0;
    const VirtualExperimentOptions quiet = o.resolved();
    CHECK(quiet.noise_std == 0.0);
    CHECK(quiet.resolution == 0.0);
  }
}
