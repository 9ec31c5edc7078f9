"""The paper's laws (Eqs. 7, 9-13, 17), for the curves; the fits themselves are analyse's."""
import math

from .constants import AREA, ETA, MREF, X0, Y0


def eq7(v, a, alpha, wstar):
    return a * v ** alpha + wstar


def eq9(m, dx0, zeta):
    """Delta x = Delta x_0 exp(-zeta eta M_w) [m]."""
    return dx0 * math.exp(-zeta * ETA * m)


def h_of(m, dx0, zeta):
    x = X0 + eq9(m, dx0, zeta)
    return 2 * AREA * (x + Y0) / (x * x * Y0)


def k_tilde(muk, h):
    return muk / (1 - math.exp(-muk * h)) - 1 / h


def janssen_constant(m, muk, dx0, zeta):
    return 1 - math.exp(-muk * h_of(m, dx0, zeta))


def janssen_dynamic(m, muk, dx0, zeta):
    mu_eff = muk / k_tilde(muk, h_of(MREF, dx0, zeta))
    h = h_of(m, dx0, zeta)
    return 1 - math.exp(-mu_eff * k_tilde(muk, h) * h)
