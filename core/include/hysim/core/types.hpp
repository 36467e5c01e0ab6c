#pragma once
// The vocabulary types every hysim header shares. Flows, guards and resets take Eigen::Ref
// arguments so that a solver can hand them its own storage (an N_Vector's data, a row of a
// work matrix) without copying or allocating.
#include <Eigen/Dense>
#include <cstddef>

namespace hysim {

/// A dynamically sized column vector of doubles (states, inputs, guard and invariant values).
using Vector = Eigen::VectorXd;
/// A dynamically sized column-major matrix of doubles.
using Matrix = Eigen::MatrixXd;
/// A writable view of contiguous vector storage, bound without copying: the output argument of a model's callables.
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
/// A read-only view of a vector; binds contiguous storage without copying (any other expression is evaluated into a temporary).
using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
/// A writable view of a column-major matrix or a block of one (any outer stride), bound without copying.
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;
/// A read-only view of a matrix; binds a column-major matrix or block without copying (other expressions via a temporary).
using ConstMatrixRef = Eigen::Ref<const Eigen::MatrixXd>;

/// Index of a mode inside one HybridAutomaton (its vertex in the mode graph).
using ModeId = std::size_t;
/// Index of a transition inside one HybridAutomaton (its edge in the mode graph).
using TransitionId = std::size_t;

}  // namespace hysim
