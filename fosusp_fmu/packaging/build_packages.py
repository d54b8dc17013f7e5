"""Give a built pythonfmu FMU's Python code names of its own build, so that FMUs never share a module.

Python keeps one module per name per process.  pythonfmu's library puts the FMU's ``resources/`` folder
first on ``sys.path`` and imports the slave module named in ``resources/slavemodule.txt``; the modules
that imports (our model core, the model-description helpers, the copy of pythonfmu the builder packs)
are found by their plain names.  A second FMU in the same process (another build, another unpack
folder, or the road FMU beside the suspension FMU) would then silently run the first one's modules.

:func:`isolate_modules` rewrites a built FMU so that its Python code lives under one package named
after the FMU and the digest of its sources, ``<modelIdentifier>_<16 hex digits>``:

* every top-level module and package of ``resources/`` moves into that package
  (``resources/safoib_core/`` -> ``resources/SAFOIBSuspension_0123456789abcdef/safoib_core/``);
* the slave module becomes the top-level module ``<package>_<its name>`` (``slavemodule.txt`` names it);
* every absolute import of a moved module, in every packed Python file, names it inside the package
  (``from safoib_core.parameters import X`` -> ``from <package>.safoib_core.parameters import X``).

Other files (a packed profile, ``slavemodule.txt``) stay where they are.  The source tree keeps its
readable names; only the FMU's copy is renamed.
"""
from __future__ import annotations

import ast
import hashlib
import re
import zipfile
from pathlib import Path
from typing import Dict, List, Set, Tuple
from xml.etree import ElementTree

RESOURCES = "resources/"
SLAVE_MODULE_FILE = RESOURCES + "slavemodule.txt"


def package_name(model_identifier: str, digest: str) -> str:
    """The package of a build: the FMU's model identifier and 16 hex digits of its sources' ``digest``."""
    return f"{model_identifier}_{hashlib.sha256(digest.encode()).hexdigest()[:16]}"


def _python_names(names: List[str]) -> Set[str]:
    """Top-level modules and packages (by import name) among the archive entries under resources/."""
    tops = set()
    for name in names:
        parts = name[len(RESOURCES):].split("/") if name.startswith(RESOURCES) else []
        if len(parts) == 1 and parts[0].endswith(".py"):
            tops.add(parts[0][:-3])
        elif len(parts) > 1 and name.endswith(".py"):
            tops.add(parts[0])
    return tops


def rewrite_imports(source: str, moved: Set[str], package: str, where: str) -> str:
    """``source`` with every absolute import of a module in ``moved`` redirected into ``package``.

    ``import x.y as z`` and ``from x.y import z`` are rewritten in place; a plain ``import x`` (which
    binds the name ``x``) cannot be and is refused with a ValueError naming ``where`` and the line.
    """
    lines = source.splitlines(keepends=True)
    edits: List[Tuple[int, int, str, str]] = []   # (line index, column, old name, new name)
    for node in ast.walk(ast.parse(source, filename=where)):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module.split(".")[0] in moved:
            match = re.compile(r"from\s+").match(lines[node.lineno - 1], node.col_offset)
            if match is None or not lines[node.lineno - 1].startswith(node.module, match.end()):
                raise ValueError(f"{where}:{node.lineno}: cannot locate the module name of this import")
            edits.append((node.lineno - 1, match.end(), node.module, f"{package}.{node.module}"))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] not in moved:
                    continue
                if alias.asname is None:
                    raise ValueError(f"{where}:{node.lineno}: 'import {alias.name}' binds the module's own name; "
                                     f"write 'from {alias.name} import ...' or 'import {alias.name} as ...'")
                edits.append((alias.lineno - 1, alias.col_offset, alias.name, f"{package}.{alias.name}"))
    for row, column, old, new in sorted(edits, reverse=True):
        line = lines[row]
        lines[row] = line[:column] + new + line[column + len(old):]
    return "".join(lines)


def isolate_modules(fmu: Path, digest: str) -> str:
    """Rewrite the pythonfmu FMU ``fmu`` in place as the module doc says; returns its package name."""
    with zipfile.ZipFile(fmu) as archive:
        entries: Dict[str, bytes] = {info.filename: archive.read(info) for info in archive.infolist()
                                     if not info.is_dir()}
    identifier = ElementTree.fromstring(entries["modelDescription.xml"]).find("CoSimulation").get("modelIdentifier")
    package = package_name(identifier, digest)
    slave = entries[SLAVE_MODULE_FILE].decode().strip()
    moved = _python_names(list(entries)) - {slave}
    slave_module = f"{package}_{slave}"

    rewritten: Dict[str, bytes] = {}
    for name, data in entries.items():
        relative = name[len(RESOURCES):] if name.startswith(RESOURCES) else None
        if relative is not None and relative.split("/")[0].removesuffix(".py") in moved:
            name = f"{RESOURCES}{package}/{relative}"
        elif relative == f"{slave}.py":
            name = f"{RESOURCES}{slave_module}.py"
        elif name == SLAVE_MODULE_FILE:
            data = slave_module.encode()
        if name.endswith(".py"):
            data = rewrite_imports(data.decode("utf-8"), moved, package, name).encode("utf-8")
        rewritten[name] = data
    rewritten[f"{RESOURCES}{package}/__init__.py"] = (
        f'"""The Python code of one build of the FMU {identifier} (see its slave module {slave_module})."""\n'
    ).encode()
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, data in rewritten.items():
            archive.writestr(name, data)
    return package
