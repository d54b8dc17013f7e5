"""Each FMU build runs its own Python code and its own compiled core, even beside other builds in one process.

The build renames the FMU's Python code into a package named after the FMU and the digest of its
sources (``fosusp_fmu/packaging/build_packages.py``).  Checked through fmpy in this (pytest) process, which already
has the source tree's ``safoib_core`` and ``fmi_description`` on its path:

* two builds whose sources differ in one message (a copy of ``fmu_src/`` with the core's parameter
  refusal reworded) each give their own message, whichever was loaded first;
* the road FMU and the suspension FMU, both packing ``fmi_description``, each run their own copy;
* no module an FMU ships is registered under a plain name.
"""
from __future__ import annotations

import shutil
import sys
import tempfile
import zipfile
from pathlib import Path

import pytest

from fosusp_fmu.packaging.pythonfmu_fmu import SOURCE, build_fmu
from fosusp_fmu.packaging.build_packages import package_name, rewrite_imports
from fosusp_fmu.fmi.session import FmuError, FmuSession
from fosusp_fmu.packaging.road_fmu import ensure_road_fmu

ORIGINAL = "is not allowed; allowed:"
REWORDED = "is not allowed in the second build; allowed:"
REFUSAL_FORMAT = '"%s = %s is not allowed; allowed: %s"'   # the core's parameter refusal (parameters.c)


@pytest.fixture(scope="module")
def second_build(tmp_path_factory) -> Path:
    """The suspension FMU built from a copy of fmu_src/ whose parameter refusal (in the C core) is reworded."""
    source = tmp_path_factory.mktemp("second") / "fmu_src"
    shutil.copytree(SOURCE, source, ignore=shutil.ignore_patterns("__pycache__", "reference", "*.so", "*.so.sha256"))
    model = source / "safoib_core" / "parameters.c"
    text = model.read_text()
    assert text.count(REFUSAL_FORMAT) == 1
    model.write_text(text.replace(REFUSAL_FORMAT, REFUSAL_FORMAT.replace(ORIGINAL, REWORDED)))
    return build_fmu(tmp_path_factory.mktemp("second_dist"), source)


def refusal(session: FmuSession) -> str:
    with pytest.raises(FmuError) as refused:
        session.instantiate({"m1": -1.0})
    return str(refused.value)


def slave_module(session: FmuSession):
    with zipfile.ZipFile(session.fmu_path) as archive:
        return sys.modules[archive.read("resources/slavemodule.txt").decode()]


def test_two_builds_in_one_process_each_run_their_own_code(session, second_build):
    first = refusal(session)
    with FmuSession(second_build) as other:
        second = refusal(other)
        again = refusal(session)
        assert slave_module(other) is not slave_module(session)
    assert "m1 = -1.0 " + ORIGINAL in first and REWORDED not in first
    assert "m1 = -1.0 " + REWORDED in second
    assert "m1 = -1.0 " + ORIGINAL in again and REWORDED not in again


def test_the_road_and_the_suspension_fmu_load_their_own_fmi_description(session):
    """Each FMU's slave module and helpers are its own build's (an earlier session of the same build in this
    process may have imported them from its own, since removed, unpack folder: same build, same code)."""
    with FmuSession(ensure_road_fmu()) as road:
        instance = road.instantiate({})
        modules, packages = {}, set()
        for fmu in (session, road):
            slave = slave_module(fmu)
            helpers = sys.modules[slave.log_refusal.__module__]
            package = helpers.__name__.split(".")[0]
            assert slave.__name__.startswith(package + "_") and Path(slave.__file__).stem == slave.__name__
            assert helpers.__name__ == f"{package}.fmi_description"
            assert Path(helpers.__file__).parts[-3:] == ("resources", package, "fmi_description.py")
            with zipfile.ZipFile(fmu.fmu_path) as archive:
                assert f"resources/{package}/fmi_description.py" in archive.namelist()
            modules[fmu.fmu_path] = helpers
            packages |= {package, slave.__name__}
        assert len({id(m) for m in modules.values()}) == 2
        # nothing an FMU ships is importable under a plain name: only its package and its slave module
        unpacked = [name for name, m in list(sys.modules.items())
                    if "resources" in Path(getattr(m, "__file__", None) or "/").parts
                    and Path(m.__file__).is_relative_to(tempfile.gettempdir())]
        tops = {name.split(".")[0] for name in unpacked}
        assert packages <= tops and all(top.startswith(("SAFOIBSuspension_", "ISO8608Road_")) for top in tops), tops
        road.free(instance)


def test_imports_are_redirected_into_the_package_and_a_plain_import_is_refused():
    source = ("from __future__ import annotations\n"
              "import os, core.sub as sub\n"
              "from core.parameters import A; from helpers import b\n"
              "from other import c\n"
              "from .relative import d\n")
    assert rewrite_imports(source, {"core", "helpers"}, "P_1", "x.py") == (
        "from __future__ import annotations\n"
        "import os, P_1.core.sub as sub\n"
        "from P_1.core.parameters import A; from P_1.helpers import b\n"
        "from other import c\n"
        "from .relative import d\n")
    with pytest.raises(ValueError, match=r"x.py:1: 'import core' binds the module's own name"):
        rewrite_imports("import core\n", {"core"}, "P_1", "x.py")


def test_the_package_is_named_after_the_fmu_and_its_digest():
    assert package_name("SAFOIBSuspension", "a" * 64) != package_name("SAFOIBSuspension", "b" * 64)
    assert package_name("ISO8608Road", "a" * 64).startswith("ISO8608Road_")
    assert package_name("ISO8608Road", "a" * 64).isidentifier()
