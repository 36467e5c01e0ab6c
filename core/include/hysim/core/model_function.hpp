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
  ModelFunction(std::nullptr_t) noexcept {}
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

struct Flow {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a mode's flow is called as flow(double t, ConstVectorRef x, ConstVectorRef u, VectorRef xdot)");
  }
};
struct Jacobian {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, MatrixRef>,
                  "hysim: a mode's jacobian is called as jacobian(double t, ConstVectorRef x, ConstVectorRef u, MatrixRef dfdx)");
  }
};
struct Guard {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a transition's guard is called as guard(double t, ConstVectorRef x, ConstVectorRef u, VectorRef g)");
  }
};
struct Reset {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a transition's reset is called as reset(double t, ConstVectorRef x_minus, ConstVectorRef u, VectorRef x_plus)");
  }
};
struct Invariant {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a mode's invariant is called as invariant(double t, ConstVectorRef x, ConstVectorRef u, VectorRef c)");
  }
};
struct Output {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: an output is called as output(double t, ConstVectorRef x, ConstVectorRef u, VectorRef y)");
  }
};
struct Input {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, VectorRef>, "hysim: an input signal is called as input(double t, VectorRef u)");
  }
};

struct MassMatrix {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, ConstVectorRef, MatrixRef>, "hysim: a mass matrix is called as mass(ConstVectorRef q, MatrixRef M)");
  }
};
struct GeneralizedForce {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, double, ConstVectorRef, ConstVectorRef, VectorRef>,
                  "hysim: a generalised force is called as force(double t, ConstVectorRef q, ConstVectorRef v, VectorRef f)");
  }
};
struct ContactGaps {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, ConstVectorRef, VectorRef>, "hysim: contact gaps are called as gaps(ConstVectorRef q, VectorRef g)");
  }
};
struct ContactGradients {
  template <class F>
  static constexpr void check() {
    static_assert(std::is_invocable_v<F&, ConstVectorRef, MatrixRef>,
                  "hysim: contact gradients are called as gradients(ConstVectorRef q, MatrixRef W) (column i: the gradient of gap i)");
  }
};

}  // namespace model_function_roles
}  // namespace hysim
