#pragma once
// The observer gains of the paper's two systems, from wherever a user takes them — the paper's
// printed gains, a design now, or a gains file — each with its certificate, so that every command
// (`observe`, `estimate`, `sweep`, `reproduce`) runs the same gains with the same bound:
//
//   ObserverGains g = load_gains(PaperSystem::rotor, "designed");  // or "paper", or "gains.json"
//   g.certified;  g.bound.rate;  g.certificate;                    // "certified: nu = ..., alpha = ... 1/s"
//
// The gains file (docs/gains-file.md): a JSON object with the gains under "gains" — beam
// {"L1": [6 numbers], "L2": [6 numbers]}, rotor {"L": [3 numbers], "K": [1 number]}, a column as a
// flat array or as rows of one entry. `hysim design beam|rotor --json` writes such a file, with
// "system" and a "certificate" (P, the multipliers, mu / nu) that are checked when present:
//   - "system" must name the system the gains are loaded for;
//   - a certificate is re-checked from the model's own matrices, never trusted; a file whose
//     certificate fails the re-check (its gains edited, say) is refused by load_gains, because it
//     claims what is false;
//   - without a certificate the gains are verified by an LMI solve (verify_pwl_gains /
//     verify_lure_gains): gains that fail are run, reported as not certified (as the paper's beam
//     gains are: they fail (4a)-(4b)).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/types.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/observer_design.hpp"
#include "hysim/observers/pwl_observer_design.hpp"

namespace hysim::experiments {

/// The paper's two setups: the PWL beam with a one-sided spring (Sec. III) and the rotor with friction (Sec. IV).
enum class PaperSystem { beam, rotor };
/// "beam" / "rotor"; ArgumentError naming the text otherwise.
PaperSystem paper_system_from_string(std::string_view text);
/// "beam" or "rotor".
std::string_view to_string(PaperSystem system);

/// Gains with their certificate: beam L = {L1, L2}; rotor L = {L}, K.
struct ObserverGains {
  std::string source = {};       ///< "paper", "designed", a file name
  std::vector<Matrix> L = {};    ///< beam: {L1, L2}, each 6 x 1 (the gains of (2)); rotor: {L}, 3 x 1 (the L of (10))
  Matrix K = {};                 ///< rotor only
  bool certified = false;        ///< the certificate holds: a design or verification certified, or a file's re-check passed
  std::string certificate = {};  ///< one line: passed, or why not
  std::string failure = {};      ///< why not certified (empty when certified)
  bool certificate_given = false;  ///< a gains file carried a certificate, re-checked (not an LMI solve)
  ExponentialBound bound = {};   ///< e'e(t) <= prefactor e'e(0) exp(-rate t) (when certified)
  double parameter = 0.0;        ///< mu (beam) or nu (rotor) of the certificate
  /// The rotor's certificate (P, Q and their eigenvalues), for the bound (12) as printed.
  std::optional<LureCertificate> lure_certificate = std::nullopt;
};

/// The rotor observer's model: the plant (19), the friction law (18) and its loop transformation
/// with the law's own steepest slope (the paper's m = -0.02 does not make (18) monotone).
struct PaperRotorObserver {
  models::PaperRotor rotor;  ///< models::paper_rotor(): its parameters, the paper's gains and initial states
  LureInclusion plant;  ///< rotor.inclusion(): the physical system and the friction law
  LoopTransformation loop;  ///< loop_transform(plant): the monotone inclusion the observer runs on, and its slope m
  /// The design options every rotor design and verification uses: m and the law's steepest slope.
  LureDesignOptions design_options() const;
};
/// The one PaperRotorObserver, built on first use.
const PaperRotorObserver& paper_rotor_observer();

/// The paper's gains, verified by LMI (verify_pwl_gains / verify_lure_gains).
ObserverGains paper_gains(PaperSystem system);
/// Synthesised gains with the design's own certificate: objective max_decay if parameter <= 0,
/// else min_gain at mu = parameter (beam) / nu = parameter (rotor).
ObserverGains designed_gains(PaperSystem system, double parameter = 0.0);
/// The gains of a design or verification with its certificate (the design's own bound).
ObserverGains observer_gains(const PwlObserverDesign& design, std::string source);
/// The same for a Lur'e design or verification: L = {design.L} (empty without gains) and K.
ObserverGains observer_gains(const LureObserverDesign& design, std::string source);
/// Gains from a gains file's text (format above). ArgumentError naming `source` for malformed JSON,
/// the wrong system, missing gains or wrong shapes; a certificate that fails the re-check gives
/// certified = false with the reason in `certificate`.
ObserverGains gains_from_json(PaperSystem system, const std::string& json_text, const std::string& source);
/// "paper", "designed" or a gains file's path: the one way the commands take --gains.
/// ArgumentError for an unreadable file, the errors of gains_from_json, and a file whose
/// certificate fails the re-check ("... refusing gains whose certificate is false").
ObserverGains load_gains(PaperSystem system, const std::string& which);

}  // namespace hysim::experiments
