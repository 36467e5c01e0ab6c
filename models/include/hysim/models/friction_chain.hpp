#pragma once
// A chain of N unit masses, each with a Coulomb friction contact (l = N), springs between
// neighbours and to a wall at each end, the first mass forced:
//
//   q_i'' = -(K q)_i - c q_i' + [i = 0] F0 sin(omega t) - lambda_i,   lambda_i in Fc_i Sign(q_i'),
//
// K = k tridiag(-1, 2, -1), Fc_i = 0.1 + 0.05 (i mod 3) (different bounds, so contacts do not
// change phase in lockstep). As a Lur'e inclusion: x = (q_0..q_{N-1}, q_0'..q_{N-1}'),
// G = [0; I], H = [0 I] (so H G = I: every stuck set's multipliers follow by division), rho the
// diagonal map of the N Sign maps, starting at rest (every contact stuck). 3^N phase combinations.
//
//   InclusionModel chain = friction_chain_model({.N = 64});
//   ContactEventDriven solver(chain.inclusion, options);
//   ContactState s = solver.make_state(chain.x0, 0.0, chain.input);
#include "hysim/models/inclusion_model.hpp"

namespace hysim::models {

/// Parameters of friction_chain_model(): chain length, springs, damping and the forcing of mass 0.
struct FrictionChainParameters {
  int N = 8;           ///< masses = contacts, >= 1
  double k = 1.0;      ///< spring stiffness, > 0
  double c = 0.05;     ///< viscous damping of each mass, >= 0
  double F0 = 1.5;     ///< forcing amplitude on mass 0
  double omega = 2.0;  ///< forcing frequency, > 0
};

/// The model with t_end = 10 and input_time_scale = 1/omega. Throws ModelError naming the
/// parameter for N < 1, a non-finite value, k <= 0, c < 0 or omega <= 0.
InclusionModel friction_chain_model(const FrictionChainParameters& parameters = {});

/// Fc_i, the friction bound of contact i.
double friction_chain_bound(int i);

}  // namespace hysim::models
