#pragma once
// The callables a model is written with — a mode's flow and its Jacobian, an invariant, a guard,
// a reset, an output, an input signal — as std::function with a constructor that checks the
// signature. A callable written wrong then fails to compile with a message that says what it must
// be, where a plain std::function gives only "cannot convert '<brace-enclosed initializer list>'
// to 'hysim::Mode'":
//
//   b.add_mode({.name = "flight", .flow = [](double, ConstVectorRef x, ConstVectorRef, VectorRef xdot) { xdot = ...; }});
//   b.add_mode({.name = "flight", .flow = [](double t, ConstVectorRef x) { ... }});
//   // error: static assertion failed: hysim: a mode's flow is called as
//   //        flow(double t, ConstVectorRef x, ConstVectorRef u, VectorRef xdot)
//
// A callable that takes a vector as `const Vector&` (or a Vector by value) would compile with a
// plain std::function, and copy its argument into a new Vector on every call: a heap allocation
// in every step of every solver. That is refused too, with a message saying to take
// ConstVectorRef. (Only callables whose parameter types can be read are checked: a generic lambda,
// `[](double, const auto& x, ...)`, is accepted as it is.)
#include <cstddef>
#include <functional>
#include <type_traits>
#include <utility>

#include "hysim/core/types.hpp"

namespace hysim {
namespace model_function_detail {

// The parameter types of a callable with one, non-template call operator (a lambda without auto
// parameters, a function object, a function pointer); `known` is false for anything else.
template <class T>
struct parameters {
  static constexpr bool known = false;
  static constexpr bool copies_a_vector = false;
};
template <class... A>
struct parameter_list {
  static constexpr bool known = true;
  // A by-value Vector / Matrix, or a const reference to one, is a copy when a solver passes an
  // Eigen::Ref (a non-const reference would not bind, and fails the signature check instead).
  template <class P>
  static constexpr bool copy = (std::is_same_v<std::remove_cvref_t<P>, Vector> || std::is_same_v<std::remove_cvref_t<P>, Matrix>) &&
                               !(std::is_lvalue_reference_v<P> && !std::is_const_v<std::remove_reference_t<P>>);
  static constexpr bool copies_a_vector = (copy<A> || ...);
};
template <class R, class... A>
struct parameters<R (*)(A...)> : parameter_list<A...> {};
template <class R, class... A>
struct parameters<R (*)(A...) noexcept> : parameter_list<A...> {};
template <class C, class R, class... A>
struct parameters<R (C::*)(A...)> : parameter_list<A...> {};
template <class C, class R, class... A>
struct parameters<R (C::*)(A...) const> : parameter_list<A...> {};
template <class C, class R, class... A>
struct parameters<R (C::*)(A...) noexcept> : parameter_list<A...> {};
template <class C, class R, class... A>
struct parameters<R (C::*)(A...) const noexcept> : parameter_list<A...> {};

template <class F>
constexpr bool copies_a_vector() {
  if constexpr (std::is_function_v<F>) {
    return parameters<F*>::copies_a_vector;
  } else if constexpr (std::is_pointer_v<F> && std::is_function_v<std::remove_pointer_t<F>>) {
    return parameters<F>::copies_a_vector;
  } else if constexpr (requires { &F::operator(); }) {
    return parameters<decltype(&F::operator())>::copies_a_vector;
  } else {
    return false;
  }
}

}  // namespace model_function_detail

/// std::function<void(Args...)> whose converting constructor asserts, with Role's message, that
/// the callable can be called with Args (Role::check<F>() holds the static_assert, since a
/// static_assert's message must be a literal).
template <class Role, class... Args>
class ModelFunction : public std::function<void(Args...)> {
  using Base = std::function<void(Args...)>;

