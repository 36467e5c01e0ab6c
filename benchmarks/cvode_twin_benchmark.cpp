// Event-driven overhead against hand-written raw CVODE twins (BDF, dense linear solver, analytic
// Jacobian, the same guards as CVODE root functions with directions, CVodeReInit after every
// switch, CV_NORMAL; no in-step guard checks):
//  - the rotor plant (stick/slip automaton, u = 2 V, 20 s, rtol 1e-10, atol 1e-12);
//  - the beam plant + PWL observer (12 states, product of couple_pwl_plant_and_observer, 0.5 s).
// hysim runs with its default in-step checks (4 dense-output points per step, adaptive) and with
// them off. "agreement": max |x_hysim - x_twin| at the end (the beam: relative to max |x_twin|);
// steps / rhs / g_evals are CVODE's counters; unsampled_steps: steps hysim's sufficiency test let
// go without interior guard samples.
//   cvode_twin_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <stdexcept>

#include "hysim/core/input.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

namespace {

constexpr double kEnd = 20.0, kRtol = 1e-10, kAtol = 1e-12;

// x = [x1, x2, x3]: x1' = x2 - x3, x2' = (k_m u - k x1 - b_up x2)/J_u, x3' = (k x1 - T)/J_l,
// T = T_fl(x3) slipping, T = k x1 (the required multiplier) stuck.
struct RawRotor {
  models::RotorParameters p;
  double u = 2.0;
  int mode = 0;  // +1 slip+, 0 stick, -1 slip-

  double friction(double v, int side) const {  // the slip branch of side (+1 / -1) of T_fl
    const double a = side * v;  // continued across 0 by the branch's formula
    return side * (p.T_sl + p.T_1 * std::tanh(0.5 * p.w_1 * a) + p.T_2 * std::tanh(0.5 * p.w_2 * a)) + p.b_l * v;
  }
  double dfriction(double v, int side) const {
    const double a = side * v, t1 = std::tanh(0.5 * p.w_1 * a), t2 = std::tanh(0.5 * p.w_2 * a);
    return p.T_1 * 0.5 * p.w_1 * (1 - t1 * t1) + p.T_2 * 0.5 * p.w_2 * (1 - t2 * t2) + p.b_l;
  }
  double required(const double* x) const { return p.k_theta * x[0]; }

  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
    const auto& r = *static_cast<const RawRotor*>(data);
    const double* x = N_VGetArrayPointer(y);
    double* f = N_VGetArrayPointer(ydot);
    f[0] = x[1] - x[2];
    f[1] = (r.p.k_m * r.u - r.p.k_theta * x[0] - r.p.b_up * x[1]) / r.p.J_u;
    f[2] = r.mode == 0 ? 0.0 : (r.p.k_theta * x[0] - r.friction(x[2], r.mode)) / r.p.J_l;
    return 0;
  }
  static int jac(sunrealtype, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
    const auto& r = *static_cast<const RawRotor*>(data);
    const double* x = N_VGetArrayPointer(y);
    SUNMatZero(J);
    SM_ELEMENT_D(J, 0, 1) = 1.0;
    SM_ELEMENT_D(J, 0, 2) = -1.0;
    SM_ELEMENT_D(J, 1, 0) = -r.p.k_theta / r.p.J_u;
    SM_ELEMENT_D(J, 1, 1) = -r.p.b_up / r.p.J_u;
    if (r.mode != 0) {
      SM_ELEMENT_D(J, 2, 0) = r.p.k_theta / r.p.J_l;
      SM_ELEMENT_D(J, 2, 2) = -r.dfriction(x[2], r.mode) / r.p.J_l;
    }
    return 0;
  }
  // stick: [lambda_req - T_sl (rising -> slip+), lambda_req + T_sl (falling -> slip-)]; slip: [v].
  static int roots(sunrealtype, N_Vector y, sunrealtype* g, void* data) {
    const auto& r = *static_cast<const RawRotor*>(data);
    const double* x = N_VGetArrayPointer(y);
    if (r.mode == 0) {
      g[0] = r.required(x) - r.p.T_sl;
      g[1] = r.required(x) + r.p.T_sl;
    } else {
      g[0] = x[2];
      g[1] = 1.0;  // inactive
    }
    return 0;
  }
};

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what);
}

struct TwinStats {
  long steps = 0, rhs = 0, roots = 0;
};

void add_stats(void* mem, TwinStats& stats) {
  long steps = 0, rhs = 0, roots = 0;
  CVodeGetNumSteps(mem, &steps);
  CVodeGetNumRhsEvals(mem, &rhs);
  CVodeGetNumGEvals(mem, &roots);
  stats.steps += steps, stats.rhs += rhs, stats.roots += roots;
}

