#pragma once
// Random test systems for the observer certificates (pwl_circle_design.hpp,
// lure_riccati_certificate.hpp), reproducible from a seed (std::mt19937, normal entries):
//
//   PwlSystem plant = models::random_rank_one_pwl(200, 7);           // A1 = A2 + d H^T, one output
//   PwlSystem none = models::pwl_without_common_lyapunov(50, 7);     // no common P with L = 0
//   double rate = 0.0;
//   LureSystem lure = models::random_passive_lure(100, 4, 7, &rate); // (14) holds with L = 0, K = 0
#include "hysim/core/lure_system.hpp"
#include "hysim/core/piecewise_linear_system.hpp"

namespace hysim::models {

/// A stable bimodal PWL system with a rank-one mode difference and one output: A2 = S - (abscissa(S)
/// + 0.5) I with S random (entries N(0, 1/n)), A1 = A2 + d H^T with |d| = coupling and |H| = 1
/// (mode 1 on H^T x <= 0), C random, no input column (B = n x 0). Throws ArgumentError for n < 1
/// or a negative or non-finite coupling.
PwlSystem random_rank_one_pwl(int n, unsigned seed, double coupling = 0.3);

/// A bimodal system with both modes stable but no common Lyapunov matrix for the gain L = 0: a
/// damped oscillator (s^2 + 0.1 s + 1) whose spring the second mode softens by 0.5, so that
/// Re G(jw) reaches about 2.5 > 1 (the circle criterion fails), beside n - 2 random stable states.
/// Throws ArgumentError for n < 2.
PwlSystem pwl_without_common_lyapunov(int n, unsigned seed);

/// x' = (J - R) x - G rho(G^T x), y = C x with J skew, R = X X^T + 0.2 I: with P = I, A^T P + P A = -2 R
/// and G^T P = H, so (14) holds with L = 0, K = 0 at the rate 2 lambda_min(R), written to
/// *rate_with_identity when it is not null. l multipliers, one output. Throws ArgumentError for
/// n < 1 or l outside 1..n.
LureSystem random_passive_lure(int n, int l, unsigned seed, double* rate_with_identity = nullptr);

}  // namespace hysim::models
