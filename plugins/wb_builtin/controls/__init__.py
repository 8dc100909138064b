"""Built-in control laws (steering and engine switching): optimal primer steering with
the switching function (eqs. (47)-(49)), specified angles (eqs. (41)-(44)), the ALFCOE
table, the optimal choice among fixed angles (ALF, eqs. (50)-(52)); no thrust is the
absence of a control law."""
