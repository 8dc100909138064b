"""MAESTRO's analysis modes as mode plugins, each with its own case section: ``trim``
(mode 7, post-injection trim), ``approach`` (modes 1 and 2, the retro firing point and
attitude), ``midcourse`` (mode 3, midcourse guidance) and ``tracking`` (VISIB, DOPLER, VIEW
and SUNMIN along the case's flight, :mod:`workbench.tracking`). The computations are the core's
(:mod:`workbench.trim`, :mod:`workbench.retro`, :mod:`workbench.guidance`,
:mod:`workbench.bplane`, :mod:`workbench.pretarget`); these modules read the sections, fly
the case where a mode needs a trajectory and write the modes' blocks of the JSON."""