// One 20 s run; returns the number of switches, x the final state.
long raw_cvode_run(RawRotor& r, double x_out[3], TwinStats* stats = nullptr) {
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(3, ctx);
  double* x = N_VGetArrayPointer(y);
  x[0] = x[1] = x[2] = 0.0;
  r.mode = 0;  // x0 = 0, u = 2: stuck (k x1 = 0 lies in [-T_sl, T_sl])
  SUNMatrix A = SUNDenseMatrix(3, 3, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  void* mem = CVodeCreate(CV_BDF, ctx);
  check(CVodeInit(mem, RawRotor::rhs, 0.0, y), "init");
  check(CVodeSetUserData(mem, &r), "user data");
  check(CVodeSStolerances(mem, kRtol, kAtol), "tolerances");
  check(CVodeSetLinearSolver(mem, LS, A), "linear solver");
  check(CVodeSetJacFn(mem, RawRotor::jac), "jacobian");
  check(CVodeSetMaxNumSteps(mem, 1000000), "max steps");
  check(CVodeRootInit(mem, 2, RawRotor::roots), "roots");
  check(CVodeSetNoInactiveRootWarn(mem), "warn");
  check(CVodeSetStopTime(mem, kEnd), "stop time");
  int directions[2] = {1, -1};
  check(CVodeSetRootDirection(mem, directions), "directions");
  long switches = 0;
  double t = 0.0;
  while (t < kEnd) {
    const int flag = CVode(mem, kEnd, y, &t, CV_NORMAL);
    check(flag, "CVode");
    if (flag != CV_ROOT_RETURN) break;
    int found[2] = {0, 0};
    CVodeGetRootInfo(mem, found);
    if (r.mode == 0) {
      r.mode = found[0] ? 1 : -1;
    } else {
      // v reached 0: stick if the required multiplier lies in [-T_sl, T_sl], else reverse.
      const double lam = r.required(x);
      if (std::abs(lam) <= r.p.T_sl) r.mode = 0, x[2] = 0.0;
      else r.mode = -r.mode;
    }
    if (r.mode == 0) directions[0] = 1, directions[1] = -1;
    else directions[0] = r.mode == 1 ? -1 : 1, directions[1] = 0;
    if (stats) add_stats(mem, *stats);  // CVodeReInit zeroes CVODE's counters
    check(CVodeReInit(mem, t, y), "reinit");
    check(CVodeSetRootDirection(mem, directions), "directions");
    ++switches;
  }
  for (int i = 0; i < 3; ++i) x_out[i] = x[i];
  if (stats) add_stats(mem, *stats);
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return switches;
}

void rotor_raw_cvode(benchmark::State& state) {
  RawRotor r;
  r.p = models::paper_rotor().parameters;
  r.u = models::paper_rotor().input_voltage;
  double x[3];
  long switches = 0;
  for (auto _ : state) {
    switches = raw_cvode_run(r, x);
    benchmark::DoNotOptimize(x);
  }
  state.counters["switches"] = static_cast<double>(switches);
  TwinStats stats;
  raw_cvode_run(r, x, &stats);
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs);
  state.counters["g_evals"] = static_cast<double>(stats.roots);
}

void rotor_hysim_event_driven(benchmark::State& state) {
  const models::PaperRotor rotor = models::paper_rotor();
  const HybridAutomaton automaton = make_stick_slip_automaton(rotor.inclusion());
  const Vector u = Vector::Constant(1, rotor.input_voltage);
  EventDrivenOptions o;
  o.t_end = kEnd;
  o.rtol = kRtol;
  o.atol = kAtol;
  o.interior_guard_checks = static_cast<int>(state.range(0));
  Vector x;
  EventDrivenSummary summary;
  for (auto _ : state) {
    Context ctx = automaton.make_context(rotor.x0, 0.0, constant_input(u));
    HybridArc arc;
    summary = simulate_event_driven(automaton, ctx, o, arc);
    x = ctx.state();
    benchmark::DoNotOptimize(x.data());
  }
  RawRotor r;
  r.p = rotor.parameters;
  r.u = rotor.input_voltage;
  double xt[3];
  state.counters["twin_switches"] = static_cast<double>(raw_cvode_run(r, xt));
  state.counters["switches"] = static_cast<double>(summary.jumps);
  state.counters["steps"] = static_cast<double>(summary.steps);
  state.counters["rhs"] = static_cast<double>(summary.rhs_evaluations);
  state.counters["g_evals"] = static_cast<double>(summary.root_function_calls);
  state.counters["unsampled_steps"] = static_cast<double>(summary.steps_without_interior_checks);
  state.counters["agreement"] = (x - Eigen::Map<Eigen::Vector3d>(xt)).cwiseAbs().maxCoeff();
}

