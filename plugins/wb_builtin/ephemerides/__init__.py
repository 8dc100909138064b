"""Built-in ephemerides (plugin kind ``ephemerides``): NBODY's analytic mean elements and
the JPL DE kernels."""
