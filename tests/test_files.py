"""The shared helpers of :mod:`fosusp_fmu.files`: numbers in plain notation, bounded reads, atomic writes."""
from __future__ import annotations

import os
import stat

import pytest

from fosusp_fmu.files.plain_numbers import decimal_integer, decimal_number
from fosusp_fmu.files.reading import InputFileError, json_depth, load_json, read_bytes
from fosusp_fmu.files.writing import write_atomic


@pytest.mark.parametrize("text, value", [("20", 20.0), ("-0.5", -0.5), ("+.5e-3", 5e-4), ("5.", 5.0), ("0", 0.0),
                                         ("-0", 0.0), ("0e-400", 0.0), ("2.2250738585072014e-308", 2.2250738585072014e-308),
                                         ("1.7976931348623157e308", 1.7976931348623157e308)])
def test_plain_decimal_numbers_are_read_exactly_as_float_reads_them(text, value):
    assert decimal_number(text) == value == float(text)


@pytest.mark.parametrize("text, words", [
    ("1_0", "is not a number"), ("\u0661\u0660", "is not a number"), (" 1", "is not a number"), ("nan", "is not a number"),
    ("inf", "is not a number"), ("0x10", "is not a number"), ("", "is not a number"), ("1e", "is not a number"),
    ("1e400", "is out of range"), ("1e-400", "is out of range"), ("5e-324", "is out of range"),
    ("1e-320", "is out of range"), ("-1.8e308", "is out of range"),
])
def test_anything_else_is_refused_naming_it(text, words):
    with pytest.raises(ValueError, match=words) as error:
        decimal_number(text)
    assert repr(text) in str(error.value)


def test_integers_are_plain_digits_of_at_most_30():
    assert decimal_integer("-12") == -12 and decimal_integer("9" * 30) == int("9" * 30)
    for text in ("1_0", "\u0661", "1.0", "9" * 31, " 1", ""):
        with pytest.raises(ValueError, match="is not an integer in plain ASCII decimal notation"):
            decimal_integer(text)


@pytest.mark.parametrize("text, depth", [("1", 0), ("{}", 1), ('{"a": [[1], {"b": "]]]"}]}', 3), ('"[[["', 0),
                                         ('["a\\"["]', 1), ('["unterminated', 1), ("[" * 1000 + "]" * 1000, 1000)])
def test_json_depth_counts_brackets_outside_strings(text, depth):
    assert json_depth(text) == depth


def test_json_nested_deeper_than_the_limit_is_refused_before_parsing():
    assert load_json("[[1]]", "x.json", max_depth=2) == [[1]]
    with pytest.raises(InputFileError, match="x.json nests arrays or objects 3 levels deep; at most 2 are allowed"):
        load_json("[[[1]]]", "x.json", max_depth=2)


def test_a_file_over_its_limit_is_refused_naming_the_limit(tmp_path):
    path = tmp_path / "big"
    path.write_bytes(b"x" * 1025)
    assert read_bytes(path, 1025, "a test file") == b"x" * 1025
    with pytest.raises(InputFileError, match=f"{path} is larger than 1 KiB, the limit for a test file"):
        read_bytes(path, 1024, "a test file")


def test_atomic_write_keeps_the_mode_of_the_file_it_replaces_and_leaves_no_temporary_file(tmp_path):
    path = tmp_path / "f.txt"
    write_atomic(path, "one")
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
    path.chmod(0o600)
    write_atomic(path, b"two")
    assert path.read_text() == "two" and stat.S_IMODE(path.stat().st_mode) == 0o600
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]


def test_atomic_write_never_replaces_a_device_or_a_folder(tmp_path):
    for target in ("/dev/null", tmp_path):
        with pytest.raises(OSError, match="it exists and is not a regular file") as error:
            write_atomic(target, "x")
        assert error.value.filename == str(target)
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode) and list(tmp_path.iterdir()) == []
