"""Design-space exploration: studies over a parameter file, each candidate judged by the
same pipeline as ``geomgen check`` (certified sweep included), on a process pool or Dask.

Modules: ``keypaths`` (dotted paths into nested data), ``study`` (the study file),
``samplers`` (grid, Sobol, NSGA-II), ``evaluate`` (one candidate), ``store`` (the SQLite
store and the folder lock), ``runners`` (process pool, Dask), ``loop`` (the study loop).
"""
