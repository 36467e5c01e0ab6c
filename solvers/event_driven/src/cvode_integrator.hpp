#pragma once
// RAII owner of one CVODE integrator and the SUNDIALS objects it needs (context, vector, dense
// matrix, dense linear solver). It maps hysim's callbacks to CVODE's C function pointers and
// CVODE's integer flags to names; nothing outside this file sees a SUNDIALS type.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <string>
#include <vector>

#include "hysim/core/types.hpp"
#include "hysim/solvers/event_driven.hpp"

namespace hysim::detail {

/// What CVODE calls back into. Each returns 0 on success, < 0 for an unrecoverable failure (the
/// implementation records why before returning).
class CvodeProblem {
 public:
  virtual ~CvodeProblem() = default;
  virtual int rhs(double t, ConstVectorRef x, VectorRef xdot) = 0;
  virtual int roots(double t, ConstVectorRef x, Eigen::Ref<Eigen::VectorXd> g) = 0;
  /// Writes df/dx into `jac` (n x n, column-major); only called when has_jacobian(true) was set.
  virtual int jacobian(double t, ConstVectorRef x, MatrixRef jac) = 0;
};

struct CvodeStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long root_function_calls = 0;
};

class CvodeIntegrator {
 public:
  enum class StepOutcome { step_taken, root_found, stop_time_reached, failed };

  CvodeIntegrator(int state_dim, int root_count, const EventDrivenOptions& options, CvodeProblem& problem, double t0,
                  ConstVectorRef x0);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Restarts at (t, x), as after a jump: CVODE's history is discarded, not its settings.
  /// `root_directions` has root_count entries (+1 rising, -1 falling, 0 either).
  /// `max_step` 0: no limit.
  void restart(double t, ConstVectorRef x, const int* root_directions, bool use_jacobian, double t_stop,
               double max_step);

  /// One internal step towards the stop time (CV_ONE_STEP); the step's end (or the root) is
  /// returned in t and state().
  StepOutcome step(double t_stop, double& t);
  const Eigen::Map<Eigen::VectorXd>& state() const { return state_; }

  /// Dense output x(t) for t inside the last step.
  bool interpolate(double t, VectorRef x);
  /// Root components CVODE reports at the last root_found outcome (non-zero = crossed).
  const std::vector<int>& roots_found();
  /// Size of the last step taken (for time tolerances).
  double last_step_size();

  /// The failed call's SUNDIALS flag name and CVODE's own message.
  const std::string& failure() const { return failure_; }
  /// Counters since construction (summed over restarts).
  CvodeStats stats();

 private:
  void accumulate_stats();
  void check(int flag, const char* call);
  void release();  // frees every SUNDIALS object; safe on a partly built integrator

  static int rhs_callback(realtype t, N_Vector y, N_Vector ydot, void* user_data);
  static int root_callback(realtype t, N_Vector y, realtype* gout, void* user_data);
  static int jacobian_callback(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data, N_Vector tmp1,
                               N_Vector tmp2, N_Vector tmp3);
  static int difference_quotient_callback(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data,
                                          N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
  static void error_callback(int error_code, const char* module, const char* function, char* msg, void* user_data);

  int state_dim_;
  int root_count_;
  CvodeProblem& problem_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector dense_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  void* memory_ = nullptr;
  Eigen::Map<Eigen::VectorXd> state_{nullptr, 0};
  std::vector<int> roots_found_;
  std::string failure_;
  std::string last_message_;
  CvodeStats before_restart_;
};

}  // namespace hysim::detail