// The beam plant and its PWL observer (Doris et al. 2008, Fig. 3), z = [x; xhat], 12 states:
//   x'    = A_p x + B u(t),                                 p = 1 if H^T x <= 0 else 2
//   xhat' = A_o xhat + B u(t) + L_o (C x - C xhat),         o = 1 if H^T xhat <= 0 else 2
// with the analytic Jacobian [[A_p, 0], [L_o C, A_o - L_o C]] and the guards of hysim's product
// automaton as CVODE root functions: in region 1 the slack H^T x rising (enter_mode2), in region 2
// the slack -H^T x rising (enter_mode1), for the plant and for the observer. No resets; CVodeReInit
// after every switch.
constexpr double kBeamEnd = 0.5;

struct RawBeam {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  Mat6 A[2], A_cl[2];  // A_j and A_j - L_j C
  Vec6 B, H;
  Vec6 L[2];
  Eigen::Matrix<double, 1, 6> C;
  double u0 = 0.0, omega = 0.0;
  int plant = 0, observer = 0;  // region index 0 (H^T x <= 0) or 1

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    const auto& r = *static_cast<const RawBeam*>(data);
    Eigen::Map<const Vec6> x(N_VGetArrayPointer(y)), xhat(N_VGetArrayPointer(y) + 6);
    Eigen::Map<Vec6> dx(N_VGetArrayPointer(ydot)), dxhat(N_VGetArrayPointer(ydot) + 6);
    const double u = r.u0 * std::sin(r.omega * t);
    dx.noalias() = r.A[r.plant] * x;
    dx += r.B * u;
    dxhat.noalias() = r.A_cl[r.observer] * xhat;
    dxhat += r.B * u + r.L[r.observer] * r.C.dot(x);
    return 0;
  }
  static int jac(sunrealtype, N_Vector, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
    const auto& r = *static_cast<const RawBeam*>(data);
    Eigen::Map<Eigen::Matrix<double, 12, 12>> j(SM_DATA_D(J));
    j.setZero();
    j.topLeftCorner<6, 6>() = r.A[r.plant];
    j.bottomLeftCorner<6, 6>().noalias() = r.L[r.observer] * r.C;
    j.bottomRightCorner<6, 6>() = r.A_cl[r.observer];
    return 0;
  }
  static int roots(sunrealtype, N_Vector y, sunrealtype* g, void* data) {
    const auto& r = *static_cast<const RawBeam*>(data);
    Eigen::Map<const Vec6> x(N_VGetArrayPointer(y)), xhat(N_VGetArrayPointer(y) + 6);
    g[0] = r.plant == 0 ? r.H.dot(x) : -r.H.dot(x);
    g[1] = r.observer == 0 ? r.H.dot(xhat) : -r.H.dot(xhat);
    return 0;
  }
};

RawBeam make_raw_beam() {
  const models::PaperBeam beam = models::paper_beam();
  const BimodalPwlSystem plant = beam.system();
  RawBeam r;
  r.A[0] = plant.A1;
  r.A[1] = plant.A2;
  r.B = plant.B.col(0);
  r.C = plant.C.row(0);
  r.H = plant.H;
  r.L[0] = beam.paper_L1.col(0);
  r.L[1] = beam.paper_L2.col(0);
  for (int j = 0; j < 2; ++j) r.A_cl[j] = r.A[j] - r.L[j] * r.C;
  r.u0 = beam.excitation_amplitude_N;
  r.omega = 2.0 * M_PI * beam.excitation_frequency_hz;
  return r;
}

