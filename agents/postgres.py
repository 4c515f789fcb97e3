"""A throwaway PostgreSQL server on loopback, for searches shared by many workers.

    with ThrowawayPostgres() as server:
        url = server.url          # postgresql+psycopg://postgres@127.0.0.1:PORT/postgres

It runs the server binaries of the machine's Debian package (``/usr/lib/postgresql/*/bin``):
``initdb`` in a temporary directory (as the ``postgres`` user when we are root, since ``initdb``
refuses root), ``pg_ctl start`` listening on 127.0.0.1 and a free port only, trust
authentication (loopback only), and on exit ``pg_ctl stop`` and the directory removed. Point
``--storage`` at a real server for workers on many machines.
"""

from __future__ import annotations

import glob
import os
import pwd
import shutil
import socket
import subprocess
import tempfile
from pathlib import Path
from types import TracebackType

from quadgait_env.errors import QuadGaitError

__all__ = ["ThrowawayPostgres", "find_server_binaries"]

_PATTERN = "/usr/lib/postgresql/*/bin"


def find_server_binaries(pattern: str = _PATTERN) -> Path:
    """The newest PostgreSQL ``bin`` folder holding ``initdb`` and ``pg_ctl``.

    Raises:
        QuadGaitError: none is installed (names what to install).
    """
    found = [Path(p) for p in glob.glob(pattern) if (Path(p) / "initdb").exists()]
    found = [p for p in found if (p / "pg_ctl").exists()]
    if not found:
        raise QuadGaitError(
            f"no PostgreSQL server binaries under {pattern} (initdb, pg_ctl); install the "
            "Debian package postgresql, or pass --storage with the URL of a running server"
        )
    return max(found, key=lambda p: int(p.parent.name) if p.parent.name.isdigit() else 0)


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class ThrowawayPostgres:
    """Starts a private PostgreSQL server on entry and removes it on exit.

    Args:
        bin_dir: the server binaries (default: `find_server_binaries`).
        user: the unprivileged user that owns the data directory when we are root.
    """

    def __init__(self, bin_dir: Path | None = None, user: str = "postgres") -> None:
        self.bin_dir = bin_dir or find_server_binaries()
        self.user = user
        self.port = 0
        self._dir: Path | None = None

    @property
    def url(self) -> str:
        """The SQLAlchemy URL of the server's ``postgres`` database (psycopg driver)."""
        return f"postgresql+psycopg://postgres@127.0.0.1:{self.port}/postgres"

    def _run(self, *args: str) -> None:
        command = [str(self.bin_dir / args[0]), *args[1:]]
        if os.geteuid() == 0:
            command = ["runuser", "-u", self.user, "--", *command]
        out = subprocess.run(command, capture_output=True, text=True, cwd="/")
        if out.returncode != 0:
            raise QuadGaitError(f"{args[0]} failed ({out.returncode}): {out.stderr.strip()}")

    def __enter__(self) -> ThrowawayPostgres:
        self._dir = Path(tempfile.mkdtemp(prefix="quadgait-pg-"))
        if os.geteuid() == 0:
            entry = pwd.getpwnam(self.user)
            os.chown(self._dir, entry.pw_uid, entry.pw_gid)
        data, log = self._dir / "data", self._dir / "server.log"
        try:
            self._run("initdb", "-D", str(data), "-U", "postgres", "-A", "trust", "--no-sync")
            self.port = _free_port()
            options = f"-h 127.0.0.1 -p {self.port} -k {self._dir} -c fsync=off"
            self._run("pg_ctl", "-D", str(data), "-l", str(log), "-o", options, "-w", "start")
        except BaseException:
            self._cleanup()
            raise
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        assert self._dir is not None
        try:
            self._run("pg_ctl", "-D", str(self._dir / "data"), "-m", "fast", "-w", "stop")
        finally:
            self._cleanup()

    def _cleanup(self) -> None:
        if self._dir is not None:
            shutil.rmtree(self._dir, ignore_errors=True)
            self._dir = None
