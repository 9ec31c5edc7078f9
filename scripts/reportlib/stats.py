"""Statistics of the trend checks: Kendall's rank correlation, mean and standard deviation, the chi^2 survival
function, Student's t survival function (the regularized incomplete beta) and ordinary least squares; Python's
standard library only."""
import math


def kendall(xs, ys):
    """Kendall's tau-b between xs and ys and the one-sided p-value of tau > 0 (normal approximation with the
    tie-corrected variance of Kendall 1970); (nan, nan) for fewer than three points."""
    n = len(xs)
    if n < 3:
        return float("nan"), float("nan")
    conc = disc = tx = ty = 0
    for i in range(n):
        for j in range(i + 1, n):
            sx = (xs[i] > xs[j]) - (xs[i] < xs[j])
            sy = (ys[i] > ys[j]) - (ys[i] < ys[j])
            if sx == 0 and sy == 0:
                continue
            if sx == 0:
                tx += 1
            elif sy == 0:
                ty += 1
            elif sx == sy:
                conc += 1
            else:
                disc += 1
    denom = math.sqrt((conc + disc + tx) * (conc + disc + ty))
    if denom == 0:
        return float("nan"), float("nan")
    tau = (conc - disc) / denom

    def ties(v):
        counts = {}
        for x in v:
            counts[x] = counts.get(x, 0) + 1
        return [t for t in counts.values() if t > 1]
    txs, tys = ties(xs), ties(ys)
    var = (n * (n - 1) * (2 * n + 5) - sum(t * (t - 1) * (2 * t + 5) for t in txs)
           - sum(t * (t - 1) * (2 * t + 5) for t in tys)) / 18
    var += sum(t * (t - 1) for t in txs) * sum(t * (t - 1) for t in tys) / (2 * n * (n - 1))
    var += (sum(t * (t - 1) * (t - 2) for t in txs) * sum(t * (t - 1) * (t - 2) for t in tys)
            / (9 * n * (n - 1) * (n - 2)))
    z = (conc - disc) / math.sqrt(var) if var > 0 else float("nan")
    return tau, 0.5 * math.erfc(z / math.sqrt(2)) if math.isfinite(z) else float("nan")


def mean_sd(v):
    """Mean and sample standard deviation (nan for fewer than two values)."""
    if not v:
        return float("nan"), float("nan")
    m = sum(v) / len(v)
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else float("nan")


def chi2_survival(x, k):
    """P(chi^2_k >= x): the regularized upper incomplete gamma Q(k/2, x/2) (series / continued fraction)."""
    s, x = k / 2.0, x / 2.0
    if x <= 0:
        return 1.0
    lead = math.exp(-x + s * math.log(x) - math.lgamma(s))
    if x < s + 1:
        term = total = 1.0 / s
        n = 1
        while abs(term) > 1e-15 * abs(total) and n < 1000:
            term *= x / (s + n)
            total += term
            n += 1
        return max(0.0, 1.0 - total * lead)
    b, c, d = x + 1 - s, 1e300, 1 / (x + 1 - s)
    hh = d
    for i in range(1, 1000):
        an = -i * (i - s)
        b += 2
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1 / d
        delta = d * c
        hh *= delta
        if abs(delta - 1) < 1e-15:
            break
    return lead * hh


def betainc(a, b, x):
    """The regularized incomplete beta function I_x(a, b) (continued fraction of Numerical Recipes, 3rd ed., 6.4)."""
    if x <= 0:
        return 0.0
    if x >= 1:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log(1 - x))
    if x > (a + 1) / (a + b + 2):
        return 1.0 - betainc(b, a, 1 - x)
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1)
    d = 1 / (tiny if abs(d) < tiny else d)
    h = d
    for m in range(1, 1000):
        for num in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                    -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1 + num * d
            d = 1 / (tiny if abs(d) < tiny else d)
            c = 1 + num / c
            c = tiny if abs(c) < tiny else c
            h *= d * c
        if abs(d * c - 1) < 1e-15:
            break
    return front * h / a


def student_t_sf(t, dof):
    """P(T >= t) for Student's t with dof degrees of freedom: I_{dof/(dof+t^2)}(dof/2, 1/2) / 2 for t >= 0."""
    if not (math.isfinite(t) and dof > 0):
        return float("nan")
    p = 0.5 * betainc(dof / 2.0, 0.5, dof / (dof + t * t))
    return p if t >= 0 else 1.0 - p


def least_squares(X, y):
    """Ordinary least squares y = X b (X a list of rows): (b, the covariance s^2 (X^T X)^-1, the residual degrees of
    freedom, s) by the normal equations, Gauss-Jordan with partial pivoting; None when X^T X is singular or no degree
    of freedom is left."""
    n, k = len(X), len(X[0]) if X else 0
    if n <= k or k == 0:
        return None
    a = [[sum(X[r][i] * X[r][j] for r in range(n)) for j in range(k)] + [1.0 if i == j else 0.0 for j in range(k)]
         for i in range(k)]
    scale = max(abs(a[i][i]) for i in range(k)) or 1.0
    for col in range(k):
        piv = max(range(col, k), key=lambda r: abs(a[r][col]))
        if abs(a[piv][col]) <= 1e-12 * scale:
            return None
        a[col], a[piv] = a[piv], a[col]
        p = a[col][col]
        a[col] = [v / p for v in a[col]]
        for r in range(k):
            if r != col and a[r][col] != 0.0:
                f = a[r][col]
                a[r] = [v - f * w for v, w in zip(a[r], a[col])]
    inv = [row[k:] for row in a]
    xty = [sum(X[r][i] * y[r] for r in range(n)) for i in range(k)]
    b = [sum(inv[i][j] * xty[j] for j in range(k)) for i in range(k)]
    res = [y[r] - sum(X[r][i] * b[i] for i in range(k)) for r in range(n)]
    dof = n - k
    s2 = sum(e * e for e in res) / dof
    return b, [[s2 * v for v in row] for row in inv], dof, math.sqrt(s2)
