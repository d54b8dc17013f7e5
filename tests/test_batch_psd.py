"""batch_psd: the PSD of each consecutive part of a record in one Welch call, as psd gives each part.

The parts' own time grids differ from the first part's in the last bits (t = k dt rounds), so psd of a
part sees a sample rate a few 1e-12 away; the tolerance below (1e-10 of the largest value) covers that
and nothing more: a wrong segmentation, window or scaling moves the values by far more than 1e-3.
"""
import numpy as np
import pytest

from fosusp_fmu.indices import psd
from fosusp_fmu.indices.spectra import batch_psd


def _record(n=40_001, dt=1e-3, seed=3):
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.standard_normal(n))   # a red spectrum: errors in the window or overlap show at once
    return np.arange(n) * dt, x - x.mean()


@pytest.mark.parametrize("batches, segment", [(1, 5.0), (4, 2.0), (7, 3.0)])
def test_rows_are_the_parts_psd(batches, segment):
    t, x = _record()
    f, p = batch_psd(t, x, batches, segment)
    n = x.size // batches
    assert p.shape == (batches, f.size)
    for k in range(batches):
        fk, pk = psd(t[k * n:(k + 1) * n], x[k * n:(k + 1) * n], 0.0, segment)
        np.testing.assert_allclose(f, fk, rtol=0, atol=1e-10 * fk.max())
        np.testing.assert_allclose(p[k], pk, rtol=0, atol=1e-10 * pk.max())


def test_parts_differ():
    """Each row is its own part's spectrum, not one part's repeated."""
    t, x = _record()
    _, p = batch_psd(t, x, 4, 2.0)
    assert not np.allclose(p[0], p[1], rtol=1e-3)


@pytest.mark.parametrize("batches", [0, -1, 2.5, 30_000])
def test_refuses_batches(batches):
    t, x = _record()
    with pytest.raises(ValueError, match=r"batch_psd: batches = .* is not allowed"):
        batch_psd(t, x, batches, 2.0)
