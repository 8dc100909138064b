"""Layout of the integrated vector and of the parameter vector shared by the kernels.

NBODY integrates "all the state equations, adjoint equations, and partial derivative
equations ... simultaneously" (TN D-7543, l. 892). The compiled kernels work on one
flat float64 vector ``y``:

====  =========  ===========================================  ==========
slot  symbol     meaning                                      unit
====  =========  ===========================================  ==========
0-2   R          position relative to the central body        m
3-5   V          velocity                                     m/s
6     m          vehicle mass                                 kg
7-9   Lambda     primer vector (lambda_1..3), adjoint of V    kg s/m
10-12 Lambda_r   adjoint of R (lambda_4..6)                   kg/m
13    lambda_m   adjoint of m (lambda_7)                      -
14    c          exhaust speed I g, a constant state (45e)    m/s
15    mdot0      flow rate at 1 AU, negative, constant (45d)  kg/s
====  =========  ===========================================  ==========

Slots 14 and 15 are NBODY's eqs. (45d)-(45e): treating c and mdot0 as state variables
with zero rate lets one state-transition matrix carry the partial derivatives with
respect to them, the same trick the manual uses for its analytic partials (eqs. (81)).

After the 16 state slots come ``k`` sensitivity columns, column j occupying
``y[NY + j*NY : NY + (j+1)*NY]``: d y / d x_j for the level-1 independent variables.

The parameter vector ``p`` holds what is constant over a stage.
"""

# --- state slots -------------------------------------------------------------------
IR = 0  # position x, y, z
IV = 3  # velocity
IM = 6  # mass
ILV = 7  # primer vector Lambda (adjoint of velocity)
ILR = 10  # adjoint of position Lambda_r
ILM = 13  # adjoint of mass lambda_m
IC = 14  # exhaust speed c
IMD = 15  # mass flow rate at 1 AU (negative)
NY = 16  # length of the state block
NERR = 14  # slots that enter the step-size controller (c and mdot0 are constant)

# --- parameter slots ---------------------------------------------------------------
P_MU = 0  # gravitational parameter of the central body, m^3/s^2
P_STEER = 1  # 0: optimal (primer) steering, 1: specified angles, 2: no thrust
P_COAST = 2  # 1: coast arcs allowed (eq. 49), 0: all-propulsion
P_ALPHA = 3  # specified thrust angle alpha, rad (eq. 43)
P_BETA = 4  # out-of-plane angle beta, rad (eq. 43)
P_ALPHAC = 5  # 1: alpha measured from the circumferential direction (eq. 44)
P_SOLAR = 6  # 1: power ratio zeta(r) of eq. (8); 0: constant power
P_TSKIP0 = 8  # engine switches are ignored for TSKIP0 < t < TSKIP1 (l. 1505)
P_TSKIP1 = 9
P_RBODY = 10  # reference radius of the central body, m (altitude)
# slots 16-39: Earth environment and aerodynamics (oblateness, rotation, atmosphere,
#              drag and lift tables, exit-area thrust loss)
# slots 40-63: specified thrust programs and electric-vehicle terms
P_EARTH0 = 16
P_THRUST0 = 40
NP = 64

STEER_OPTIMAL = 0
STEER_SPECIFIED = 1
STEER_NONE = 2
