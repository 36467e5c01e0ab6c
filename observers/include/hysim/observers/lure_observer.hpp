#pragma once
// The observer (10) of Doris et al. 2008 for a Lur'e system (9) with a maximal monotone map rho:
//
//   xhat' in A xhat + B u + L (y - C xhat) - G w,   w in rho(H xhat + D u + K (y - C xhat)),
//
// a description (immutable) built from the plant's LureInclusion and the gains (L, K). A map that
// is not monotone (the rotor's friction law (18)) is refused: loop-transform the plant first
// (loop_transform(), Sec. IV-A), and build the observer from the transformed inclusion.
//
// The observer is itself a Lur'e inclusion in xhat with input (u, y) (observer_inclusion()), so
// every Lur'e tool runs it; plant and observer together form one Lur'e inclusion with l = 2 l_plant
// (plant_and_observer(), for the Moreau stepper), and the observer can be stepped one sample at a
// time (SampledLureObserver) or run as an automaton next to the plant's stick/slip automaton
// (lure_observer_automaton.hpp).
//
//   const auto rotor = models::paper_rotor();
//   LoopTransformation loop = loop_transform(rotor.inclusion());
//   LureObserver observer(loop.inclusion, rotor.paper_L, rotor.paper_K);
//   LurePlantAndObserver joint = plant_and_observer(observer);       // z = [x; xhat], l = 2
//   MoreauState s = make_moreau_state(joint.inclusion, joint.stack(x0, xhat0), 0.0, constant_input(u));
//   simulate_moreau(joint.inclusion, s, options, arc);
//   Vector e = joint.error(s.x);                                      // x - xhat
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// The observer (10) for a Lur'e plant with monotone map: the plant's inclusion and the gains L, K, checked once.
class LureObserver {
 public:
  /// Throws ModelError naming the culprit: an invalid plant (LureInclusion::validate), a plant
  /// without outputs (p = 0), a map component that is not monotone (with the slope found and the
  /// advice to loop-transform), L not n x p, K not l x p, or non-finite gains.
  LureObserver(LureInclusion plant, Matrix L, Matrix K, const MonotonicityScan& scan = {});

  /// The plant inclusion (9) as given to the constructor; its map is monotone (loop-transformed where the original was not).
  const LureInclusion& plant() const { return plant_; }
  /// The output-injection gain L of (10), n x p.
  const Matrix& L() const { return L_; }
  /// The gain K of (10) inside the map's argument, (H - K C) xhat + K y; l x p.
  const Matrix& K() const { return K_; }
  /// n: xhat has as many entries as the plant's state.
  int state_dim() const { return plant_.state_dim(); }
  /// m + p: the observer reads (u, y) stacked.
  int input_dim() const { return plant_.input_dim() + plant_.output_dim(); }

  /// The observer as a Lur'e inclusion in xhat with input (u, y), with the plant's map:
  ///   A - L C,  [B  L],  C_o = I (its output is xhat),  G,  H - K C,  D_o = [D  K].
  LureInclusion observer_inclusion() const;

 private:
  LureInclusion plant_;
  Matrix L_, K_;
};

/// Plant (9) and observer (10) as one Lur'e inclusion in z = [x; xhat] with input u:
///   A_z = [A 0; L C  A - L C],  B_z = [B; B],  C_z = [C 0],  G_z = diag(G, G),
///   H_z = [H 0; K C  H - K C],  D_z = [D; D],  rho_z = rho x rho.
/// The observer reads the plant's y at the same instant, as in continuous time.
struct LurePlantAndObserver {
  LureInclusion inclusion;  ///< the joint inclusion in z (2n states, 2l multipliers, the plant's m inputs and p outputs)
  int plant_state_dim = 0;  ///< n: z holds x in its first n entries and xhat in its last n

  /// z = [x; xhat]; throws ArgumentError unless both have plant_state_dim entries.
  Vector stack(const Vector& x, const Vector& xhat) const;
  /// x: the first plant_state_dim entries of z.
  Vector plant_state(ConstVectorRef z) const { return z.head(plant_state_dim); }
  /// xhat: the last plant_state_dim entries of z.
  Vector estimate(ConstVectorRef z) const { return z.tail(plant_state_dim); }
  /// The estimation error e = x - xhat of (11).
  Vector error(ConstVectorRef z) const { return z.head(plant_state_dim) - z.tail(plant_state_dim); }
};

/// The joint inclusion above for `observer` and its own plant.
LurePlantAndObserver plant_and_observer(const LureObserver& observer);

}  // namespace hysim
