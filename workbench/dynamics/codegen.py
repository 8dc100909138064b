"""Write a stage structure's dynamics as a Python module, compile it with numba's disk
cache, and import it.

The generated module holds, with the explicit signatures of
:mod:`workbench.kernels.signatures`:

* ``rhs``: the state equations of the formulation (Cowell: R' = V, V' = sum of the force
  terms + thrust, m' = eps mdot) and, when the control law integrates costates, the
  adjoint equations from the composed Jacobian (DESIGN.md sec. 4):
  ``Lambda' = -Lambda_r - (da/dV)^T Lambda``, ``Lambda_r' = -(da/dR)^T Lambda - lambda_m
  dmdot/dR``, ``lambda_m' = -(da/dm)^T Lambda``, ``lambda_c' = -dH/dc``, i.e. minus the
  derivatives of H = Lambda_r.V + Lambda.a + lambda_m mdot at fixed control (TN D-7543
  eq. (46) when a is the point mass and the thrust). With NBODY's reduced adjoints only
  the terms that NBODY kept enter (l. 462). With ``k`` sensitivity columns it also
  integrates the variational equations S' = (df/dy) S as structured products of the
  terms' Jacobian blocks (no matrix is formed and nothing is allocated per call);
* ``event``, ``apply``, ``event_gradient``: the stage's events (plugins', the case's
  events on any quantity, the travel-angle counter and the mass floor);
* ``initialize`` (the discrete state at a stage start) and ``jacobian`` (the full
  df/dy, for checks).

Kernels a plugin does not supply are replaced by compiled central differences of the
ones it does (:mod:`workbench.kernels.fd`): a Jacobian by differences of the
acceleration, a Hessian by differences of the Jacobian, a gradient by differences of
the function.

The module's file name is the digest of its source and of the source files of every
kernel module it imports (and of :mod:`workbench.kernels`): numba checks only a cached
function's own file, so a changed kernel anywhere gives a new module rather than a stale
cache. Numeric values stay in ``p``; only a new structure compiles.
"""

from __future__ import annotations

import hashlib
import importlib
import inspect
import os
import sys
import tempfile
from pathlib import Path

from ..kernels.layout import (C_F, C_MDOT, C_SURFACE, C_THRUST, C_U, D_REVS, IC, ILC, ILM, ILR, ILV, IM,
                              IMD, IR, IV, N_C, NY)
from .structure import Placed, Structure
from ..kernels import jit

# generated modules import the plugins' kernels by name and are compiled by numba: the
# deferred kernels (workbench.kernels.jit) become dispatchers before any is generated
jit.materialize()

_KERNELS_DIR = Path(__file__).resolve().parents[1] / "kernels"

# z = (R, V, m, u) columns of a force Jacobian; q = (R, V, m, c, mdot0) of a propulsion one
_Z_OF = {"r": (0, 1, 2), "v": (3, 4, 5), "m": (6,), "u": (7, 8, 9)}
_Q_OF = {"r": (0, 1, 2), "v": (3, 4, 5), "m": (6,), "c": (7,), "mdot0": (8,)}
_Q_SLOT = (IR, IR + 1, IR + 2, IV, IV + 1, IV + 2, IM, IC, IMD)  # y slot of each q
# du/d(R, V, Lambda): columns 0-8 and the y slots they multiply
_U_OF = {"r": (0, 1, 2), "v": (3, 4, 5), "lambda": (6, 7, 8)}
_U_SLOT = (IR, IR + 1, IR + 2, IV, IV + 1, IV + 2, ILV, ILV + 1, ILV + 2)

# workspace layout (floats)
W_J, W_JA, W_HA, W_U, W_G, W_HT = 0, 30, 60, 160, 187, 205
W_YP, W_YP2, W_YP3, W_YPE = 286, 303, 320, 337
W_JT, W_JP, W_JM, W_GT, W_GP, W_GM, W_UP = 354, 384, 414, 444, 462, 480, 498
W_C = 525  # the summary c handed to quantity kernels in event functions
W_YC = 536  # the Cartesian copy of a non-Cartesian formulation's state (orbit elements)
WORK = 553


def cache_dir() -> Path:
    """Where generated modules live: ``dynamics`` in the workbench's cache folder
    ($WORKBENCH_CACHE_DIR, else the user's cache folder)."""
    from ..registry import cache_root

    return cache_root() / "dynamics"


class _Refs:
    """Aliases of the kernel functions the module imports."""

    def __init__(self):
        self.alias: dict[tuple[str, str], str] = {}
        self.files: set[str] = set()

    def __call__(self, fn) -> str:
        py = getattr(fn, "py_func", fn)
        mod, name = py.__module__, py.__name__
        if jit.resolve(getattr(importlib.import_module(mod), name, None)) is not jit.resolve(fn):
            raise TypeError(f"kernel {mod}.{name} must be a module-level function of an importable module")
        key = (mod, name)
        if key not in self.alias:
            self.alias[key] = f"K{len(self.alias)}_{name}"
            try:
                self.files.add(inspect.getfile(py))
            except TypeError:
                pass
        return self.alias[key]

    def imports(self) -> list[str]:
        return [f"from {m} import {n} as {a}" for (m, n), a in sorted(self.alias.items(), key=lambda x: x[1])]


def _z(depends) -> list[int]:
    return sorted({i for dep in depends for i in _Z_OF.get(dep, ())})


