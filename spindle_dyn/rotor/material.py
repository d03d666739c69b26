"""Isotropic linear-elastic materials for beams and disks."""

from __future__ import annotations

from dataclasses import dataclass

from chatterkit import validation as val
from chatterkit.errors import InputError


@dataclass(frozen=True)
class Material:
    """Isotropic linear-elastic material.

    Parameters
    ----------
    E : float
        Young's modulus (Pa), > 0.
    nu : float
        Poisson's ratio, in (-1, 0.5). Used for the shear modulus (when ``G`` is not given)
        and for Cowper's shear factor.
    rho : float
        Density (kg/m^3), > 0.
    G : float, optional
        Shear modulus (Pa), > 0. Default ``E / (2 (1 + nu))``. Give it when a reference
        quotes E and G (for example Friswell et al. 2010: E = 211 GPa, G = 81.2 GPa).
    name : str, optional
        Free text.

    Examples
    --------
    >>> steel = Material(E=211e9, nu=0.3, rho=7810.0)
    >>> round(steel.shear_modulus / 1e9, 2)
    81.15
    """

    E: float
    nu: float
    rho: float
    G: float | None = None
    name: str = ""

    def __post_init__(self):
        object.__setattr__(self, "E", val.positive("E", self.E))
        object.__setattr__(self, "nu", val.in_range("nu", self.nu, -1.0, 0.5,
                                                    low_open=True, high_open=True))
        object.__setattr__(self, "rho", val.positive("rho", self.rho))
        if self.G is not None:
            object.__setattr__(self, "G", val.positive("G", self.G))

    @classmethod
    def from_moduli(cls, E: float, G: float, rho: float, name: str = "") -> "Material":
        """Material from Young's and shear moduli (Pa); ``nu = E / (2 G) - 1``."""
        E = val.positive("E", E)
        G = val.positive("G", G)
        nu = E / (2.0 * G) - 1.0
        if not -1.0 < nu < 0.5:
            raise InputError("G", G, f"E/3 < G < infinity so that nu = E/(2G) - 1 lies in (-1, 0.5); got nu = {nu:.4g}")
        return cls(E=E, nu=nu, rho=rho, G=G, name=name)

    @property
    def shear_modulus(self) -> float:
        """Shear modulus G (Pa)."""
        return float(self.G) if self.G is not None else self.E / (2.0 * (1.0 + self.nu))


STEEL = Material(E=211e9, nu=0.3, rho=7810.0, name="steel")