// One kBeamEnd run of the twin; returns the number of switches, z the final state.
long raw_beam_run(RawBeam& r, double z_out[12], TwinStats* stats = nullptr) {
  const models::PaperBeam beam = models::paper_beam();
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(12, ctx);
  double* z = N_VGetArrayPointer(y);
  for (int i = 0; i < 6; ++i) z[i] = beam.x0[i], z[6 + i] = beam.xhat0[i];
  // The plant starts at rest on the plane (x0 = 0), where u = u0 sin(omega t) pushes q_mid up:
  // into region 2, as hysim's initial-mode rule (the flow's first move) decides.
  if (beam.x0.lpNorm<Eigen::Infinity>() != 0.0) throw std::runtime_error("the beam twin expects x0 = 0");
  r.plant = 1;
  r.observer = beam.xhat0.dot(r.H) <= 0.0 ? 0 : 1;
  SUNMatrix A = SUNDenseMatrix(12, 12, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  void* mem = CVodeCreate(CV_BDF, ctx);
  check(CVodeInit(mem, RawBeam::rhs, 0.0, y), "init");
  check(CVodeSetUserData(mem, &r), "user data");
  check(CVodeSStolerances(mem, kRtol, kAtol), "tolerances");
  check(CVodeSetLinearSolver(mem, LS, A), "linear solver");
  check(CVodeSetJacFn(mem, RawBeam::jac), "jacobian");
  check(CVodeSetMaxNumSteps(mem, 1000000), "max steps");
  check(CVodeRootInit(mem, 2, RawBeam::roots), "roots");
  check(CVodeSetStopTime(mem, kBeamEnd), "stop time");
  int directions[2] = {1, 1};  // every guard is a slack rising through 0
  check(CVodeSetRootDirection(mem, directions), "directions");
  long switches = 0;
  double t = 0.0;
  while (t < kBeamEnd) {
    const int flag = CVode(mem, kBeamEnd, y, &t, CV_NORMAL);
    check(flag, "CVode");
    if (flag != CV_ROOT_RETURN) break;
    int found[2] = {0, 0};
    CVodeGetRootInfo(mem, found);
    if (found[0]) r.plant = 1 - r.plant, ++switches;
    if (found[1]) r.observer = 1 - r.observer, ++switches;
    if (stats) add_stats(mem, *stats);  // CVodeReInit zeroes CVODE's counters
    check(CVodeReInit(mem, t, y), "reinit");
  }
  for (int i = 0; i < 12; ++i) z_out[i] = z[i];
  if (stats) add_stats(mem, *stats);
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return switches;
}

void beam_observer_raw_cvode(benchmark::State& state) {
  RawBeam r = make_raw_beam();
  double z[12];
  long switches = 0;
  for (auto _ : state) {
    switches = raw_beam_run(r, z);
    benchmark::DoNotOptimize(z);
  }
  TwinStats stats;
  raw_beam_run(r, z, &stats);
  state.counters["switches"] = static_cast<double>(switches);
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rhs"] = static_cast<double>(stats.rhs);
  state.counters["g_evals"] = static_cast<double>(stats.roots);
}

void beam_observer_hysim_event_driven(benchmark::State& state) {
  const models::PaperBeam beam = models::paper_beam();
  const BimodalPwlSystem plant = beam.system();
  const HybridAutomaton pair = couple_pwl_plant_and_observer(PwlSystem::from(plant), {beam.paper_L1, beam.paper_L2}).automaton;
  Vector z0(12);
  z0 << beam.x0, beam.xhat0;
  EventDrivenOptions o;
  o.t_end = kBeamEnd;
  o.rtol = kRtol;
  o.atol = kAtol;
  o.interior_guard_checks = static_cast<int>(state.range(0));
  const double u0 = beam.excitation_amplitude_N, omega = 2.0 * M_PI * beam.excitation_frequency_hz;
  Vector z;
  EventDrivenSummary summary;
  for (auto _ : state) {
    // The product mode follows from the state.
    Context ctx = pair.make_context(z0, 0.0, [u0, omega](double t, VectorRef u) { u[0] = u0 * std::sin(omega * t); });
    HybridArc arc;
    summary = simulate_event_driven(pair, ctx, o, arc);
    z = ctx.state();
    benchmark::DoNotOptimize(z.data());
  }
  RawBeam r = make_raw_beam();
  double zt[12];
  state.counters["twin_switches"] = static_cast<double>(raw_beam_run(r, zt));
  state.counters["switches"] = static_cast<double>(summary.jumps);
  state.counters["steps"] = static_cast<double>(summary.steps);
  state.counters["rhs"] = static_cast<double>(summary.rhs_evaluations);
  state.counters["g_evals"] = static_cast<double>(summary.root_function_calls);
  state.counters["unsampled_steps"] = static_cast<double>(summary.steps_without_interior_checks);
  // Relative to the state's size: the beam's displacements are about 1e-3 m, its speeds about 1 m/s.
  const Eigen::Map<const Eigen::Matrix<double, 12, 1>> twin(zt);
  state.counters["agreement"] = (z - twin).cwiseAbs().maxCoeff() / twin.cwiseAbs().maxCoeff();
  if (!summary.ok()) state.SkipWithError(summary.message.c_str());
}

BENCHMARK(rotor_raw_cvode)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_hysim_event_driven)->Arg(4)->Arg(0)->ArgName("interior_guard_checks")->Unit(benchmark::kMillisecond);
BENCHMARK(beam_observer_raw_cvode)->Unit(benchmark::kMillisecond);
BENCHMARK(beam_observer_hysim_event_driven)->Arg(4)->Arg(0)->ArgName("interior_guard_checks")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
