"""Building the FMUs and the co-simulation systems from ``fmu_src/``.

* :mod:`.pythonfmu_fmu`: ``SAFOIBSuspension.fmu`` (pythonfmu) and its core library;
* :mod:`.native_fmu`: ``SAFOIBSuspensionNative.fmu`` (the same core behind a C FMI layer);
* :mod:`.fmi3_fmu`: ``SAFOIBSuspensionFMI3.fmu`` (the same core behind a C FMI 3.0 layer);
* :mod:`.road_fmu`: ``ISO8608Road.fmu``, the road as an FMU of its own;
* :mod:`.systems`: the road and the suspension connected, as an OSP system structure and an SSP file;
* :mod:`.zig_cc`: every binary compiled with pip's zig, no system compiler needed;
* :mod:`.build_packages`: each build's Python code in a package of its own, so builds never mix in a process.

Imports only :mod:`fosusp_fmu.roads` (whose code the road FMU packs) and the standard tools.
"""
