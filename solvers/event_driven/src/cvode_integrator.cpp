#include "cvode_integrator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hysim/core/errors.hpp"

namespace hysim::detail {
namespace {

std::string flag_name(int flag) {
  // CVodeGetReturnFlagName returns a malloc'ed string.
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : fmt::format("flag {}", flag);
  free(name);
  return out;
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(int state_dim, int root_count, const EventDrivenOptions& options,
                                 CvodeProblem& problem, double t0, ConstVectorRef x0)
    : state_dim_(state_dim), root_count_(root_count), problem_(problem), roots_found_(root_count, 0) {
  if (SUNContext_Create(nullptr, &context_) != 0) throw std::runtime_error("SUNContext_Create failed");
  y_ = N_VNew_Serial(state_dim, context_);
  dense_ = N_VNew_Serial(state_dim, context_);
  matrix_ = SUNDenseMatrix(state_dim, state_dim, context_);
  linear_solver_ = SUNLinSol_Dense(y_, matrix_, context_);
  memory_ = CVodeCreate(options.method == MultistepMethod::bdf ? CV_BDF : CV_ADAMS, context_);
  if (!y_ || !dense_ || !matrix_ || !linear_solver_ || !memory_) {
    release();
    throw std::runtime_error("CVODE: could not allocate the integrator");
  }
  new (&state_) Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(y_), state_dim);
  state_ = x0;
  try {
    check(CVodeSetErrHandlerFn(memory_, &CvodeIntegrator::error_callback, this), "CVodeSetErrHandlerFn");
    check(CVodeInit(memory_, &CvodeIntegrator::rhs_callback, t0, y_), "CVodeInit");
    check(CVodeSetUserData(memory_, this), "CVodeSetUserData");
    check(CVodeSStolerances(memory_, options.rtol, options.atol), "CVodeSStolerances");
    check(CVodeSetLinearSolver(memory_, linear_solver_, matrix_), "CVodeSetLinearSolver");
    // Step counting is ours (one CVode call per step); CVODE's own limit applies per call.
    check(CVodeSetMaxNumSteps(memory_, 1000), "CVodeSetMaxNumSteps");
    if (root_count_ > 0) {
      check(CVodeRootInit(memory_, root_count_, &CvodeIntegrator::root_callback), "CVodeRootInit");
      // Masked guard components are exactly zero on purpose; CVODE need not warn about them.
      check(CVodeSetNoInactiveRootWarn(memory_), "CVodeSetNoInactiveRootWarn");
    }
  } catch (...) {
    release();
    throw;
  }
}

CvodeIntegrator::~CvodeIntegrator() { release(); }

void CvodeIntegrator::release() {
  if (memory_) CVodeFree(&memory_);
  if (linear_solver_) SUNLinSolFree(linear_solver_);
  if (matrix_) SUNMatDestroy(matrix_);
  if (dense_) N_VDestroy(dense_);
  if (y_) N_VDestroy(y_);
  if (context_) SUNContext_Free(&context_);
  memory_ = nullptr;
  linear_solver_ = nullptr;
  matrix_ = nullptr;
  dense_ = nullptr;
  y_ = nullptr;
  context_ = nullptr;
}

void CvodeIntegrator::check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(fmt::format("{} failed with {}: {}", call, flag_name(flag), last_message_));
}

void CvodeIntegrator::restart(double t, ConstVectorRef x, const int* root_directions, bool use_jacobian, double t_stop,
                              double max_step) {
  accumulate_stats();
  state_ = x;
  check(CVodeReInit(memory_, t, y_), "CVodeReInit");
  if (root_count_ > 0) check(CVodeSetRootDirection(memory_, const_cast<int*>(root_directions)), "CVodeSetRootDirection");
  check(CVodeSetJacFn(memory_,
                      use_jacobian ? &CvodeIntegrator::jacobian_callback : &CvodeIntegrator::difference_quotient_callback),
        "CVodeSetJacFn");
  check(CVodeSetStopTime(memory_, t_stop), "CVodeSetStopTime");
  check(CVodeSetMaxStep(memory_, max_step), "CVodeSetMaxStep");
}

CvodeIntegrator::StepOutcome CvodeIntegrator::step(double t_stop, double& t) {
  realtype t_reached = t;
  const int flag = CVode(memory_, t_stop, y_, &t_reached, CV_ONE_STEP);
  t = t_reached;
  switch (flag) {
    case CV_SUCCESS: return StepOutcome::step_taken;
    case CV_ROOT_RETURN: return StepOutcome::root_found;
    case CV_TSTOP_RETURN: return StepOutcome::stop_time_reached;
    default:
      failure_ = fmt::format("CVode returned {} at t = {}: {}", flag_name(flag), t_reached, last_message_);
      return StepOutcome::failed;
  }
}

bool CvodeIntegrator::interpolate(double t, VectorRef x) {
  if (CVodeGetDky(memory_, t, 0, dense_) != CV_SUCCESS) return false;
  x = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(dense_), state_dim_);
  return true;
}

