"""Built-in propulsion models: thrust acceleration f = F/m and flow rate at full throttle,
with their derivatives over q = (R, V, m, c, mdot0)."""
