"""exp, log and log1p of float64 as branch-free range reduction and polynomial, for kernels whose
loop over designs LLVM turns into vector (AVX-512 / AVX2) code.

The math-library calls (``math.exp``, ``math.log``) are opaque to LLVM's vectoriser (the pip
llvmlite has no vector math library), so a loop that calls them runs one design per instruction.
These functions inline into the loop instead. Accuracy, measured over 1e7 random arguments
against numpy (tests/damper/test_lanes.py; sin and cos in tests/pantograph/test_lanes_engine.py):
exp within 1 ulp (Cody-Waite reduction by ln 2,
degree-13 Taylor polynomial on ``|r| <= ln 2 / 2``, truncation below 2e-16 of the result), log
within ~1.5 ulp (reduction to ``m`` in ``[sqrt(1/2), sqrt(2))``, the atanh series of
``f = (m - 1) / (m + 1)`` to ``f^21``, truncation below 3e-17). Domain: exp clamps its argument to
[-708, 709] (the result stays a normal float); log takes a positive normal argument (no
subnormal, zero, inf or NaN handling: the kernels' absolute pressures are positive and finite);
log1p takes ``x > -1``.
"""

from __future__ import annotations

import numba
from numba import types
from numba.core.extending import intrinsic

# fused multiply-add allowed; no reassociation (it would undo the two-part ln 2 reduction)
FASTMATH = {"contract", "nsz"}

_LN2_HI = 6.93147180369123816490e-01  # ln 2 split so that n * _LN2_HI is exact for |n| < 2^11
_LN2_LO = 1.90821492927058770002e-10
_LOG2E = 1.4426950408889634
_SQRT2 = 1.4142135623730951
_SHIFTER = 6755399441055744.0  # 1.5 * 2^52
_SHIFTER_BITS = 0x4338000000000000


@intrinsic
def _bits(typingctx, x):
    """The IEEE-754 bits of a float64 as an int64 (a bit cast, no conversion)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], context.get_value_type(types.int64))
    return types.int64(types.float64), codegen


@intrinsic
def _from_bits(typingctx, x):
    """The float64 whose IEEE-754 bits are the int64 ``x``."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], context.get_value_type(types.float64))
    return types.float64(types.int64), codegen


@numba.njit(inline="always", fastmath=FASTMATH, error_model="numpy")
def exp(x):
    """e^x for float64 x (clamped to [-708, 709]), within 1 ulp."""
    x = -708.0 if x < -708.0 else (709.0 if x > 709.0 else x)
    # n = nearest integer to x / ln 2 by the 1.5 2^52 shifter: no float-to-int conversion, no branch
    # (both measured to keep LLVM from vectorising a loop with two exp in it); its bits are 0x4338... + n
    shifted = x * _LOG2E + _SHIFTER
    n = shifted - _SHIFTER
    r = (x - n * _LN2_HI) - n * _LN2_LO
    p = 1.0 / 6227020800.0
    p = p * r + 1.0 / 479001600.0
    p = p * r + 1.0 / 39916800.0
    p = p * r + 1.0 / 3628800.0
    p = p * r + 1.0 / 362880.0
    p = p * r + 1.0 / 40320.0
    p = p * r + 1.0 / 5040.0
    p = p * r + 1.0 / 720.0
    p = p * r + 1.0 / 120.0
    p = p * r + 1.0 / 24.0
    p = p * r + 1.0 / 6.0
    p = p * r + 0.5
    p = p * r + 1.0
    p = p * r + 1.0
    return p * _from_bits((_bits(shifted) - _SHIFTER_BITS + 1023) << 52)


@numba.njit(inline="always", fastmath=FASTMATH, error_model="numpy")
def log(x):
    """ln x for positive normal float64 x, within ~1.5 ulp."""
    b = _bits(x)
    e = (b >> 52) - 1023
    m = _from_bits((b & 0x000FFFFFFFFFFFFF) | 0x3FF0000000000000)  # mantissa in [1, 2)
    big = m > _SQRT2
    m = 0.5 * m if big else m
    fe = float(e + 1 if big else e)
    g = m - 1.0
    f = g / (m + 1.0)
    f2 = f * f
    s = 2.0 / 21.0
    s = s * f2 + 2.0 / 19.0
    s = s * f2 + 2.0 / 17.0
    s = s * f2 + 2.0 / 15.0
    s = s * f2 + 2.0 / 13.0
    s = s * f2 + 2.0 / 11.0
    s = s * f2 + 2.0 / 9.0
    s = s * f2 + 2.0 / 7.0
    s = s * f2 + 2.0 / 5.0
    s = s * f2 + 2.0 / 3.0
    # ln m = 2 f + f^3 s, and 2 f = g - f g exactly in real arithmetic: the leading term keeps g's digits
    return fe * _LN2_HI + ((g - f * g + f * f2 * s) + fe * _LN2_LO)


@numba.njit(inline="always", fastmath=FASTMATH, error_model="numpy")
def log1p(x):
    """ln(1 + x) for x > -1, accurate for small x: ``u = 1 + x`` rounded, and the rounding
    error ``(u - 1) - x`` removed to first order (``ln(1 + x) = ln u - ((u - 1) - x) / u``)."""
    u = 1.0 + x
    return log(u) - ((u - 1.0) - x) / u


# sin and cos (appended for the pantograph's frame kinematics in SIMD lanes): Cody-Waite reduction by
# pi/2 in three parts (fdlibm's split: n * _PIO2_1 exact for |n| < 2^20), then Taylor polynomials on
# |r| <= pi/4 (sin to r^17, cos to r^16: truncation below 5e-17), the quadrant chosen by selects.
_PIO2_1 = 1.57079632673412561417e+00
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_3 = 2.02226624879595063154e-21
_TWO_OVER_PI = 6.36619772367581382433e-01


@numba.njit(inline="always", fastmath=FASTMATH, error_model="numpy")
def sincos(x):
    """(sin x, cos x) for float64 x with |x| < 1e5 (the reduction's domain), within ~2 ulp; no branch."""
    shifted = x * _TWO_OVER_PI + _SHIFTER
    n = shifted - _SHIFTER
    q = _bits(shifted) & 3  # the quadrant: n mod 4 (two's complement keeps it right for n < 0)
    r = ((x - n * _PIO2_1) - n * _PIO2_2) - n * _PIO2_3
    r2 = r * r
    s = -1.0 / 355687428096000.0
    s = s * r2 + 1.0 / 1307674368000.0
    s = s * r2 - 1.0 / 6227020800.0
    s = s * r2 + 1.0 / 39916800.0
    s = s * r2 - 1.0 / 362880.0
    s = s * r2 + 1.0 / 5040.0
    s = s * r2 - 1.0 / 120.0
    s = s * r2 + 1.0 / 6.0
    sr = r - r * r2 * s
    c = 1.0 / 20922789888000.0
    c = c * r2 - 1.0 / 87178291200.0
    c = c * r2 + 1.0 / 479001600.0
    c = c * r2 - 1.0 / 3628800.0
    c = c * r2 + 1.0 / 40320.0
    c = c * r2 - 1.0 / 720.0
    c = c * r2 + 1.0 / 24.0
    c = c * r2 - 0.5
    cr = 1.0 + r2 * c
    odd = (q & 1) == 1
    sin_x = cr if odd else sr
    cos_x = sr if odd else cr
    sin_x = -sin_x if q >= 2 else sin_x
    cos_x = -cos_x if (q == 1) | (q == 2) else cos_x
    return sin_x, cos_x
