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
16    lambda_c   adjoint of c, eq. (46e), (lambda_c)_0 = 0    kg s/m
====  =========  ===========================================  ==========

Slots 14 and 15 are NBODY's eqs. (45d)-(45e): treating c and mdot0 as state variables
with zero rate lets one state-transition matrix carry the partial derivatives with
respect to them, the same trick the manual uses for its analytic partials (eqs. (81)).

Slot 16 is NBODY's 15th differential equation (Example 3 prints "15 DIFF.EQNS."):
lambda_c' = mdot lambda / m, a quadrature needed only by the exhaust-speed transversality
condition T_c of eq. (70b); it feeds back into nothing and stays out of the step-size test.

After the NY state slots come ``k`` sensitivity columns, column j occupying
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
ILC = 16  # adjoint of the exhaust speed lambda_c, eq. (46e) (kg s/m)
NY = 17  # length of the state block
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
#              drag and lift tables, exit-area thrust loss); the Mach tables follow NP0
# slots 40-63: specified thrust programs and electric-vehicle terms
P_EARTH0 = 16
P_EARTH = 16  # 1: any term of workbench.kernels.earth_forces is on (the one guard in rhs)
P_OBLATE = 17  # 1: zonal harmonics J2-J4 of eqs. (29)-(31) (OBLATE)
P_AE = 18  # equatorial radius a_e of the zonal harmonics, m (Table I: 6 378 160)
P_J2 = 19  # zonal coefficients (Table I)
P_J3 = 20
P_J4 = 21
P_OMEGA = 22  # rotation rate of the central body and its atmosphere about +z, rad/s (ROTATE)
P_ATMOS = 23  # atmosphere model code, earth_forces.ATM_* (0: none, vacuum)
P_REFA = 24  # aerodynamic reference area S_ref of the stage, m^2 (REFA(i))
P_AEXIT = 25  # engine exit area A_e of the stage, m^2 (AEXIT(i)), thrust loss p A_e
P_THRUST0 = 40
# electric vehicle (workbench.engine.electric_vehicle) and specified thrust programs
P_POWER_ZONE = 40  # piece of eq. (8) in use, held over a step and switched at the located
#                    crossings of 0.13 and 0.652 AU: 0 from r, 1 cut-off (r < 0.13 AU),
#                    2 plateau (1.33), 3 the curve 2.825/r^2 - 1.825/r^2.5
P_ALF_N = 41  # number of fixed thrust angles (ALF, eqs. (50)-(52), 2-D); 0: none
P_ALF_ACTIVE = 42  # index 0..n-1 of the fixed angle in use, switched at located events
P_ALF0 = 43  # 43-47: the fixed angles alpha_i (rad), referenced as P_ALPHAC says
MAX_FIXED_ANGLES = 5
P_ALPHA_TIME = 48  # 1: alpha(t) from the ALFCOE table at P_ALPHA_TABLE (eq. (41))
NP0 = 64  # end of the scalar slots
# slots 64-213: Mach tables of eqs. (24)-(26), NBODY's CD0C, CDIC, CLC (l. 1325-1327):
# table k at P_MACH_TABLES + k*MACH_TABLE_LEN holds the number of Mach intervals n (0: no
# table), then the NBODY words M_1, (a, b, c)_1, M_2, ..., (a, b, c)_n, M_(n+1)
P_MACH_TABLES = 64
MACH_TABLE_LEN = 50  # 1 + 49 words: at most 12 intervals (Table III, 1308-1356)
TABLE_CD0, TABLE_CDI, TABLE_CL = 0, 1, 2
# slots 214-263: the ALFCOE thrust-angle table of eq. (41) (l. 1416), same form as a Mach
# table with time for Mach number: n, t_1, (a10, a11, a12)_1, t_2, ..., t_(n+1); angles in
# rad, alpha = a10 + a11 (t - 0) + a12 t^2 on (t_i, t_(i+1)) (t from departure, s)
P_ALPHA_TABLE = P_MACH_TABLES + 3 * MACH_TABLE_LEN
NP = P_ALPHA_TABLE + MACH_TABLE_LEN

STEER_OPTIMAL = 0
STEER_SPECIFIED = 1
STEER_NONE = 2
