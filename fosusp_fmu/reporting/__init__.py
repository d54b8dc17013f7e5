"""Presenting results: the folders a command writes and the figures of the indices.

* :mod:`.result_folders`: a run's files collected in a hidden folder and moved into place when complete;
* :mod:`.plots`: index figures (time series, spectra, gains) and convergence figures as PNG.

Used by the command line and the reproduction report; imports only the shared vocabulary and Ctrl-C handling.
"""
