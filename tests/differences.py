"""Central differences, the truth of the derivative tests: of a function of the state
vector, and of whole flights beside their integrated partials (each test keeps its own
tolerance)."""

import numpy as np


def central_difference(fn, y, j, h):
    """(fn(y + h e_j) - fn(y - h e_j)) / 2h, as an array."""
    yp, ym = y.copy(), y.copy()
    yp[j] += h
    ym[j] -= h
    return (np.asarray(fn(yp), dtype=float) - np.asarray(fn(ym), dtype=float)) / (2 * h)


def partials_and_differences(model, inputs, names, outputs, rel_step=1e-6, steps=None):
    """(flight, G, D): G[i, j] = d outputs[i] / d names[j] from the flight's integrated
    sensitivity columns, D the same by central differences of two whole flights, with a
    step of ``rel_step`` times the input's value (or ``steps[name]``, SI)."""
    inputs = dict(inputs)
    f = model.fly(inputs, names)
    assert f.ok, f.message
    G = np.array([f.gradient(n) @ f.sens for n in outputs])
    D = np.zeros_like(G)
    for j, name in enumerate(names):
        h = (steps or {}).get(name, rel_step * abs(inputs[name]))
        up, dn = dict(inputs), dict(inputs)
        up[name] += h
        dn[name] -= h
        fu, fd = model.fly(up), model.fly(dn)
        D[:, j] = [(fu.value(n) - fd.value(n)) / (2 * h) for n in outputs]
    return f, G, D
