#include "hysim/runs/observe_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ostream>

#include "hysim/core/errors.hpp"
#include "hysim/experiments/output_file.hpp"

namespace hysim::runs {
namespace {

using nlohmann::json;

json vector_json(const Vector& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json error_norms_at(const std::vector<double>& t, const std::vector<double>& ee) {
  json out = json::object();
  for (const char* label : {"1", "2", "3.7", "5", "10"}) {
    const double at = std::stod(label);
    const double last_step = t.size() > 1 ? t[t.size() - 1] - t[t.size() - 2] : 0.0;
    if (t.empty() || at > t.back() + last_step + 1e-12) continue;  // a horizon not a multiple of h ends early
    std::size_t best = 0;
    for (std::size_t i = 1; i < t.size(); ++i)
      if (std::abs(t[i] - at) < std::abs(t[best] - at)) best = i;
    out[label] = ee[best];
  }
  return out;
}

std::string mode_word(ObserverIntegration c) { return std::string(to_string(c)); }

}  // namespace

json beam_json(const BeamOutcome& o) {
  const PwlExperimentResult& r = o.result;
  json modes = json::object();
  for (const auto& [name, seconds] : r.mode_time_s) modes[name] = seconds;
  std::vector<double> ee;
  for (std::size_t i = 0; i < r.t.size(); ++i) ee.push_back((r.x[i] - r.xhat[i]).squaredNorm());
  return {{"system", "beam"},
          {"mode", mode_word(o.request.integration)},
          {"h", o.h},
          {"t_end", o.t_end},
          {"gains", o.request.gains},
          {"gains_certified", o.gains.certified},
          {"bound_holds", r.bound_holds},
          {"max_error_to_bound_ratio", r.max_bound_ratio},
          {"bound", {{"prefactor", o.gains.certified ? o.gains.bound.prefactor : 0.0}, {"rate", o.gains.certified ? o.gains.bound.rate : 0.0}}},
          {"settling_time_s", r.settling_time_s},
          {"settling_time_definition", "last time |e_o| = |yhat2 - y2| exceeds 1 % of its peak over the run"},
          {"error_norm_sq_at", error_norms_at(r.t, ee)},
          {"mode_time_s", modes},
          {"plant_switches", r.plant_switches},
          {"observer_switches", r.observer_switches},
          {"first_plant_switch_s", r.plant_switch_times.empty() ? json(nullptr) : json(r.plant_switch_times.front())},
          {"first_observer_switch_s",
           r.observer_switch_times.empty() ? json(nullptr) : json(r.observer_switch_times.front())},
          {"final_abs_e_o", r.e_o.empty() ? 0.0 : std::abs(r.e_o.back())},
          {"wall_time_s", r.wall_time_s},
          {"solver", r.solver_report},
          {"findings", o.findings}};
}

json rotor_json(const RotorOutcome& o) {
  const LureExperimentResult& r = o.result;
  const StickSlipCycle& c = r.stick_slip;
  json cycle = {{"complete", c.complete},
                {"period_s", c.complete ? json(c.period_s) : json(nullptr)},
                {"stick_duration_s", c.complete ? json(c.stick_duration_s) : json(nullptr)},
                {"stick_entries_s", c.stick_entries},
                {"stick_exits_s", c.stick_exits}};
  json gains = {{"L", vector_json(o.gains.L.at(0).col(0))}, {"K", vector_json(o.gains.K.col(0))}};
  return {{"system", "rotor"},
          {"mode", mode_word(o.request.integration)},
          {"h", o.h},
          {"t_end", o.t_end},
          {"gains", o.request.gains},
          {"gain_values", gains},
          {"gains_certified", o.gains.certified},
          {"loop_slope", r.loop_slope},
          {"error_norm_sq_at", error_norms_at(r.t, r.error_norm_sq)},
          {"bound_holds", r.bound_holds},
          {"max_error_to_bound_ratio", r.max_bound_ratio},
          {"bound", {{"prefactor", o.gains.certified ? o.gains.bound.prefactor : 0.0}, {"rate", o.gains.certified ? o.gains.bound.rate : 0.0}}},
          {"printed_eq12_rate", o.printed_rate},
          {"printed_eq12_exceeded", r.printed_bound_exceeded},
          {"stick_slip", cycle},
          {"plant_switches", r.plant_switches},
          {"observer_switches", r.observer_switches},
          {"wall_time_s", r.wall_time_s},
          {"solver", r.solver_report},
          {"findings", o.findings}};
}

void write_beam_csv(const std::string& path, const BeamOutcome& o) {
  experiments::OutputFile file("--out", path);
  file.commit([&](std::ostream& out) {
    const PwlExperimentResult& r = o.result;
    out << "t,y2,yhat2,e_o,q_mid,qhat_mid,error_mode\n";
    for (std::size_t i = 0; i < r.t.size(); ++i)
      out << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", r.t[i], r.y_validation[i], r.yhat_validation[i],
                         r.e_o[i], r.x[i][0], r.xhat[i][0], r.error_mode[i]);
  });
}

void write_rotor_csv(const std::string& path, const RotorOutcome& o) {
  experiments::OutputFile file("--out", path);
  file.commit([&](std::ostream& out) {
    const LureExperimentResult& r = o.result;
    const Eigen::Index n = r.x.empty() ? 0 : r.x.front().size();
    out << "t";
    for (Eigen::Index k = 1; k <= n; ++k) out << ",x" << k;
    for (Eigen::Index k = 1; k <= n; ++k) out << ",xhat" << k;
    out << ",ete,bound\n";
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      out << fmt::format("{:.9g}", r.t[i]);
      for (Eigen::Index k = 0; k < n; ++k) out << fmt::format(",{:.9g}", r.x[i][k]);
      for (Eigen::Index k = 0; k < n; ++k) out << fmt::format(",{:.9g}", r.xhat[i][k]);
      out << fmt::format(",{:.9g},{:.9g}\n", r.error_norm_sq[i], r.bound[i]);
    }
  });
}

}  // namespace hysim::runs
