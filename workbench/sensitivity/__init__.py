"""Global sensitivity and uncertainty: parameter distributions and the SALib methods.

:mod:`workbench.sensitivity.distributions` maps unit-hypercube samples to physical parameter
values (uniform, normal with a tolerance, truncated normal, log-uniform, discrete sets);
:mod:`workbench.sensitivity.methods` runs Sobol' and Morris through SALib on any model function
and summarises the propagated samples. The study kind ``sensitivity`` orchestrates them.
"""