class _Writer:
    def __init__(self, s: Structure):
        self.s = s
        self.ref = _Refs()
        self.out: list[str] = []
        self.notices: list[str] = []
        self.svc_index = {id(pl.c): pl for pl in s.services}

    # -- helpers ----------------------------------------------------------------------
    def emit(self, text: str = "", indent: int = 0):
        for line in text.splitlines() or [""]:
            self.out.append(("    " * indent + line) if line.strip() else "")

    def svc_args(self, names, owner: Placed, y="y") -> tuple[list[str], list[str]]:
        """Lines computing the services ``names`` of ``owner`` at state ``y`` and the argument names."""
        lines, args = [], []
        for n in names:
            c = owner.c.services[n]
            pl = self.svc_index[id(c)]
            var = f"sv_{pl.ident}_{y}"
            lines.append(f"{var} = {self.ref(c.kernels.evaluate)}(t, {y}, p, {pl.o})")
            args.append(var)
        return lines, args

    def ctx(self, pl: Placed) -> str:
        return f"p, {pl.o}, d, {pl.od}"

    # -- calls: the plugin's kernel where it has one, a compiled fallback otherwise ----------
    def jac_call(self, pl: Placed, J: str, y: str = "y", u: str = "u", sv: str = "") -> str:
        k = pl.c.kernels
        if k.jacobian is not None:
            return f"{self.ref(k.jacobian)}(t, {y}, {u}, {self.ctx(pl)}{sv}, {J})"
        return f"jacfd_{pl.ident}(t, {y}, {u}, p, d, w, {J}{sv})"

    def vjp_call(self, pl: Placed, sv: str = "") -> str:
        k = pl.c.kernels
        if k.vjp is not None:
            return f"{self.ref(k.vjp)}(t, y, u, L, {self.ctx(pl)}{sv})"
        return f"vjpfd_{pl.ident}(t, y, u, L, p, d, w{sv})"

    def hess_call(self, pl: Placed, H: str, sv: str = "") -> str:
        k = pl.c.kernels
        if k.hessian is not None:
            return f"{self.ref(k.hessian)}(t, y, u, L, {self.ctx(pl)}{sv}, {H})"
        return f"hessfd_{pl.ident}(t, y, u, L, p, d, w, {H}{sv})"

    def _perturbed_services(self, pl: Placed, y: str, tag: str) -> tuple[list[str], str]:
        lines, args = self.svc_args(pl.c.kernels.services, pl, y)
        lines = [line.replace(f"_{y} =", f"_{tag} =", 1) for line in lines]
        args = [a.replace(f"_{y}", f"_{tag}") for a in args]
        return lines, "".join(f", {x}" for x in args)

    # -- force-term fallbacks (loops: one call site per kernel keeps the compile short) -------
    def force_helpers(self, pl: Placed, adjoint: bool):
        k = pl.c.kernels
        acc = self.ref(k.acceleration)
        names = k.services
        svp = "".join(f", sv{j}" for j in range(len(names)))
        zs = _z(k.depends)
        zx = tuple(z for z in zs if z < 7)
        zu = [z for z in zs if z >= 7]
        if k.jacobian is None:
            self.notices.append(f"{pl.c.label or pl.c.name}: no Jacobian, central differences of the acceleration")
            self.emit("@njit(cache=True, error_model='numpy')")
            self.emit(f"def jacfd_{pl.ident}(t, y, u, p, d, w, J{svp}):")
            self.emit(f"yp = w[{W_YP}:{W_YP + NY}]\nfor c in range({NY}):\n    yp[c] = y[c]", 1)
            if zx:
                self.emit(f"for z in {zx}:", 1)
                self.emit("h = fd_step(y, z)\nyp[z] = y[z] + h", 2)
                lines, a = self._perturbed_services(pl, "yp", "p")
                for line in lines:
                    self.emit(line, 2)
                self.emit(f"ap = {acc}(t, yp, u, {self.ctx(pl)}{a})\nyp[z] = y[z] - h", 2)
                lines, a = self._perturbed_services(pl, "yp", "m")
                for line in lines:
                    self.emit(line, 2)
                self.emit(f"am = {acc}(t, yp, u, {self.ctx(pl)}{a})\nyp[z] = y[z]", 2)
                self.emit("for r in range(3):\n    J[r, z] += (ap[r] - am[r]) / (2.0 * h)", 2)
            if zu:
                self.emit("for c in range(3):", 1)
                self.emit("h = 6e-6\nup = (u[0] + (h if c == 0 else 0.0), u[1] + (h if c == 1 else 0.0), "
                          "u[2] + (h if c == 2 else 0.0))\num = (u[0] - (h if c == 0 else 0.0), "
                          "u[1] - (h if c == 1 else 0.0), u[2] - (h if c == 2 else 0.0))", 2)
                self.emit(f"ap = {acc}(t, y, up, {self.ctx(pl)}{svp})\nam = {acc}(t, y, um, {self.ctx(pl)}{svp})", 2)
                self.emit("for r in range(3):\n    J[r, 7 + c] += (ap[r] - am[r]) / (2.0 * h)", 2)
            self.emit("return", 1)
            self.emit()
        if adjoint and k.vjp is None:
            self.emit("@njit(cache=True, error_model='numpy')")
            self.emit(f"def vjpfd_{pl.ident}(t, y, u, L, p, d, w{svp}):")
            self.emit(f"Jt = w[{W_JT}:{W_JT + 30}].reshape((3, 10))\nJt[:, :] = 0.0", 1)
            self.emit(self.jac_call(pl, "Jt", sv=svp), 1)
            terms = ", ".join(f"L[0] * Jt[0, {c}] + L[1] * Jt[1, {c}] + L[2] * Jt[2, {c}]" for c in range(7))
            self.emit(f"return ({terms})", 1)
            self.emit()
        if adjoint and k.hessian is None:
            # d2(L.a)/dz2 by central differences of the Jacobian (analytic or not)
            self.emit("@njit(cache=True, error_model='numpy')")
            self.emit(f"def hessfd_{pl.ident}(t, y, u, L, p, d, w, H{svp}):")
            self.emit(f"yp = w[{W_YP2}:{W_YP2 + NY}]\nfor c in range({NY}):\n    yp[c] = y[c]", 1)
            self.emit(f"Jp = w[{W_JP}:{W_JP + 30}].reshape((3, 10))\nJm = w[{W_JM}:{W_JM + 30}].reshape((3, 10))", 1)
            rows = "(" + ", ".join(map(str, zs)) + ",)"
            if zx:
                self.emit(f"for z in {zx}:", 1)
                self.emit("Jp[:, :] = 0.0\nJm[:, :] = 0.0\nh = fd_step(y, z)\nyp[z] = y[z] + h", 2)
                lines, a = self._perturbed_services(pl, "yp", "p")
                for line in lines:
                    self.emit(line, 2)
                self.emit(self.jac_call(pl, "Jp", y="yp", sv=a) + "\nyp[z] = y[z] - h", 2)
                lines, a = self._perturbed_services(pl, "yp", "m")
                for line in lines:
                    self.emit(line, 2)
                self.emit(self.jac_call(pl, "Jm", y="yp", sv=a) + "\nyp[z] = y[z]", 2)
                self.emit(f"for r in {rows}:\n    H[r, z] += (L[0] * (Jp[0, r] - Jm[0, r]) + L[1] * (Jp[1, r] - "
                          "Jm[1, r]) + L[2] * (Jp[2, r] - Jm[2, r])) / (2.0 * h)", 2)
            if zu:
                self.emit("for c in range(3):", 1)
                self.emit("Jp[:, :] = 0.0\nJm[:, :] = 0.0\nh = 6e-6\nup = (u[0] + (h if c == 0 else 0.0), "
                          "u[1] + (h if c == 1 else 0.0), u[2] + (h if c == 2 else 0.0))\n"
                          "um = (u[0] - (h if c == 0 else 0.0), u[1] - (h if c == 1 else 0.0), "
                          "u[2] - (h if c == 2 else 0.0))", 2)
                self.emit(self.jac_call(pl, "Jp", u="up", sv=svp) + "\n" + self.jac_call(pl, "Jm", u="um", sv=svp), 2)
                self.emit(f"for r in {rows}:\n    H[r, 7 + c] += (L[0] * (Jp[0, r] - Jm[0, r]) + L[1] * (Jp[1, r] - "
                          "Jm[1, r]) + L[2] * (Jp[2, r] - Jm[2, r])) / (2.0 * h)", 2)
            self.emit("return", 1)
            self.emit()

    # -- control and propulsion helpers -------------------------------------------------
    def control_helpers(self, pl: Placed):
        k = pl.c.kernels
        self.emit("@njit(cache=True, error_model='numpy')")
        self.emit("def dirjac(t, y, p, d, w, U):")
        if k.direction_jacobian is not None:
            self.emit(f"{self.ref(k.direction_jacobian)}(t, y, {self.ctx(pl)}, U)", 1)
        else:
            cols = tuple(sorted({c for dep in k.depends for c in _U_OF.get(dep, ())}))
            slots = tuple(_U_SLOT[c] for c in cols)
            d_fn = self.ref(k.direction)
            self.emit(f"yp = w[{W_YP}:{W_YP + NY}]\nfor c in range({NY}):\n    yp[c] = y[c]", 1)
            self.emit(f"for i in range({len(cols)}):", 1)
            self.emit(f"c = {cols}[i]\ns = {slots}[i]\nh = fd_step(y, s)\nyp[s] = y[s] + h\n"
                      f"up = {d_fn}(t, yp, {self.ctx(pl)})\nyp[s] = y[s] - h\num = {d_fn}(t, yp, {self.ctx(pl)})\n"
                      "yp[s] = y[s]\nfor r in range(3):\n    U[r, c] += (up[r] - um[r]) / (2.0 * h)", 2)
        self.emit("return", 1)
        self.emit()

    def propulsion_helpers(self, pl: Placed):
        k = pl.c.kernels
        qs = tuple(sorted({c for dep in k.depends for c in _Q_OF.get(dep, ())}))
        slots = tuple(_Q_SLOT[c] for c in qs)
        thrust = self.ref(k.thrust)
        self.emit("@njit(cache=True, error_model='numpy')")
        self.emit("def pjac(t, y, p, d, w, G):")
        if k.jacobian is not None:
            self.emit(f"{self.ref(k.jacobian)}(t, y, {self.ctx(pl)}, G)", 1)
        else:
            self.emit(f"yp = w[{W_YP}:{W_YP + NY}]\nfor c in range({NY}):\n    yp[c] = y[c]", 1)
            self.emit(f"for i in range({len(qs)}):", 1)
            self.emit(f"c = {qs}[i]\ns = {slots}[i]\nh = fd_step(y, s)\nyp[s] = y[s] + h\n"
                      f"fp, mp = {thrust}(t, yp, {self.ctx(pl)})\nyp[s] = y[s] - h\n"
                      f"fm, mm = {thrust}(t, yp, {self.ctx(pl)})\nyp[s] = y[s]\n"
                      "G[0, c] += (fp - fm) / (2.0 * h)\nG[1, c] += (mp - mm) / (2.0 * h)", 2)
        self.emit("return", 1)
        self.emit()
        self.emit("@njit(cache=True, error_model='numpy')")
        self.emit("def pvjp(t, y, p, d, w, wf, wm):")
        if k.vjp is not None:
            self.emit(f"return {self.ref(k.vjp)}(t, y, {self.ctx(pl)}, wf, wm)", 1)
        else:
            self.emit(f"Gt = w[{W_GT}:{W_GT + 18}].reshape((2, 9))\nGt[:, :] = 0.0\npjac(t, y, p, d, w, Gt)", 1)
            self.emit("return (" + ", ".join(f"wf * Gt[0, {c}] + wm * Gt[1, {c}]" for c in range(9)) + ")", 1)
        self.emit()
        self.emit("@njit(cache=True, error_model='numpy')")
        self.emit("def phess(t, y, p, d, w, wf, wm, H):")
        if k.hessian is not None:
            self.emit(f"{self.ref(k.hessian)}(t, y, {self.ctx(pl)}, wf, wm, H)", 1)
        else:
            self.emit(f"yp = w[{W_YP3}:{W_YP3 + NY}]\nfor c in range({NY}):\n    yp[c] = y[c]", 1)
            self.emit(f"Gp = w[{W_GP}:{W_GP + 18}].reshape((2, 9))\nGm = w[{W_GM}:{W_GM + 18}].reshape((2, 9))", 1)
            self.emit(f"for i in range({len(qs)}):", 1)
            self.emit(f"c = {qs}[i]\ns = {slots}[i]\nGp[:, :] = 0.0\nGm[:, :] = 0.0\nh = fd_step(y, s)\n"
                      "yp[s] = y[s] + h\npjac(t, yp, p, d, w, Gp)\nyp[s] = y[s] - h\npjac(t, yp, p, d, w, Gm)\n"
                      f"yp[s] = y[s]\nfor r in {qs}:\n    H[r, c] += (wf * (Gp[0, r] - Gm[0, r]) + "
                      "wm * (Gp[1, r] - Gm[1, r])) / (2.0 * h)", 2)
        self.emit("return", 1)
        self.emit()

    # -- the right-hand side ------------------------------------------------------------
    def engine(self, I):
        """Lines setting the engine factor ``eps``, the direction ``dx, dyy, dz``, the thrust
        direction ``u = eps (dx, dyy, dz)`` and the full-throttle ``f, mdot``.

        ``eps`` is the control's discrete engine flag (or 1), or, for a control with a
        ``throttle`` kernel, a continuous throttle of the switching value
        ``hsw = (f Lambda.dir + lambda_m mdot) / |mdot0|`` (eq. (47)'s kappa for a constant
        flow rate, kappa zeta(r) with solar power): then also ``eps_h = d eps / d hsw`` and
        ``lamd = Lambda.dir`` for the variational equations."""
        ctl, prop = self.s.control, self.s.propulsion
        ck = ctl.c.kernels
        direction = f"dx, dyy, dz = {self.ref(ck.direction)}(t, y, {self.ctx(ctl)})"
        thrust = f"f, mdot = {self.ref(prop.c.kernels.thrust)}(t, y, {self.ctx(prop)})"
        if ck.throttle is not None:
            self.emit(f"{direction}\n{thrust}", I)
            self.emit(f"lamd = y[{ILV}] * dx + y[{ILV + 1}] * dyy + y[{ILV + 2}] * dz", I)
            self.emit(f"hsw = (f * lamd + y[{ILM}] * mdot) / (-y[{IMD}])", I)
            self.emit(f"eps, eps_h = {self.ref(ck.throttle)}(t, y, {self.ctx(ctl)}, hsw)", I)
            self.emit("u = (eps * dx, eps * dyy, eps * dz)", I)
            return
        if ck.engine_slot is not None:
            self.emit(f"eps = float(d[{ctl.od + ck.engine_slot}])", I)
        else:
            self.emit("eps = 1.0", I)
        self.emit(f"{direction}\nu = (eps * dx, eps * dyy, eps * dz)\n{thrust}", I)

    def rhs(self):
        """``_rhs`` (the state block) and ``_rhs_var`` (with k sensitivity columns): plain
        functions, compiled with the RHS signature on first use (:func:`compiled`), so that
        a structure flown without partials never compiles its variational equations."""
        self._rhs("_rhs", variational=False)
        self._rhs("_rhs_var", variational=True)

    def _rhs(self, name: str, variational: bool):
        s = self.s
        thrusting = s.thrusting
        cart = getattr(s.formulation, "cartesian", True)
        self.emit(f"def {name}(t, {'y' if cart else 'ye'}, p, d, k, dy, w):")
        I = 1  # noqa: E741
        if not cart:  # the force, control and propulsion kernels see the Cartesian state
            # fo: the formulation's parameter block, for its emitted rates and its kernels
            self.emit(f"fo = {s.o_form}\ny = w[{W_YC}:{W_YC + NY}]\n"
                      f"{self.ref(s.formulation.kernels.to_cartesian)}(t, ye, y, p, fo, d)", I)
        # services once per evaluation
        svc_var = {}
        for pl in s.services:
            var = f"sv_{pl.ident}"
            self.emit(f"{var} = {self.ref(pl.c.kernels.evaluate)}(t, y, p, {pl.o})", I)
            svc_var[id(pl.c)] = var
        if thrusting:
            self.engine(I)
        else:
            self.emit("eps = 0.0\nu = (0.0, 0.0, 0.0)\nf = 0.0\nmdot = 0.0", I)
        self.emit("ax = 0.0\nay = 0.0\naz = 0.0", I)
        for pl in s.forces:
            k = pl.c.kernels
            args = "".join(f", {svc_var[id(pl.c.services[n])]}" for n in k.services)
            self.emit(f"a = {self.ref(k.acceleration)}(t, y, u, {self.ctx(pl)}{args})", I)
            self.emit("ax += a[0]\nay += a[1]\naz += a[2]", I)
        if thrusting:
            self.emit("ax += f * u[0]\nay += f * u[1]\naz += f * u[2]", I)
        if cart:
            s.formulation.emit_rates(self.emit, I)
        else:
            s.formulation.emit_rates(self.emit, I, self.ref)
        for pl in s.forces:  # a force term with its own propellant (a thrust table): m' += its flow
            if getattr(pl.c.kernels, "mass_rate", None) is not None:
                self.emit(f"dy[{IM}] += {self.ref(pl.c.kernels.mass_rate)}(t, y, {self.ctx(pl)})", I)
        if s.costates:
            self.emit(f"L = (y[{ILV}], y[{ILV + 1}], y[{ILV + 2}])\nlm = y[{ILM}]", I)
            self.emit("h0 = 0.0\nh1 = 0.0\nh2 = 0.0\nh3 = 0.0\nh4 = 0.0\nh5 = 0.0\nh6 = 0.0\nhc = 0.0", I)
            for pl in s.adjoint_forces():
                args = "".join(f", {svc_var[id(pl.c.services[n])]}" for n in pl.c.kernels.services)
                self.emit(f"v = {self.vjp_call(pl, args)}", I)
                self.emit("h0 += v[0]\nh1 += v[1]\nh2 += v[2]\nh3 += v[3]\nh4 += v[4]\nh5 += v[5]\nh6 += v[6]", I)
            if thrusting:
                self.emit("lu = L[0] * u[0] + L[1] * u[1] + L[2] * u[2]", I)
                self.emit("q = pvjp(t, y, p, d, w, lu, eps * lm)", I)
                self.emit("h0 += q[0]\nh1 += q[1]\nh2 += q[2]\nh3 += q[3]\nh4 += q[4]\nh5 += q[5]\nh6 += q[6]\n"
                          "hc += q[7]", I)
            self.emit(f"dy[{ILV}] = -y[{ILR}] - h3\ndy[{ILV + 1}] = -y[{ILR + 1}] - h4\n"
                      f"dy[{ILV + 2}] = -y[{ILR + 2}] - h5", I)
            self.emit(f"dy[{ILR}] = -h0\ndy[{ILR + 1}] = -h1\ndy[{ILR + 2}] = -h2\ndy[{ILM}] = -h6\n"
                      f"dy[{ILC}] = -hc", I)
        else:
            self.emit(f"for i in range({ILV}, {ILM + 1}):\n    dy[i] = 0.0\ndy[{ILC}] = 0.0", I)
        if variational:
            self.emit("if k == 0:\n    return", I)
            if cart:  # a non-Cartesian formulation carries no sensitivity columns
                self.variational(svc_var)
        self.emit()
        self.emit()

    def variational(self, svc_var):
        s = self.s
        I = 1  # noqa: E741
        thrusting = s.thrusting
        zs_all = sorted({z for pl in s.forces for z in _z(pl.c.kernels.depends)})
        adj = s.adjoint_forces()
        separate = s.costates and len(adj) != len(s.forces)
        self.emit(f"J = w[{W_J}:{W_J + 30}].reshape((3, 10))\nJ[:, :] = 0.0", I)
        for pl in s.forces:
            args = "".join(f", {svc_var[id(pl.c.services[n])]}" for n in pl.c.kernels.services)
            self.emit(self.jac_call(pl, "J", sv=args), I)
        # the column of the departure epoch (p[o_core + 1], -1 without): the terms that read the
        # planets at epoch + t force it with their explicit epoch derivatives
        timed = [pl for pl in s.forces if getattr(pl.c.kernels, "time_partial", None) is not None]
        if timed:
            self.emit(f"je = int(p[{s.o_core + 1}])\nta0 = 0.0\nta1 = 0.0\nta2 = 0.0\ntl0 = 0.0\ntl1 = 0.0\n"
                      "tl2 = 0.0", I)
            self.emit("if je >= 0:", I)
            lam = "L" if s.costates else "(0.0, 0.0, 0.0)"
            adj_ids = {id(x) for x in adj}
            for pl in timed:
                self.emit(f"tp = {self.ref(pl.c.kernels.time_partial)}(t, y, u, {lam}, {self.ctx(pl)})", I + 1)
                self.emit("ta0 += tp[0]\nta1 += tp[1]\nta2 += tp[2]", I + 1)
                if s.costates and id(pl) in adj_ids:
                    self.emit("tl0 += tp[3]\ntl1 += tp[4]\ntl2 += tp[5]", I + 1)
        JA = "J"
        zs_adj = sorted({z for pl in adj for z in _z(pl.c.kernels.depends)})
        if s.costates:
            if separate:
                JA = "JA"
                self.emit(f"JA = w[{W_JA}:{W_JA + 30}].reshape((3, 10))\nJA[:, :] = 0.0", I)
                for pl in adj:
                    args = "".join(f", {svc_var[id(pl.c.services[n])]}" for n in pl.c.kernels.services)
                    self.emit(self.jac_call(pl, "JA", sv=args), I)
            self.emit(f"HA = w[{W_HA}:{W_HA + 100}].reshape((10, 10))\nHA[:, :] = 0.0", I)
            for pl in adj:
                args = "".join(f", {svc_var[id(pl.c.services[n])]}" for n in pl.c.kernels.services)
                self.emit(self.hess_call(pl, "HA", sv=args), I)
        us, qs = [], []
        if thrusting:
            us = sorted({c for dep in s.control.c.kernels.depends for c in _U_OF.get(dep, ())})
            qs = sorted({c for dep in s.propulsion.c.kernels.depends for c in _Q_OF.get(dep, ())})
            self.emit(f"U = w[{W_U}:{W_U + 27}].reshape((3, 9))\nU[:, :] = 0.0\ndirjac(t, y, p, d, w, U)", I)
            self.emit(f"G = w[{W_G}:{W_G + 18}].reshape((2, 9))\nG[:, :] = 0.0\npjac(t, y, p, d, w, G)", I)
            if s.costates:
                self.emit(f"HT = w[{W_HT}:{W_HT + 81}].reshape((9, 9))\nHT[:, :] = 0.0\n"
                          "phess(t, y, p, d, w, lu, eps * lm, HT)", I)
        self.emit("for j in range(k):", I)
        I = 2  # noqa: E741
        self.emit(f"b = {NY} * (1 + j)", I)
        self.emit("\n".join(f"s{i} = y[b + {i}]" for i in range(NY)), I)
        throttled = thrusting and s.control.c.kernels.throttle is not None
        if throttled:
            # du = eps U dz + dir deps, deps = eps_h dhsw: the throttle follows the state
            for r in range(3):
                terms = " + ".join(f"U[{r}, {c}] * s{_U_SLOT[c]}" for c in us) or "0.0"
                self.emit(f"dd{r} = {terms}", I)
        elif thrusting and us:
            # du = eps U dz
            for r in range(3):
                terms = " + ".join(f"U[{r}, {c}] * s{_U_SLOT[c]}" for c in us)
                self.emit(f"du{r} = eps * ({terms})", I)
        else:
            self.emit("du0 = 0.0\ndu1 = 0.0\ndu2 = 0.0", I)
        # dq for the thrust: (R, V, m, c, mdot0)
        if thrusting and qs:
            self.emit("df = " + " + ".join(f"G[0, {c}] * s{_Q_SLOT[c]}" for c in qs), I)
            self.emit("dmd = " + " + ".join(f"G[1, {c}] * s{_Q_SLOT[c]}" for c in qs), I)
        else:
            self.emit("df = 0.0\ndmd = 0.0", I)
        if throttled:
            self.emit(f"dlamd = dx * s{ILV} + dyy * s{ILV + 1} + dz * s{ILV + 2} + y[{ILV}] * dd0 + "
                      f"y[{ILV + 1}] * dd1 + y[{ILV + 2}] * dd2", I)
            self.emit(f"deps = eps_h * (df * lamd + f * dlamd + s{ILM} * mdot + y[{ILM}] * dmd + hsw * s{IMD}) "
                      f"/ (-y[{IMD}])", I)
            self.emit("du0 = eps * dd0 + dx * deps\ndu1 = eps * dd1 + dyy * deps\ndu2 = eps * dd2 + dz * deps", I)
        zx = [z for z in zs_all if z < 7]
        zu = [z for z in zs_all if z >= 7]
        for r in range(3):
            terms = [f"J[{r}, {z}] * s{z}" for z in zx] + [f"J[{r}, {z}] * du{z - 7}" for z in zu]
            if thrusting:
                terms.append(f"u[{r}] * df + f * du{r}")
            self.emit(f"dy[b + {IV + r}] = " + (" + ".join(terms) if terms else "0.0"), I)
        self.emit(f"dy[b + {IR}] = s{IV}\ndy[b + {IR + 1}] = s{IV + 1}\ndy[b + {IR + 2}] = s{IV + 2}", I)
        if timed:
            self.emit(f"if j == je:\n    dy[b + {IV}] += ta0\n    dy[b + {IV + 1}] += ta1\n    dy[b + {IV + 2}] += ta2", I)
        self.emit(f"dy[b + {IM}] = eps * dmd{' + deps * mdot' if throttled else ''}\ndy[b + {IC}] = 0.0\n"
                  f"dy[b + {IMD}] = 0.0", I)
        if s.costates:
            zax = [z for z in zs_adj if z < 7]
            zau = [z for z in zs_adj if z >= 7]
            # the variation of the flow term's weight eps lambda_m
            dwm = f"(eps * s{ILM} + lm * deps)" if throttled else f"eps * s{ILM}"
            if thrusting:
                self.emit(f"dlu = s{ILV} * u[0] + s{ILV + 1} * u[1] + s{ILV + 2} * u[2] + "
                          "L[0] * du0 + L[1] * du1 + L[2] * du2", I)
            for r in range(7):
                terms = []
                if r in zs_adj:
                    terms += [f"HA[{r}, {z}] * s{z}" for z in zax]
                    terms += [f"HA[{r}, {z}] * du{z - 7}" for z in zau]
                    terms += [f"{JA}[{i}, {r}] * s{ILV + i}" for i in range(3)]
                if thrusting and r in qs:  # q and z coincide on R, V, m
                    terms.append(f"dlu * G[0, {r}] + {dwm} * G[1, {r}]")
                    terms.append(" + ".join(f"HT[{r}, {c}] * s{_Q_SLOT[c]}" for c in qs))
                self.emit(f"dh{r} = " + (" + ".join(terms) if terms else "0.0"), I)
            self.emit(f"dy[b + {ILV}] = -s{ILR} - dh3\ndy[b + {ILV + 1}] = -s{ILR + 1} - dh4\n"
                      f"dy[b + {ILV + 2}] = -s{ILR + 2} - dh5", I)
            self.emit(f"dy[b + {ILR}] = -dh0\ndy[b + {ILR + 1}] = -dh1\ndy[b + {ILR + 2}] = -dh2\n"
                      f"dy[b + {ILM}] = -dh6", I)
            if timed:
                self.emit(f"if j == je:\n    dy[b + {ILR}] -= tl0\n    dy[b + {ILR + 1}] -= tl1\n"
                          f"    dy[b + {ILR + 2}] -= tl2", I)
            if thrusting:
                terms = ["dlu * G[0, 7]", f"{dwm} * G[1, 7]"]
                if 7 in qs:
                    terms.append(" + ".join(f"HT[7, {c}] * s{_Q_SLOT[c]}" for c in qs))
                self.emit(f"dy[b + {ILC}] = -(" + " + ".join(terms) + ")", I)
            else:
                self.emit(f"dy[b + {ILC}] = 0.0", I)
        else:
            self.emit(f"for i in range({ILV}, {ILM + 1}):\n    dy[b + i] = 0.0\ndy[b + {ILC}] = 0.0", I)

    def summary(self):
        """``summary(t, y, p, d, w, c)``: the thrust direction, thrust, flow and the thrust and
        surface accelerations at a point (the ``c`` of the quantity kernels)."""
        s = self.s
        self.emit("@njit(cache=True, error_model='numpy')")
        self.emit("def summary(t, y, p, d, w, c):")
        for pl in s.services:
            self.emit(f"sv_{pl.ident} = {self.ref(pl.c.kernels.evaluate)}(t, y, p, {pl.o})", 1)
        if s.thrusting:
            self.engine(1)
        else:
            self.emit("eps = 0.0\nu = (0.0, 0.0, 0.0)\nf = 0.0\nmdot = 0.0", 1)
        self.emit(f"for i in range(3):\n    c[{C_U} + i] = u[i]\n    c[{C_THRUST} + i] = f * u[i]\n"
                  f"    c[{C_SURFACE} + i] = 0.0\nc[{C_F}] = f\nc[{C_MDOT}] = eps * mdot", 1)
        for pl in s.forces:
            cat = pl.c.category
            if cat not in ("thrust", "surface"):
                continue
            k = pl.c.kernels
            args = "".join(f", sv_{self.svc_index[id(pl.c.services[n])].ident}" for n in k.services)
            base = C_THRUST if cat == "thrust" else C_SURFACE
            self.emit(f"a = {self.ref(k.acceleration)}(t, y, u, {self.ctx(pl)}{args})", 1)
            self.emit(f"for i in range(3):\n    c[{base} + i] += a[i]", 1)
        self.emit("return", 1)
        self.emit()

    # -- events -------------------------------------------------------------------------
    def event_value(self, slot, y="y") -> list[str]:
        """Lines ending in ``return <g>`` for one event slot."""
        s = self.s
        if slot.decl is not None:
            e, pl = slot.decl, slot.owner
            lines, args = self.svc_args(e.services, pl, y)
            a = "".join(f", {x}" for x in args)
            return lines + [f"return {self.ref(e.function)}(t, {y}, {self.ctx(pl)}, {e.index}{a})"]
        if slot.user >= 0 or slot.arming >= 0:
            j = slot.user if slot.user >= 0 else slot.arming
            ue = s.user_events[j]
            q, owner = (ue.quantity, ue.owner) if slot.user >= 0 else (ue.armed, ue.armed_owner)
            decl = q.decl
            lines, args = ([], [])
            if decl.services:
                lines, args = self.svc_args(decl.services, owner, y)
            a = "".join(f", {x}" for x in args)
            o, od = (owner.o, owner.od) if owner is not None else (0, 0)
            target = s.o_user + 2 * j + (0 if slot.user >= 0 else 1)
            return lines + [f"c = w[{W_C}:{W_C + N_C}]", f"summary(t, {y}, p, d, w, c)",
                            f"return {self.ref(decl.value)}(t, {y}, c, p, {o}, d, {od}{a}) - p[{target}]"]
        if slot.core == "theta":
            return [f"return {y}[{IR + 1}]"]
        if slot.core == "mass-floor":
            return [f"return {y}[{IM}] - p[{s.o_core}]"]
        if slot.core == "formulation":  # the formulation's switch of integration mode
            return [f"return {self.ref(s.formulation.kernels.mode_event)}(t, {y}, p, {s.o_form}, d)"]
        if slot.core == "formulation-reset":  # g > 0: the formulation's state is due for a reset
            ye = y if getattr(s.formulation, "cartesian", True) else "ye"
            return [f"return {self.ref(s.formulation.kernels.reset_event)}(t, {ye}, {y}, p, {s.o_form}, d)"]
        raise AssertionError(slot)

    def events(self):
        s = self.s
        cart = getattr(s.formulation, "cartesian", True)
        to_cart = None if cart else self.ref(s.formulation.kernels.to_cartesian)
        self.emit("@njit(EVENT, cache=True, error_model='numpy')")
        self.emit(f"def event(j, t, {'y' if cart else 'ye'}, p, d, w):")
        if not cart:
            self.emit(f"y = w[{W_YC}:{W_YC + NY}]\n{to_cart}(t, ye, y, p, {s.o_form}, d)", 1)
        for j, slot in enumerate(s.events):
            self.emit(f"if j == {j}:  # {slot.name}", 1)
            for line in self.event_value(slot):
                self.emit(line, 2)
        self.emit("return 0.0", 1)
        self.emit()
        self.emit("@njit(APPLY, cache=True, error_model='numpy')")
        self.emit(f"def apply(j, t, {'y' if cart else 'ye'}, p, d):")
        if not cart:
            self.emit(f"y = np.empty({NY})\n{to_cart}(t, ye, y, p, {s.o_form}, d)", 1)
        for j, slot in enumerate(s.events):
            body = []
            if slot.decl is not None:
                if slot.decl.action is not None:
                    body.append(f"return {self.ref(slot.decl.action)}(t, y, {self.ctx(slot.owner)}, "
                                f"{slot.decl.index})")
            elif slot.user >= 0:
                if s.user_events[slot.user].once:
                    body.append(f"d[{slot.enable}] = 0")
            elif slot.arming >= 0:
                target = next(x for x in s.events if x.user == slot.arming)
                body.append(f"d[{target.enable}] = 1\nd[{slot.enable}] = 0")
            elif slot.core == "theta":
                body.append(f"if y[{IR}] < 0.0:\n    d[{D_REVS}] += 1 if y[{IR + 1}] < 0.0 else -1")
            elif slot.core in ("mass-floor", "formulation"):
                body.append("return 1")
            elif slot.core == "formulation-reset":  # resets the integration state in place, goes on
                ye = "y" if cart else "ye"
                body.append(f"return {self.ref(s.formulation.kernels.reset)}(t, {ye}, y, p, {s.o_form}, d)")
            if body:
                self.emit(f"if j == {j}:", 1)
                for b in body:
                    self.emit(b, 2)
                if not body[-1].startswith("return"):
                    self.emit("return 0", 2)
        self.emit("return 0", 1)
        self.emit()
        self.emit("def _event_gradient(j, t, y, p, d, w, g):")
        self.emit(f'"""dg/dy of event j into g[0:{NY}] and dg/dt (its explicit time dependence, 0 unless the '
                  f'kernel sets it) into g[{NY}]."""', 1)
        self.emit(f"g[{NY}] = 0.0", 1)
        for j, slot in enumerate(s.events):
            grad = None
            if slot.decl is not None and slot.decl.gradient is not None:
                e, pl = slot.decl, slot.owner
                lines, args = self.svc_args(e.services, pl)
                a = "".join(f", {x}" for x in args)
                grad = lines + [f"{self.ref(e.gradient)}(t, y, {self.ctx(pl)}, {e.index}{a}, g)"]
            elif slot.user >= 0 and s.user_events[slot.user].quantity.decl.gradient is not None:
                ue = s.user_events[slot.user]
                decl = ue.quantity.decl
                lines, args = ([], [])
                if decl.services:
                    lines, args = self.svc_args(decl.services, ue.owner)
                a = "".join(f", {x}" for x in args)
                o, od = (ue.owner.o, ue.owner.od) if ue.owner is not None else (0, 0)
                grad = lines + [f"c = w[{W_C}:{W_C + N_C}]", "summary(t, y, p, d, w, c)",
                                f"{self.ref(decl.gradient)}(t, y, c, p, {o}, d, {od}{a}, g)"]
            elif slot.core == "mass-floor":
                grad = [f"for i in range({NY}):\n    g[i] = 0.0\ng[{IM}] = 1.0"]
            if grad:
                self.emit(f"if j == {j}:", 1)
                for line in grad:
                    self.emit(line, 2)
                self.emit("return", 2)
        # central differences for the rest, the explicit time dependence included (a moving
        # body's shadow, an event on the flight time)
        self.emit(f"yp = w[{W_YPE}:{W_YPE + NY}]", 1)
        self.emit(f"for i in range({NY}):\n    yp[i] = y[i]", 1)
        self.emit(f"for i in range({NY}):", 1)
        self.emit("h = fd_step(y, i)\nyp[i] = y[i] + h\ngp = event(j, t, yp, p, d, w)\n"
                  "yp[i] = y[i] - h\ngm = event(j, t, yp, p, d, w)\nyp[i] = y[i]\n"
                  "g[i] = (gp - gm) / (2.0 * h)", 2)
        self.emit(f"h = 1e-7 * max(abs(t), 1.0)\ng[{NY}] = (event(j, t + h, y, p, d, w) - event(j, t - h, y, p, d, w))"
                  " / (2.0 * h)", 1)
        self.emit()

    def initialize(self):
        s = self.s
        self.emit("@njit(cache=True, error_model='numpy')")
        self.emit("def initialize(t, y, p, d):")
        self.emit('"""The discrete state at the start of a stage (the revolution count is kept)."""', 1)
        for pl in s.placed():
            if pl.c.initialize is not None:
                self.emit(f"{self.ref(pl.c.initialize)}(t, y, {self.ctx(pl)})", 1)
        for j, slot in enumerate(s.events):
            if slot.decl is not None:
                self.emit(f"d[{slot.enable}] = {1 if slot.decl.enabled else 0}", 1)
            elif slot.user >= 0:
                ue = s.user_events[slot.user]
                if ue.armed is None:
                    self.emit(f"d[{slot.enable}] = 1", 1)
                else:
                    arm = next(x for x in s.events if x.arming == slot.user)
                    decl = ue.armed.decl
                    o, od = (ue.armed_owner.o, ue.armed_owner.od) if ue.armed_owner is not None else (0, 0)
                    lines, args = ([], [])
                    if decl.services:
                        lines, args = self.svc_args(decl.services, ue.armed_owner)
                    for line in lines:
                        self.emit(line, 1)
                    a = "".join(f", {x}" for x in args)
                    self.emit(f"c = np.empty({N_C})\nw = np.empty(WORK)\nsummary(t, y, p, d, w, c)", 1)
                    self.emit(f"armed = {self.ref(decl.value)}(t, y, c, p, {o}, d, {od}{a}) > "
                              f"p[{s.o_user + 2 * slot.user + 1}]", 1)
                    self.emit(f"d[{slot.enable}] = 1 if armed else 0\nd[{arm.enable}] = 0 if armed else 1", 1)
            elif slot.arming >= 0:
                continue
            else:
                self.emit(f"d[{slot.enable}] = 1", 1)
        self.emit("return", 1)
        self.emit()
        self.emit("def jacobian(t, y, p, d, w, A):")
        self.emit('"""The full df/dy of the state block into A (NY x NY), through the variational product."""', 1)
        self.emit(f"ye = np.zeros({NY * (NY + 1)})\nye[:{NY}] = y[:{NY}]\nfor i in range({NY}):\n"
                  f"    ye[{NY} + i * {NY} + i] = 1.0\ndye = np.empty({NY * (NY + 1)})\n"
                  f"compiled('rhs_var')(t, ye, p, d, {NY}, dye, w)\n"
                  f"A[:, :] = dye[{NY}:].reshape({NY}, {NY}).T", 1)
        self.emit()

    def module(self) -> str:
        s = self.s
        body_start = len(self.out)
        adjoint = {id(pl) for pl in s.adjoint_forces()} if s.costates else set()
        for pl in s.forces:
            self.force_helpers(pl, id(pl) in adjoint)
        if s.thrusting:
            self.control_helpers(s.control)
            self.propulsion_helpers(s.propulsion)
        self.rhs()
        self.summary()
        self.events()
        self.initialize()
        self.emit('''_SIGNATURES = {"rhs": RHS, "rhs_var": RHS, "event_gradient": EVENT_GRADIENT}
_COMPILED = {}


def compiled(name):
    """``rhs``, ``rhs_var``, ``event_gradient``, ``event`` or ``apply`` as a FunctionHandle
    for the integrators: compiled with its explicit signature (and numba's disk cache) on
    first use, its address resolved once."""
    f = _COMPILED.get(name)
    if f is None:
        if name in ("event", "apply"):
            f = FunctionHandle(globals()[name], EVENT if name == "event" else APPLY)
        else:
            sig = _SIGNATURES[name]
            f = FunctionHandle(njit(sig, cache=True, error_model="numpy")(globals()["_" + name]), sig)
        _COMPILED[name] = f
    return f
''')
        body = self.out[body_start:]
        summary = [f"formulation {type(s.formulation).__name__}, adjoints {s.adjoints}, {len(s.forces)} force terms, "
                   f"control {s.control.c.name if s.control else 'none'}, "
                   f"propulsion {s.propulsion.c.name if s.propulsion else 'none'}, {len(s.events)} events"]
        head = ['"""Generated by workbench.dynamics.codegen; do not edit.', "", *summary, "",
                "Events: " + "; ".join(f"{j} {e.name}" for j, e in enumerate(s.events)), '"""', "",
                "import math  # noqa: F401", "", "import numpy as np", "from numba import njit", "",
                "from workbench.kernels.fd import fd_step  # noqa: F401",
                "from workbench.kernels.signatures import APPLY, EVENT, EVENT_GRADIENT, RHS, FunctionHandle",
                *self.ref.imports(), "", f"WORK = {WORK}", f"NP = {s.n_p}", f"ND = {s.n_d}", "", ""]
        return "\n".join(head + body) + "\n"


