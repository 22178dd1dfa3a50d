"""Figures and tables of notebook 12 (payload, hub and joint stiffness), in the house style of
:mod:`flexarm.plotting`."""
