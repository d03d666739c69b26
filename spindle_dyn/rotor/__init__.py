"""Rotor finite elements: Timoshenko beams, rigid disks, linear supports and their assembly.

Modules, in the order they build on each other: ``material``, ``beam`` (element matrices),
``shaft`` (sections and mesh), ``disk``, ``linear_bearing`` (linear supports and couplings),
``assembly`` (global sparse matrices, DOF lookup), ``modal`` (reduction and eigen-solutions),
``campbell``, ``response`` (FRFs, unbalance), ``rotor`` (the :class:`Rotor` facade); hot loops in
``_kernels``, figures in ``plot``. Imports only the base layer (``chatterkit``) and ``tooling``.
"""

from spindle_dyn.rotor.material import STEEL, Material
from spindle_dyn.rotor.beam import ElementMatrices, element_matrices
from spindle_dyn.rotor.shaft import Section, Shaft
from spindle_dyn.rotor.disk import Disk
from spindle_dyn.rotor.linear_bearing import LinearBearing
from spindle_dyn.rotor.assembly import Assembly, SystemMatrices
from spindle_dyn.rotor.modal import Modes
from spindle_dyn.rotor.campbell import CampbellResult
from spindle_dyn.rotor.response import UnbalanceResponse
from spindle_dyn.rotor.rotor import Rotor

__all__ = ["Material", "STEEL", "ElementMatrices", "element_matrices", "Section", "Shaft", "Disk",
           "LinearBearing", "Assembly", "SystemMatrices", "Modes", "CampbellResult",
           "UnbalanceResponse", "Rotor"]
