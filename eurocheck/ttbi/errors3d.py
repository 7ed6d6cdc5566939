"""The errors of the coupled crossing (`simulate`, `crossing3d`, `states3d`, `track3d`)."""

from __future__ import annotations


class TTBIError(RuntimeError):
    """The coupled simulation could not be completed."""


class TTBI3DError(TTBIError):
    """The 3D crossing could not be computed (bad input, no static equilibrium, divergence)."""


class CrossingNotCompleted(TTBI3DError):
    """The integration left the model's range: a wheelset beyond its contact table (a derailment in
    the model) or a result that is not a finite number. The sweep records the crossing as not
    completed instead of stopping."""
