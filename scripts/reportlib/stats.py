"""Statistics of the trend checks: Kendall's rank correlation, mean and standard deviation, the chi^2 survival
function."""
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
