#pragma once
// The vocabulary types every hysim header shares. Flows, guards and resets take Eigen::Ref
// arguments so that a solver can hand them its own storage (an N_Vector's data, a row of a
// work matrix) without copying or allocating.
#include <Eigen/Dense>
#include <cstddef>

namespace hysim {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;
using ConstMatrixRef = Eigen::Ref<const Eigen::MatrixXd>;

/// Index of a mode inside one HybridAutomaton (its vertex in the mode graph).
using ModeId = std::size_t;
/// Index of a transition inside one HybridAutomaton (its edge in the mode graph).
using TransitionId = std::size_t;

}  // namespace hysim
