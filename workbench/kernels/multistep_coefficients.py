"""The coefficients of MAESTRO's TWELVE (CR-132910 l. 8858-8978, Table I), derived exactly.

Summed-ordinate forms with ten back values (h = 1, f_j the derivative at t_j):

* Cowell corrector   y_{k+1} = PS_k + sum_i beta_i f_{k+2-i}    (i = 1: the new point f_{k+1})
* Stormer predictor  y_{k+1} = PS_k + sum_i alpha_i f_{k+1-i}   (i = 1: the newest back value f_k)
* Adams-Moulton      y'_{k+1} = IS_k + sum_i beta*_i f_{k+2-i}
* Adams-Bashforth    y'_{k+1} = IS_k + sum_i alpha*_i f_{k+1-i}

with IS_{k+1} = IS_k + f_{k+1}, PS_{k+1} = PS_k + IS_{k+1}. They come from the operator
identities of the backward difference nabla (E = e^{hD}, hD = -log(1 - nabla)):
nabla^2 y_{k+1} = sigma*(nabla) h^2 f_{k+1}, sigma*(t) = t^2/log^2(1 - t), and
nabla y'_{k+1} = gamma*(nabla) h f_{k+1}, gamma*(t) = -t/log(1 - t) (the correctors);
sigma(t) = sigma*(t)/(1 - t), gamma(t) = gamma*(t)/(1 - t) applied to f_k (the
predictors). Dividing by nabla^2 (nabla) turns the leading terms into the sums
(sigma*_0 = 1, sigma*_1 = -1: PS_{k+1} - IS_{k+1} = PS_k; gamma*_0 = 1: IS_k + f_{k+1}),
and the series kept to nabla^9 give the ten weights. The exact rationals reproduce the
printed table to 18 digits but for the misprinted beta_4 (.456997940716690716 for
6073979/13305600 = .456497940716690698, inventory sec. 3.11); sum beta = 1/12, sum
beta* = 1/2.
"""

from fractions import Fraction as Fr
from math import comb

TERMS = 12


def _series_inverse(a):
    """1/a(t) to TERMS coefficients (a_0 != 0)."""
    out = [Fr(0)] * TERMS
    out[0] = 1 / a[0]
    for k in range(1, TERMS):
        out[k] = -sum(a[j] * out[k - j] for j in range(1, k + 1)) / a[0]
    return out


def _times(a, b):
    return [sum(a[j] * b[k - j] for j in range(k + 1)) for k in range(TERMS)]


_L = [Fr(1, k + 1) for k in range(TERMS)]  # -log(1 - t) = t L(t)
_GAMMA_STAR = _series_inverse(_L)  # -t/log(1 - t)
_SIGMA_STAR = _times(_GAMMA_STAR, _GAMMA_STAR)  # t^2/log^2(1 - t)
_GEOMETRIC = [Fr(1)] * TERMS  # 1/(1 - t)
_GAMMA = _times(_GAMMA_STAR, _GEOMETRIC)
_SIGMA = _times(_SIGMA_STAR, _GEOMETRIC)


def _weights(series, first, extra_new=False):
    """The ten weights of sum_{j=first}^{first+9} series_j nabla^(j-first) f (f_newest first)."""
    w = [Fr(0)] * 10
    for j in range(first, first + 10):
        m = j - first
        for r in range(m + 1):
            w[r] += series[j] * (-1) ** r * comb(m, r)
    if extra_new:
        w[0] += 1
    return tuple(w)


BETA = _weights(_SIGMA_STAR, 2)
ALPHA = _weights(_SIGMA, 2)
BETA_STAR = _weights(_GAMMA_STAR, 1, extra_new=True)
ALPHA_STAR = _weights(_GAMMA, 1)

# Table I as printed (l. 8966-8978), for the comparison in the tests
PRINTED = {
    "alpha": (.709333000140291806, -2.94977592767957351, 7.56536563552188551, -12.9585332742103575,
              15.3441157607824274, -12.6715074479918229, 7.19372036335578001, -2.68438193943402276,
              .594237726972101971, -.0592405641233766233),
    "alpha_star": (3.4519884004562823, -13.8168372652617444, 35.4336533489658489, -60.8353967251883918,
                   72.1837392401194484, -59.7076813146344396, 33.9395391414141414, -12.6774970438512105,
                   2.80868181442400192, -.280189596443936721),
    "beta": (.0592405641233766233, .116927358906525573, -.283950542127625460, .456997940716690716,
             -.518014808301266634, .415493601691513357, -.230988982082732082, .0848526685505852171,
             -.0185565538820747153, .00183208573833573833),
    "beta_star": (.280189596443936721, .650092436016915182, -1.20830542528459194, 1.81090177569344235,
                  -1.99558147196168029, 1.57596093624739458, -.867866061407728073, .316787568141734808,
                  -.0689652038740580406, .00678584998463470685),
}
