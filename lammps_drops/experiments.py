"""What experiments on binary water-drop collisions give, as formulas (see ../shared/REFERENCES-water.md).

Only what has been checked against the published numbers is here.
"""
from __future__ import annotations


def ashgriz_poo_reflexive_we(ratio: float) -> float:
    """Ashgriz & Poo (1990): the Weber number We = rho U^2 d_s / sigma above which a head-on
    collision (impact parameter 0) of drops of diameter ratio ``ratio`` = d_s/d_l separates
    reflexively:
    We_c = 3 [7 (1 + D^3)^(2/3) - 4 (1 + D^2)] D (1 + D^3)^2 / (D^6 eta1 + eta2), with D the
    ratio and, at zero impact parameter, eta1 = 1, eta2 = D^3.  18.7 for equal drops, 34.7 at
    D = 0.5 (the numbers ../shared/REFERENCES-water.md lists).  For water drops of a few hundred
    um to about 1 mm in air, Oh about 0.003."""
    if not 0 < ratio <= 1:
        raise ValueError(f"ratio = {ratio}: must be in (0, 1]")
    D = ratio
    return 3 * (7 * (1 + D**3) ** (2 / 3) - 4 * (1 + D * D)) * D * (1 + D**3) ** 2 / (D**6 + D**3)
