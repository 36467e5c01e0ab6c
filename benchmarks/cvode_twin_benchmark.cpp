// Event-driven overhead: the rotor plant (stick/slip automaton, u = 2 V, 20 s, rtol 1e-10, atol
// 1e-12) by hysim's event-driven solver next to a hand-written raw CVODE twin (BDF, dense linear
// solver, analytic Jacobian, the same guards as CVODE root functions with directions, CVodeReInit
// after every switch). The twin has no in-step guard checks; hysim runs with its default (4 dense
// output points per step) and with them off. "agreement" is max |x_hysim(20) - x_twin(20)|.
//   cvode_twin_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <stdexcept>

#include "hysim/core/constant_input.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_rotor.hpp"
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

// One 20 s run; returns the number of switches, x the final state.
long raw_cvode_run(RawRotor& r, double x_out[3]) {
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
    check(CVodeReInit(mem, t, y), "reinit");
    check(CVodeSetRootDirection(mem, directions), "directions");
    ++switches;
  }
  for (int i = 0; i < 3; ++i) x_out[i] = x[i];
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
}

void rotor_hysim_event_driven(benchmark::State& state) {
  const models::PaperRotor rotor = models::paper_rotor();
  const auto friction = std::make_shared<const StribeckFriction>(rotor.friction());
  const HybridAutomaton automaton = make_stick_slip_automaton(rotor.system(), friction);
  const Vector u = Vector::Constant(1, rotor.input_voltage);
  EventDrivenOptions o;
  o.t_end = kEnd;
  o.rtol = kRtol;
  o.atol = kAtol;
  o.interior_guard_checks = static_cast<int>(state.range(0));
  Vector x;
  long jumps = 0;
  for (auto _ : state) {
    Context ctx = automaton.make_context(rotor.x0, 0.0, constant_input(u));
    HybridArc arc;
    jumps = simulate_event_driven(automaton, ctx, o, arc).jumps;
    x = ctx.state();
    benchmark::DoNotOptimize(x.data());
  }
  RawRotor r;
  r.p = rotor.parameters;
  r.u = rotor.input_voltage;
  double xt[3];
  state.counters["twin_switches"] = static_cast<double>(raw_cvode_run(r, xt));
  state.counters["switches"] = static_cast<double>(jumps);
  state.counters["agreement"] = (x - Eigen::Map<Eigen::Vector3d>(xt)).cwiseAbs().maxCoeff();
}

BENCHMARK(rotor_raw_cvode)->Unit(benchmark::kMillisecond);
BENCHMARK(rotor_hysim_event_driven)->Arg(4)->Arg(0)->ArgName("interior_guard_checks")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
