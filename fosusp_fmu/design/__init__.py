"""Design optimisation of the damping, the two inertance ratios and the fractional order.

* :mod:`.problem`: what a design is, its bounds and constraints, and what its FMU runs mean (objectives);
* :mod:`.evaluation`: engines that run a generation's designs (a local process pool or a Dask cluster),
  with :mod:`.scheduler_address` checking a scheduler's address before anything connects;
* :mod:`.optimisation`: the genetic algorithm (pymoo), its checkpoints and its result;
* :mod:`.report`: the result as JSON, CSV and figures, and the RMS table of the compared suspensions.

Imports :mod:`fosusp_fmu.studies` (batches of runs), :mod:`fosusp_fmu.indices` and the shared vocabulary.
"""
