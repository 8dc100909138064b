"""MAESTRO's analysis modes as mode plugins, each with its own case section: ``trim``
(mode 7, post-injection trim), ``approach`` (modes 1 and 2, the retro firing point and
attitude) and ``midcourse`` (mode 3, midcourse guidance). The computations are the core's
(:mod:`workbench.trim`, :mod:`workbench.retro`, :mod:`workbench.guidance`,
:mod:`workbench.bplane`, :mod:`workbench.pretarget`); these modules read the sections, fly
the case where a mode needs a trajectory and write the modes' blocks of the JSON."""
