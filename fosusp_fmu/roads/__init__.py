"""Road inputs for the quarter car: ISO 8608 random road, harmonic road, measured profile.

* :mod:`.kinds`: the road kinds (:class:`RandomRoad`, :class:`HarmonicRoad`, :class:`MeasuredRoad`) and
  their samples on a simulation grid (:class:`RoadSamples`);
* :mod:`.iso8608_ou`: the ISO 8608 road as an exactly sampled Ornstein-Uhlenbeck process;
* :mod:`.road_profile`: reading a measured profile and sampling it at a speed.

The last two need only numpy: the road FMU packs them byte for byte.  The random road's two white-noise
conventions (``"unit"`` and ``"iso"``) and its PSD are explained in :mod:`.kinds`.
"""
from .iso8608_ou import (CONVENTIONS, CUTOFF_SPATIAL_FREQUENCY, N0, ROAD_CLASSES, STARTS, ISO8608Process,
                         check_speed, iso8608_gq)
from .kinds import HarmonicRoad, MeasuredRoad, RandomRoad, Road, RoadSamples, check_random_road
from .road_profile import profile_duration, profile_elevation, read_profile_csv

__all__ = ["CONVENTIONS", "CUTOFF_SPATIAL_FREQUENCY", "HarmonicRoad", "ISO8608Process", "MeasuredRoad", "N0",
           "ROAD_CLASSES", "RandomRoad", "Road", "RoadSamples", "STARTS", "check_random_road", "check_speed",
           "iso8608_gq", "profile_duration", "profile_elevation", "read_profile_csv"]
