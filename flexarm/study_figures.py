"""Figures and tables of notebooks 02-09 (assembly, eigenproblem, Table II, Figure 9 static,
convergence, independent codes, errata), in the house style of :mod:`flexarm.plotting`."""
