#!/usr/bin/env python3
"""The coefficients of src/math/arc_tangent.rs's two polynomials, and their fits' largest errors.

    pip install mpmath
    python3 scripts/arc_coefficients.py

- ARC_TANGENT: atan u = u + u·z·P(z), z = u², for |u| ≤ 1/2: P of degree 12 fits
  (atan √z − √z)/(z·√z) on [0, 1/4];
- ARC_SINE: asin x = x + x·z·Q(z), z = x², for |x| ≤ 1/2: Q of degree 13 fits
  (asin √z − √z)/(z·√z) on [0, 1/4].

Each is mpmath's Chebyshev fit at 50 digits (near the minimax polynomial), its coefficients
rounded to the nearest double, lowest degree first, as the Rust arrays hold them.
"""

import mpmath

mpmath.mp.dps = 50


def reduced(function, sixth_or_third):
    """(f(√z) − √z)/(z·√z), its limit at z = 0 given."""

    def of(z):
        if z == 0:
            return sixth_or_third
        root = mpmath.sqrt(z)
        return (function(root) - root) / (z * root)

    return of


def main():
    quarter = mpmath.mpf(1) / 4
    for name, function, limit, count in [
        ("ARC_TANGENT", mpmath.atan, mpmath.mpf(-1) / 3, 13),
        ("ARC_SINE", mpmath.asin, mpmath.mpf(1) / 6, 14),
    ]:
        coefficients, error = mpmath.chebyfit(reduced(function, limit), [0, quarter], count, error=True)
        print(f"// largest error of the fit: {mpmath.nstr(error, 3)}")
        print(f"const {name}: [f64; {count}] = [")
        for c in reversed(coefficients):
            print(f"    {float(c)!r},")
        print("];")


if __name__ == "__main__":
    main()