const std::vector<int>& CvodeIntegrator::roots_found() {
  if (root_count_ > 0) CVodeGetRootInfo(memory_, roots_found_.data());
  return roots_found_;
}

double CvodeIntegrator::last_step_size() {
  realtype h = 0.0;
  CVodeGetLastStep(memory_, &h);
  return h;
}

void CvodeIntegrator::accumulate_stats() {
  const CvodeStats now = [&] {
    CvodeStats s;
    CVodeGetNumSteps(memory_, &s.steps);
    CVodeGetNumRhsEvals(memory_, &s.rhs_evaluations);
    CVodeGetNumJacEvals(memory_, &s.jacobian_evaluations);
    CVodeGetNumGEvals(memory_, &s.root_function_calls);
    return s;
  }();
  before_restart_.steps += now.steps;
  before_restart_.rhs_evaluations += now.rhs_evaluations;
  before_restart_.jacobian_evaluations += now.jacobian_evaluations;
  before_restart_.root_function_calls += now.root_function_calls;
}

CvodeStats CvodeIntegrator::stats() {
  const CvodeStats saved = before_restart_;
  accumulate_stats();
  const CvodeStats total = before_restart_;
  before_restart_ = saved;
  return total;
}

int CvodeIntegrator::rhs_callback(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), self->state_dim_);
  Eigen::Map<Eigen::VectorXd> dx(N_VGetArrayPointer(ydot), self->state_dim_);
  return self->problem_.rhs(t, x, dx);
}

int CvodeIntegrator::root_callback(realtype t, N_Vector y, realtype* gout, void* user_data) {
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), self->state_dim_);
  Eigen::Map<Eigen::VectorXd> g(gout, self->root_count_);
  return self->problem_.roots(t, x, g);
}

int CvodeIntegrator::jacobian_callback(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* user_data, N_Vector,
                                       N_Vector, N_Vector) {
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), self->state_dim_);
  // SUNDIALS dense matrices are column-major with leading dimension = rows, like Eigen's default.
  Eigen::Map<Eigen::MatrixXd> jac(SM_DATA_D(J), self->state_dim_, self->state_dim_);
  return self->problem_.jacobian(t, x, jac);
}

int CvodeIntegrator::difference_quotient_callback(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data,
                                                  N_Vector tmp1, N_Vector, N_Vector tmp3) {
  // CVODE's own dense difference quotients (cvLsDenseDQJac) allocate a vector header on every
  // Jacobian evaluation; this is the same formula on the work vectors CVODE hands us, so a mode
  // without an analytic Jacobian does not allocate in the step loop either.
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  const int n = self->state_dim_;
  realtype h = 0.0;
  if (CVodeGetErrWeights(self->memory_, tmp3) != CV_SUCCESS || CVodeGetCurrentStep(self->memory_, &h) != CV_SUCCESS)
    return -1;
  const double uround = std::numeric_limits<double>::epsilon();
  const double fnorm = N_VWrmsNorm(fy, tmp3);
  const double min_increment = fnorm != 0.0 ? 1000.0 * std::abs(h) * uround * n * fnorm : 1.0;
  double* x = N_VGetArrayPointer(y);
  const double* weights = N_VGetArrayPointer(tmp3);
  Eigen::Map<const Eigen::VectorXd> f(N_VGetArrayPointer(fy), n);
  Eigen::Map<Eigen::VectorXd> f_shifted(N_VGetArrayPointer(tmp1), n);
  Eigen::Map<Eigen::MatrixXd> jac(SM_DATA_D(J), n, n);
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    const double increment = std::max(std::sqrt(uround) * std::abs(xj), min_increment / weights[j]);
    x[j] += increment;
    const int flag = self->problem_.rhs(t, Eigen::Map<const Eigen::VectorXd>(x, n), f_shifted);
    x[j] = xj;
    if (flag != 0) return flag;
    jac.col(j) = (f_shifted - f) / increment;
  }
  return 0;
}

void CvodeIntegrator::error_callback(int error_code, const char* module, const char* function, char* msg,
                                     void* user_data) {
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  // Warnings (positive codes) are not failures; keep only the last error for the summary. Nothing
  // may throw through CVODE's C frames.
  if (error_code < 0) {
    try {
      self->last_message_ = fmt::format("{} in {}: {}", module, function, msg);
    } catch (...) {
      self->last_message_.clear();
    }
  }
}

}  // namespace hysim::detail
