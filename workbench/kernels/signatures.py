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

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.core.types.function_type import WrapperAddressProtocol
from numba.experimental.function_type import _get_jit_address, _get_wrapper_address
from numba.extending import intrinsic, typeof_impl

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


class FunctionHandle(WrapperAddressProtocol):
    """A compiled function with its address resolved once, for the integrators' first-class
    function arguments: numba re-resolves a dispatcher's address (signature normalisation,
    hashing) on every call that passes it, which was half the cost of a short flight.
    Callable from Python like the dispatcher it wraps."""

    def __init__(self, dispatcher, sig):
        self.dispatcher = dispatcher
        self._sig = sig
        self._addr = _get_wrapper_address(dispatcher, sig)
        self.numba_type = types.FunctionType(sig)
        # (C wrapper, numba calling convention) addresses, for :func:`function_value`
        self.addresses = (self._addr, _get_jit_address(dispatcher, sig))

    def __wrapper_address__(self):
        return self._addr

    def signature(self):
        return self._sig

    def __call__(self, *args):
        return self.dispatcher(*args)


@typeof_impl.register(FunctionHandle)
def _typeof_handle(val, c):
    # the type built once (numba's own typeof for the protocol rebuilds it at every call)
    return val.numba_type


def _value_builder(sig):
    fnty = types.FunctionType(sig)

    @intrinsic
    def build(typingctx, c_addr, jit_addr):
        """A first-class function value from its addresses (set by member name, so that
        the struct's layout in this numba version does not matter)."""
        def codegen(context, builder, signature, args):
            sfunc = cgutils.create_struct_proxy(fnty)(context, builder)
            voidptr = context.get_value_type(types.voidptr)
            model = context.data_model_manager[fnty]
            for name in model._fields:
                if name == "c_addr":
                    setattr(sfunc, name, builder.inttoptr(args[0], voidptr))
                elif name == "jit_addr":
                    setattr(sfunc, name, builder.inttoptr(args[1], voidptr))
                else:  # py_addr: no Python object is needed to call it
                    setattr(sfunc, name, ir.Constant(voidptr, None))
            return sfunc._getvalue()
        return fnty(types.int64, types.int64), codegen

    return build


# The integrators take the four functions as one int64 array of addresses (C wrapper and
# numba entry of each, :func:`addresses`) and rebuild the values with these: numba types
# every first-class function argument in Python at each call (about 4 us each), which
# dominated a short flight; an int64 array costs nothing to pass.
rhs_value = _value_builder(RHS)
event_value = _value_builder(EVENT)
apply_value = _value_builder(APPLY)
event_gradient_value = _value_builder(EVENT_GRADIENT)


def addresses(rhs, event, apply, event_gradient):
    """The int64 address array of four FunctionHandles, in the integrators' order."""
    import numpy as np

    out = []
    for h in (rhs, event, apply, event_gradient):
        out.extend(h.addresses)
    return np.array(out, dtype=np.int64)
