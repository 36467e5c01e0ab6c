#pragma once
// Exceptions are for misuse (a malformed model, a context from another automaton, bad options);
// the outcome of a run that started correctly is reported in a solver's Summary instead.
#include <stdexcept>
#include <string>

namespace hysim {

/// A model (automaton, system matrices, set-valued map) is malformed. The message names the culprit.
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Options or run-time arguments (context, step size, end time) are invalid.
class ArgumentError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace hysim
