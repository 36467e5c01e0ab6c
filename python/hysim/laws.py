"""The scalar set-valued laws a :class:`hysim.LureInclusion` is written with, one per column of G
(rho = rho_1 x ... x rho_l). Each is the library's own law, run as compiled code; bad parameters
raise hysim.ModelError naming them.

    hysim.laws.sign(-1, 1)               # rho(v) = sign(v), [-1, 1] at 0; sign(-Fs, Fs): Coulomb friction
    hysim.laws.saturation(gain=1, limit=0.5)
    hysim.laws.dead_zone(half_width=0.1, slope=3)
    hysim.laws.normal_cone(0, math.inf)  # complementarity: 0 <= v  _|_  -lambda >= 0
    hysim.laws.stribeck(static_level=0.16, T1=..., T2=..., w1=..., w2=..., viscous=...)  # law (18)
"""
from . import _hysim


def sign(lower=-1.0, upper=1.0):
    """A relay: rho(v) = upper for v > 0, lower for v < 0, [lower, upper] at v = 0."""
    return _hysim._sign_law(float(lower), float(upper))


def saturation(gain=1.0, limit=1.0):
    """rho(v) = clamp(gain v, -limit, limit): single-valued, monotone, bounded."""
    return _hysim._saturation_law(float(gain), float(limit))


def dead_zone(half_width=1.0, slope=1.0):
    """rho(v) = 0 for |v| <= half_width, slope (v - half_width sign v) outside."""
    return _hysim._dead_zone_law(float(half_width), float(slope))


def normal_cone(lower, upper):
    """The normal cone of [lower, upper] (one end may be infinite): {0} inside, (-inf, 0] at lower,
    [0, inf) at upper; with [0, inf) a complementarity law."""
    return _hysim._normal_cone_law(float(lower), float(upper))


def stribeck(static_level, T1=0.0, T2=0.0, w1=0.0, w2=0.0, viscous=0.0):
    """Set-valued friction with a Stribeck branch, law (18) of Doris et al. 2008:
    T(v) = (Ts + T1 tanh(w1 |v| / 2) + T2 tanh(w2 |v| / 2)) sign(v) + b v, T(0) = [-Ts, Ts]. With T2 < 0
    it is not monotone: the Moreau run then applies a loop transformation (reported)."""
    return _hysim._stribeck_law(float(static_level), float(T1), float(T2), float(w1), float(w2), float(viscous))
