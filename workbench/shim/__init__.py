"""Shim-stack valve plates: Kirchhoff annular-plate solver (eqs. 15-17) and Ce identification."""
