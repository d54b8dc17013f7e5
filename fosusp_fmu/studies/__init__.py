"""Studies made of many FMU runs.

* :mod:`.batch`: independent runs (:class:`~.batch.Task`) in parallel worker processes, with progress;
* :mod:`.sweeps`: harmonic frequency sweeps through the FMU and their comparison with the averaging solution;
* :mod:`.controlled_rms`: random-road RMS from one short record with linear controls on the same record.

Imports :mod:`fosusp_fmu.fmi` (the runs), :mod:`fosusp_fmu.indices` and :mod:`fosusp_fmu.analytical`.
"""
