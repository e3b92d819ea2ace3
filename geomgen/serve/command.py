"""``geomgen serve PARAMS.toml``: the design page on a local web server (uvicorn).

Its first line on stdout is ``serving http://HOST:PORT/?token=TOKEN``.  It stops cleanly on
SIGINT or SIGTERM.  Exit status: 0 stopped, 2 the file is refused, 4 the address cannot be
bound (the port is in use, or the host is not this machine's).
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import ipaddress
import os
import secrets
import signal
import socket
import sys
import threading
import webbrowser
from pathlib import Path
from typing import Any, Iterator

EXIT_OK, EXIT_INVALID, EXIT_ENVIRONMENT = 0, 2, 4
_TOKEN_CHARS = set("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_.~")


def _token(text: str) -> str:
    if not 8 <= len(text) <= 200 or not set(text) <= _TOKEN_CHARS:
        raise argparse.ArgumentTypeError("a token is 8 to 200 of A-Z a-z 0-9 - _ . ~")
    return text


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a port number: {text!r}") from None
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"{value} is out of range; allowed: 0 <= port <= 65535 (0: any free port)")
    return value


def add_parser(sub: Any) -> None:
    """Add ``serve`` to the command line's subcommands."""
    s = sub.add_parser("serve", help="the interactive design page in a browser",
                       description="Serve a parameter file's design page: edit the parameters and see the paths "
                                   "and metrics follow, run the certified check, keep and compare combinations, "
                                   "save them beside the file. Exit status: 0 stopped, 2 invalid file, 4 the "
                                   "address cannot be bound (port in use).")
    s.add_argument("params", type=Path, metavar="PARAMS.toml", help="parameter file to start from")
    s.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1, this machine only)")
    s.add_argument("--port", type=_port, default=8000, help="port (default 8000; 0 picks a free one)")
    s.add_argument("--token", type=_token, help="the access token (default: a new random one)")
    s.add_argument("--no-browser", action="store_true", help="do not open a browser")


def _bind(host: str, port: int) -> socket.socket:
    """A listening socket on ``host:port``.

    Raises:
        OSError: it cannot be bound.
    """
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    try:
        if os.name != "nt":
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
        sock.listen(128)
    except OSError:
        sock.close()
        raise
    sock.set_inheritable(False)
    return sock


def _loopback(host: str) -> bool:
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == "localhost"


def _hosts(host: str, port: int) -> set[str]:
    """The Host headers the server answers to: its address and localhost, on a loopback address;
    any, on another (the user chose to serve the network)."""
    if not _loopback(host):
        return set()
    shown = f"[{host}]" if ":" in host else host
    return {f"{shown}:{port}", f"localhost:{port}"}


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _server(config: Any, early: threading.Event) -> Any:
    """A uvicorn server that stops on SIGINT or SIGTERM and then exits 0 (uvicorn itself raises
    the signal again once stopped, so the process would die of it); ``early`` is set by a signal
    that came before it started, which stops it as soon as it has."""
    import uvicorn

    class Server(uvicorn.Server):
        @contextlib.contextmanager
        def capture_signals(self) -> Iterator[None]:
            if threading.current_thread() is not threading.main_thread():
                yield
                return
            old = {sig: signal.signal(sig, self.handle_exit) for sig in STOP_SIGNALS}
            if early.is_set():
                self.should_exit = True
            try:
                yield
            finally:
                for sig, handler in old.items():
                    signal.signal(sig, handler)

    return Server(config)


def main(args: argparse.Namespace) -> int:
    """Run the server until SIGINT or SIGTERM; returns the exit status."""
    early = threading.Event()                     # a stop asked for before uvicorn listens for it
    for sig in STOP_SIGNALS:
        signal.signal(sig, lambda *_: early.set())
    import uvicorn

    from geomgen.params import ParamError
    from geomgen.serve.app import Settings, create_app
    from geomgen.serve.served import Served
    try:
        served = Served(args.params)
    except ParamError as exc:
        print(f"geomgen: error: {exc}", file=sys.stderr)
        return EXIT_INVALID
    try:
        sock = _bind(args.host, args.port)
    except OSError as exc:
        why = "is in use; choose another with --port" if exc.errno == errno.EADDRINUSE else \
            f"cannot be bound: {exc.strerror or exc}"
        print(f"geomgen: error: {args.host}:{args.port} {why}", file=sys.stderr)
        return EXIT_ENVIRONMENT
    port = sock.getsockname()[1]
    token = args.token or secrets.token_urlsafe(24)
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    settings = Settings(served, token, _hosts(args.host, port), evaluate_workers=max(1, min(2, cores)),
                        check_limit=max(1, min(2, cores)))
    app = create_app(settings)
    shown = f"[{args.host}]" if ":" in args.host else args.host
    url = f"http://{shown}:{port}/?token={token}"
    print(f"serving {url}", flush=True)
    if not _loopback(args.host):
        print(f"geomgen: warning: serving on {args.host}: anyone who can reach it with the token can use it",
              file=sys.stderr)
    print(f"geomgen: serving {served.path.name}; stop with Ctrl-C", file=sys.stderr)
    config = uvicorn.Config(app, log_level="warning", access_log=False, lifespan="on", timeout_graceful_shutdown=2)
    server = _server(config, early)
    if not args.no_browser and not early.is_set():
        threading.Timer(0.5, webbrowser.open, args=(url,)).start()
    if not early.is_set():
        server.run(sockets=[sock])
    sock.close()
    return EXIT_OK
