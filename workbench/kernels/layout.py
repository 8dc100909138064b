"""The fixed slots every kernel agrees on: the Cartesian state block, the parameter
header, the discrete-state header, record kinds and integrator status codes.

Everything else about a flight's vectors is laid out per case by the engine
(:mod:`workbench.dynamics.compose`): each plugin instance gets its own block of the
parameter vector ``p`` and of the discrete vector ``d``, at offsets its kernels receive as
arguments (``o``, ``od``), so no plugin owns a global slot number.

The state block (Cowell formulation; NBODY integrates "all the state equations, adjoint
equations, and partial derivative equations ... simultaneously", TN D-7543, l. 892):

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
16    lambda_c   adjoint of c, eq. (46e), (lambda_c)_0 = 0    kg s/m
====  =========  ===========================================  ==========

Slots 14 and 15 are NBODY's eqs. (45d)-(45e): treating c and mdot0 as states with zero
rate lets one state-transition matrix carry the partial derivatives with respect to
them (eqs. (81)). Slot 16 is NBODY's 15th differential equation (Example 3 prints "15
DIFF.EQNS."), needed only by the exhaust-speed transversality condition of eq. (70b).

After the NY state slots come ``k`` sensitivity columns, column j occupying
``y[NY + j*NY : NY + (j+1)*NY]``: d y / d x_j for the level-1 independent variables.
"""

# --- the state block ---------------------------------------------------------------
IR = 0  # position x, y, z
IV = 3  # velocity
IM = 6  # mass
ILV = 7  # primer vector Lambda (adjoint of velocity)
ILR = 10  # adjoint of position Lambda_r
ILM = 13  # adjoint of mass lambda_m
IC = 14  # exhaust speed c
IMD = 15  # mass flow rate at 1 AU (negative)
ILC = 16  # adjoint of the exhaust speed lambda_c, eq. (46e) (kg s/m)
NY = 17  # length of the state block

# variables a force term may depend on, as the columns of its Jacobian (3 x NZ):
# R (0-2), V (3-5), m (6) and the unit thrust direction u (7-9)
NZ = 10
Z_U = 7
# variables of a propulsion model's thrust f = F/m and flow rate mdot (gradients 2 x NQ):
# R (0-2), V (3-5), m (6), c (7), mdot0 (8)
NQ = 9

# --- the summary a quantity kernel receives with the state (``c``, from the generated
# ``summary``): the thrust direction u times the engine flag, the thrust acceleration f
# at full throttle, the flow rate eps mdot, and the accelerations of the thrust-related
# terms (f u and the back-pressure loss) and of the surface forces (drag, lift, pressure)
C_U = 0
C_F = 3
C_MDOT = 4
C_THRUST = 5
C_SURFACE = 8
N_C = 11

# --- the parameter header: constants of the central body ----------------------------
P_MU = 0  # gravitational parameter, m^3/s^2
P_RADIUS = 1  # reference radius (altitude is r - P_RADIUS), m
P_OMEGA = 2  # rotation rate of the body and its atmosphere about +z, rad/s
P_HEADER = 8  # the first plugin block starts here

# --- the discrete header ------------------------------------------------------------
D_REVS = 0  # completed revolutions of the travel angle theta about +z (see quantities)
D_MODE = 1  # integration mode of a non-Cartesian formulation: 1 orbit elements, 0 rectangular
D_HEADER = 2

# --- records written by the integrators ----------------------------------------------
REC_STEP = 0
REC_START = 1
REC_EVENT = 2  # a located event; its index is in the record's event column
REC_END = 3
REC_PRINT = 4  # a point of the printout grid (NBODY's DELMAX)
REC_LIFTOFF = 5  # Earth-fixed lift-off point, written by the engine before the vertical rise
# record integer columns
RI_KIND = 0
RI_EVENT = 1
RI_STEP = 2
RI_CUTS = 3
N_RI = 4

# --- event kinds (declared by the plugins that own the events) -------------------------
EV_SWITCH = 0  # g > 0 at a step end means the discrete state is wrong: located, then the
#                action changes d (the right-hand side jumps; sensitivities jump, eq. (82))
EV_RECORD = 1  # g changes sign: located and recorded, the flight continues
EV_STOP = 2  # g changes sign: located; the segment ends there
EV_COUNTER = 3  # g changes sign: the action runs at the step end, no location

# --- integrator status codes ---------------------------------------------------------
DONE = 0  # reached t_end
EVENT = 1  # a stop event fired; its index in counters[C_EVENT]
MAX_STEPS = 2  # step limit reached
FAILED = 3  # non-finite state or step-size underflow

# counters (int64, shared with the caller, carried across the segments of a flight)
C_STEPS = 0  # accepted steps
C_CUTS = 1  # rejected steps (NBODY's cutback count k in "STEP= n. + k.")
C_FEV = 2  # right-hand-side evaluations
C_NREC = 3  # records written
C_EVENT = 4  # index of the stop event that ended the segment
C_OVERFLOW = 5  # 1 if the record buffer filled up
N_COUNTERS = 8
# float scratch shared with the caller
F_H = 0  # step size to use next
F_T = 1  # time reached by the integrator
N_FLOATS = 2
