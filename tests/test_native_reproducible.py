"""The native FMU's build is reproducible, and its macOS libraries state their minimum macOS.

Two builds of the same sources into two folders (dist/ and another) give byte-identical libraries and FMU archives (no time
stamp, no build path inside); the modelDescription's generationDateAndTime and the archive's entry dates are
the build time (SOURCE_DATE_EPOCH, else a fixed date).  The macOS libraries record macOS 11.0 as their
minimum in the Mach-O header (LC_BUILD_VERSION) and an install name without the build folder.
"""
from __future__ import annotations

import shutil
import struct
import time
import zipfile
from xml.etree import ElementTree

import pytest

from fosusp_fmu.packaging import native_fmu
from fosusp_fmu.packaging.native_fmu import NATIVE_NAME, build_native_fmu, ensure_native_fmu
from fosusp_fmu.packaging.pythonfmu_fmu import FMU_NAME, ensure_fmu
from fosusp_fmu.packaging.zig_cc import MACOS_MINIMUM

MACOS_LIBRARIES = ("binaries/darwin64/SAFOIBSuspensionNative.dylib",
                   "binaries/aarch64-darwin/SAFOIBSuspensionNative.dylib")
LC_ID_DYLIB, LC_BUILD_VERSION = 0xD, 0x32


@pytest.fixture(scope="module")
def two_builds(tmp_path_factory):
    """The native FMU of dist/ (built now if stale) and a second build of the same sources into another
    folder (beside a copy of the current pythonfmu FMU, which the native build reads its description from),
    both with SOURCE_DATE_EPOCH unset.  (A native build takes minutes here: one more, not two.)"""
    pythonfmu_fmu = ensure_fmu()
    with pytest.MonkeyPatch.context() as patch:
        patch.delenv("SOURCE_DATE_EPOCH", raising=False)
        first = ensure_native_fmu()
        folder = tmp_path_factory.mktemp("second")
        for path in (pythonfmu_fmu, pythonfmu_fmu.with_name(FMU_NAME + ".sha256")):
            shutil.copy2(path, folder / path.name)
        return first, build_native_fmu(folder)


def test_two_builds_are_byte_identical(two_builds):
    first, second = two_builds
    assert first.parent != second.parent
    with zipfile.ZipFile(first) as a, zipfile.ZipFile(second) as b:
        assert a.namelist() == b.namelist()
        different = [name for name in a.namelist() if a.read(name) != b.read(name)]
    assert different == []
    assert first.read_bytes() == second.read_bytes()


def test_the_build_records_the_fixed_date_not_the_clock(two_builds):
    with zipfile.ZipFile(two_builds[0]) as archive:
        root = ElementTree.fromstring(archive.read("modelDescription.xml"))
        dates = {info.date_time for info in archive.infolist()}
    assert root.get("generationDateAndTime") == "2025-01-01T00:00:00Z"
    assert dates == {(2025, 1, 1, 0, 0, 0)}


def test_source_date_epoch_sets_the_build_time(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    assert time.strftime("%Y-%m-%dT%H:%M:%SZ", native_fmu.build_time()) == "2023-11-14T22:13:20Z"
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "yesterday")
    with pytest.raises(RuntimeError, match="SOURCE_DATE_EPOCH = 'yesterday' is not allowed"):
        native_fmu.build_time()


def load_commands(library: bytes):
    """(cmd, bytes of the command) of every load command of a 64-bit little-endian Mach-O file."""
    magic, _, _, _, ncmds, _ = struct.unpack_from("<IiiIII", library, 0)
    assert magic == 0xFEEDFACF, hex(magic)
    offset = 32
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", library, offset)
        yield cmd, library[offset:offset + size]
        offset += size


def version(packed: int) -> str:
    """A Mach-O version (xxxx.yy.zz in nibbles) as major.minor."""
    return f"{packed >> 16}.{(packed >> 8) & 0xFF}"


@pytest.mark.parametrize("member", MACOS_LIBRARIES)
def test_macos_libraries_state_their_minimum_and_no_build_path(member):
    with zipfile.ZipFile(ensure_native_fmu()) as archive:
        library = archive.read(member)
    commands = dict(load_commands(library))
    platform, minos = struct.unpack_from("<II", commands[LC_BUILD_VERSION], 8)
    assert platform == 1                      # PLATFORM_MACOS
    assert version(minos) == MACOS_MINIMUM == "11.0"
    identity = commands[LC_ID_DYLIB]
    name_offset, = struct.unpack_from("<I", identity, 8)
    assert identity[name_offset:].split(b"\0")[0].decode() == f"@rpath/{NATIVE_NAME}.dylib"
    assert b"/tmp" not in library and b".zig-" not in library and b".native-build-" not in library