def generate(structure: Structure) -> tuple[str, list[str], set[str]]:
    """Source of the module, the fallback notices, and the kernel files it depends on."""
    w = _Writer(structure)
    src = w.module()
    return src, w.notices, w.ref.files


def digest(source: str, files) -> str:
    h = hashlib.sha256(source.encode())
    for f in sorted(set(files) | {str(p) for p in _KERNELS_DIR.glob("*.py")}):
        try:
            h.update(Path(f).read_bytes())
        except OSError:
            h.update(f.encode())
    return h.hexdigest()[:20]


#: modules already imported in this process, by (source, kernel files): a flight reads its
#: module many times (every quantity, every summary), and the digest reads every kernel file
_LOADED: dict = {}


def load(source: str, files):
    """Import the module for ``source`` from the cache folder (written once, atomically)."""
    memo = (source, tuple(sorted(files)))
    mod = _LOADED.get(memo)
    if mod is None:
        mod = _LOADED[memo] = _import(source, files)
    return mod


def _import(source: str, files):
    key = digest(source, files)
    name = f"wb_dynamics_{key}"
    if name in sys.modules:
        return sys.modules[name]
    folder = cache_dir()
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.py"
    if not path.exists() or path.read_text() != source:
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(fd, "w") as fh:
            fh.write(source)
        os.replace(tmp, path)
    return jit.module_from_file(name, path)
