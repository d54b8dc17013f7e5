"""``optimise --scheduler``: the address is parsed before anything waits, and one deadline covers the
connection and the scheduler's first answer, so what is not a Dask scheduler is refused naming the
address (exit status 2, one line) instead of hanging or failing in Dask's protocol code.

The servers that are not schedulers run in this test process: one accepts connections and never answers
(as ``python3 -m http.server`` does to Dask's handshake), one answers with an HTTP error.
"""
from __future__ import annotations

import json
import socket
import subprocess
import sys
import threading

import pytest

FOSUSP = [sys.executable, "-m", "fosusp_fmu.cli"]
TIMEOUT = "2"  # s, the --scheduler-timeout of every case


class FakeServer:
    """A TCP server on a free local port: it accepts and then sends ``answer`` (None: never answers)."""

    def __init__(self, answer):
        self.socket = socket.create_server(("127.0.0.1", 0))
        self.address = f"tcp://127.0.0.1:{self.socket.getsockname()[1]}"
        self.answer, self.open = answer, []
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self):
        while True:
            try:
                connection, _ = self.socket.accept()
            except OSError:
                return
            self.open.append(connection)  # kept open: the client waits for an answer that never comes
            if self.answer is not None:
                connection.recv(65536)
                connection.sendall(self.answer)

    def close(self):
        for connection in self.open:
            connection.close()
        self.socket.close()


def refused(address, tmp_path) -> str:
    proc = subprocess.run([*FOSUSP, "optimise", "--scheduler", address, "--scheduler-timeout", TIMEOUT,
                           "--population", "2", "--generations", "1", "--duration", "1", "--transient", "0.2",
                           "--out", str(tmp_path / "sub" / "o")], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert list(tmp_path.iterdir()) == []  # refused before anything ran or was written, even --out's parent
    return proc.stderr


@pytest.mark.parametrize("answer, words", [
    (None, "accepted the connection but did not answer as a Dask scheduler within 2 s"),
    (b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n", "answered, but not as a Dask scheduler"),
], ids=["silent", "http-400"])
def test_a_server_that_is_not_a_scheduler_is_refused_naming_it(tmp_path, answer, words):
    server = FakeServer(answer)
    try:
        stderr = refused(server.address, tmp_path)
    finally:
        server.close()
    assert f"argument --scheduler: {server.address!r} {words}" in stderr


@pytest.mark.parametrize("address, words", [
    ("not-an-address", "'not-an-address' is not a Dask scheduler address: it needs host:port"),
    ("tcp://127.0.0.1:99999", "'tcp://127.0.0.1:99999' is not a Dask scheduler address: port 99999 is outside "
                              "1..65535"),
    ("http://127.0.0.1:8786", "scheme 'http' is not one of tcp, tls, ws, wss"),
])
def test_a_malformed_address_is_refused_by_parsing_before_any_wait(tmp_path, address, words):
    """The message is the parser's (a connection attempt would say 'cannot connect ... within'), with no
    advice about the timeout, which has nothing to do with it."""
    stderr = refused(address, tmp_path)
    assert words in stderr and "within" not in stderr and "--scheduler-timeout" not in stderr


def test_a_port_nobody_listens_on_is_refused_within_the_deadline(tmp_path):
    with socket.socket() as probe:  # a free port, closed again: connections to it are refused
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    stderr = refused(f"tcp://127.0.0.1:{port}", tmp_path)
    assert f"argument --scheduler: cannot connect to the Dask scheduler 'tcp://127.0.0.1:{port}' within 2 s" in stderr


def test_a_running_scheduler_is_accepted_and_its_workers_run_the_designs(tmp_path):
    """The positive case of the checks above: a real Dask scheduler answers the identity request."""
    distributed = pytest.importorskip("distributed")
    import dask

    # Dask's scratch folder (lock files it never removes) in the test's folder, not the machine's /tmp
    with dask.config.set({"temporary-directory": str(tmp_path / "dask")}), \
            distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                     dashboard_address=None) as cluster:
        proc = subprocess.run([*FOSUSP, "optimise", "--scheduler", cluster.scheduler_address, "--scheduler-timeout",
                               TIMEOUT, "--population", "2", "--generations", "1", "--duration", "1", "--transient",
                               "0.2", "--json", "--out", str(tmp_path / "o")], capture_output=True, text=True,
                              timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["generations"] == 1
