"""Net mass of a launch vehicle: the payload ratio NBODY prints (C(437), PAYLOAD RATIO).

TN D-7543, l. 300-302: the payload ratio of a launch vehicle "is the same as that defined
as net spacecraft mass for electric vehicles (eq. (2)) with the absence of the electric
powerplant and planetary retropropulsion terms":

    m_n/m0 = m_f/m0 - k_t m_p/m0 - k_s,

with m_p the propellant burnt (all stages; dropped stage masses are in neither m_f nor
m_p), the tankage of eq. (9) and the structure factor of eq. (10). Example 4 (l. 2531-2535)
forms k_s from the engines' specific weights: engine mass = w f/g, with f the stage's
rated thrust (f0 = (f/m0 g) m0 g for a thrust-to-weight input, |mdot0| I g for a flow-rate
input), 0.02 (1.25)(2e6) + (1/3)(140)(1200) = 106 000 kg = 0.053 m0. With its k_t = 0.1 the
printed 0.03334 follows from the mass ratio 0.16940 (l. 2888).
"""

from __future__ import annotations

from typing import Mapping, Sequence


def structure_factor(inputs: Mapping[str, float], stages: Sequence, thrust_inputs: Sequence[str]) -> float:
    """k_s: ``vehicle.structure_factor`` plus the engine masses of the stages' specific
    weights over the lift-off mass. ``stages`` are the flown stage summaries (m_start),
    ``thrust_inputs`` each stage's thrust input form."""
    k_s = inputs.get("vehicle.structure_factor", 0.0)
    if not stages:
        return k_s
    m0 = stages[0].m_start
    for s, form in zip(stages, thrust_inputs):
        w = inputs.get(f"stage[{s.index}].engine_specific_weight", 0.0)
        if w == 0.0:
            continue
        if form == "thrust_to_weight":
            thrust_mass = inputs[f"stage[{s.index}].thrust_to_weight"] * s.m_start  # f0 / g
        elif form == "flow_rate":
            thrust_mass = inputs[f"stage[{s.index}].flow_rate"] * inputs[f"stage[{s.index}].isp"]  # |mdot| I
        else:
            thrust_mass = 0.0
        k_s += w * thrust_mass / m0
    return k_s


def payload_ratio(m0: float, m_final: float, propellant: float, k_t: float, k_s: float) -> float:
    """m_n/m0 = m_f/m0 - k_t m_p/m0 - k_s (eqs. (2), (9), (10) without m_ps and m_r)."""
    return m_final / m0 - k_t * propellant / m0 - k_s
