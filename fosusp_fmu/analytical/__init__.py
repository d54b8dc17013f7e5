"""Analytical references for the quarter car (the model and its conventions: docs/model.md).

* :mod:`.linear`: exact frequency responses of the linear cases (passive, or lambda_max = lambda_min).
* :mod:`.averaging`: the switching SA-FOIB under a harmonic road by first-order averaging (describing
  function, steady-state gains, slow flow).
* :mod:`.random_road`: exact stationary RMS of the linear cases on the random road (frequency-domain
  integral for any mu, Lyapunov equation for the integer orders).

This package computes from the suspension's parameters and the road's spectrum only: it imports the
shared vocabulary (:mod:`fosusp_fmu.suspension`, :mod:`fosusp_fmu.performance`) and the road definitions,
never an index module or the FMU, so the indices and the studies can check themselves against it.
"""
from .averaging import SlowFlowResult, averaging_gains, describing_function, slow_flow
from .linear import Gains, check_frequencies, check_linear, gains_from_impedance, linear_gains
from .random_road import lyapunov_rms, random_rms

__all__ = ["Gains", "SlowFlowResult", "averaging_gains", "check_frequencies", "check_linear", "describing_function",
           "gains_from_impedance", "linear_gains", "lyapunov_rms", "random_rms", "slow_flow"]
