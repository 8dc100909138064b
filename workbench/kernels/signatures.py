"""The explicit numba signatures of the generated dynamics functions.

The engine generates, per structure, a module whose functions carry exactly these
signatures (:mod:`workbench.dynamics.codegen`); the integrators are compiled once with
the matching first-class function types and serve every combination of force terms,
control law, propulsion and events. Arrays are C-contiguous.

* ``rhs(t, y, p, d, k, dy, w)``: dy of the state block and of ``k`` sensitivity columns;
  ``w`` is a workspace of ``WORK`` floats the integrator allocates once.
* ``event(j, t, y, p, d, w) -> g``: value of event function j (state block only).
* ``apply(j, t, y, p, d) -> flag``: the action of event j (changes ``d``; 1 asks to stop).
* ``event_gradient(j, t, y, p, d, w, g)``: dg/dy over the state block into ``g``.
"""

from numba import types

_f8 = types.float64
_i8 = types.int64
_V = types.float64[::1]
_I = types.int64[::1]

RHS = types.void(_f8, _V, _V, _I, _i8, _V, _V)
EVENT = _f8(_i8, _f8, _V, _V, _I, _V)
APPLY = _i8(_i8, _f8, _V, _V, _I)
EVENT_GRADIENT = types.void(_i8, _f8, _V, _V, _I, _V, _V)

RHS_T = types.FunctionType(RHS)
EVENT_T = types.FunctionType(EVENT)
APPLY_T = types.FunctionType(APPLY)
EVENT_GRADIENT_T = types.FunctionType(EVENT_GRADIENT)
