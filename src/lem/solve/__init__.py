"""Equilibrium solvers (sec. 4): they see a model (lem.elements.base) and constraints only."""