 public:
  ModelFunction() noexcept = default;
  /// An empty function, as std::function's: lets a model write `.jacobian = nullptr`.
  ModelFunction(std::nullptr_t) noexcept {}
  /// Wraps the callable f once Role::check<F>() and the no-copy check have passed at compile time.
  template <class F>
    requires(!std::is_same_v<std::remove_cvref_t<F>, ModelFunction>)
  ModelFunction(F&& f) {  // NOLINT: implicit, as std::function's
    using Callable = std::remove_cvref_t<F>;
    Role::template check<Callable>();  // the one error a wrong signature gives
    if constexpr (std::is_invocable_v<Callable&, Args...>)
      static_assert(!model_function_detail::copies_a_vector<Callable>(),
                    "hysim: a model callable takes a vector or matrix as `const Vector&` (or by value), which copies it "
                    "on every call (a heap allocation in every solver step): take ConstVectorRef / ConstMatrixRef");
    if constexpr (std::is_invocable_v<Callable&, Args...>) static_cast<Base&>(*this) = std::forward<F>(f);
  }
};

namespace model_function_roles {

/// The role of a mode's flow, called as flow(t, x, u, xdot): ModelFunction's signature check for it.
struct Flow {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as flow(t, x, u, xdot).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a mode's flow is called as flow(double t, ConstVectorRef x, ConstVectorRef u, VectorRef xdot)");
  }
};
/// The role of a mode's Jacobian df/dx, called as jacobian(t, x, u, dfdx): ModelFunction's signature check for it.
struct Jacobian {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as jacobian(t, x, u, dfdx).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, MatrixRef>,
                  "hysim: a mode's jacobian is called as jacobian(double t, ConstVectorRef x, ConstVectorRef u, MatrixRef dfdx)");
  }
};
/// The role of a transition's guard, called as guard(t, x, u, g): ModelFunction's signature check for it.
struct Guard {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as guard(t, x, u, g).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a transition's guard is called as guard(double t, ConstVectorRef x, ConstVectorRef u, VectorRef g)");
  }
};
/// The role of a transition's reset, called as reset(t, x_minus, u, x_plus): ModelFunction's signature check for it.
struct Reset {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as reset(t, x_minus, u, x_plus).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a transition's reset is called as reset(double t, ConstVectorRef x_minus, ConstVectorRef u, VectorRef x_plus)");
  }
};
/// The role of a mode's invariant, called as invariant(t, x, u, c): ModelFunction's signature check for it.
struct Invariant {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as invariant(t, x, u, c).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a mode's invariant is called as invariant(double t, ConstVectorRef x, ConstVectorRef u, VectorRef c)");
  }
};
/// The role of an output, called as output(t, x, u, y): ModelFunction's signature check for it.
struct Output {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as output(t, x, u, y).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: an output is called as output(double t, ConstVectorRef x, ConstVectorRef u, VectorRef y)");
  }
};
/// The role of an input signal, called as input(t, u): ModelFunction's signature check for it.
struct Input {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as input(t, u).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, VectorRef>, "hysim: an input signal is called as input(double t, VectorRef u)");
  }
};

/// The role of a Lagrangian system's mass matrix, called as mass(q, M): ModelFunction's signature check for it.
struct MassMatrix {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as mass(q, M).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, ConstVectorRef, MatrixRef>, "hysim: a mass matrix is called as mass(ConstVectorRef q, MatrixRef M)");
  }
};
/// The role of a Lagrangian system's generalised force, called as force(t, q, v, f): ModelFunction's signature check for it.
struct GeneralizedForce {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as force(t, q, v, f).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a generalised force is called as force(double t, ConstVectorRef q, ConstVectorRef v, VectorRef f)");
  }
};
/// The role of a Lagrangian system's contact gaps, called as gaps(q, g): ModelFunction's signature check for it.
struct ContactGaps {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as gaps(q, g).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, ConstVectorRef, VectorRef>, "hysim: contact gaps are called as gaps(ConstVectorRef q, VectorRef g)");
  }
};
/// The role of a Lagrangian system's gap gradients (or tangents), called as gradients(q, W): ModelFunction's signature check for it.
struct ContactGradients {
  /// Fails to compile, with a message spelling out the signature, unless F can be called as gradients(q, W).
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, ConstVectorRef, MatrixRef>,
                  "hysim: contact gradients are called as gradients(ConstVectorRef q, MatrixRef W) (column i: the gradient of gap i)");
  }
};

}  // namespace model_function_roles
}  // namespace hysim
