"""``geomgen serve``'s web app (Starlette): the design page and its JSON API.

Every ``/api/`` request carries ``Authorization: Bearer TOKEN`` (else 401); the page itself is
``/?token=TOKEN``.  Bodies are at most ``MAX_BODY`` bytes (413), the Host must be the one served
(421, against DNS rebinding), and nothing is read or written outside the served file's folder:
save takes a plain file name and writes it there.

    GET  /api/form        the form: every key with its value, unit, range and comment
    POST /api/evaluate    {"params"} -> {"metrics", "derived", "paths", "outlines", "warnings", ...}
    POST /api/model       {"params"} -> the assembly's animated GLB (model/gltf-binary)
    POST /api/check       {"params"} -> 202 {"job"}: the certified check in a worker process
    GET  /api/jobs/ID     {"state", "progress", "report"}; DELETE cancels it
    POST /api/save        {"name", "params", "overwrite"?} -> {"path", "changed"}

A bad value is 422 with ``{"errors": [{"key", "message"}]}``, the command line's own message.
"""

from __future__ import annotations

import asyncio
import hmac
import json
import math
import re
from collections import OrderedDict
from contextlib import asynccontextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, AsyncIterator

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Route

from geomgen.serve.evaluator import Evaluator, GaveUp, evaluate_task, model_task
from geomgen.serve.jobs import Jobs
from geomgen.serve.served import Served, SaveError

MAX_BODY = 1_000_000
"""Largest request body, bytes."""
DRAIN = 8 * MAX_BODY
"""A body declared over ``MAX_BODY`` but at most this is read and dropped before the 413, so
that a client still sending hears the answer; a larger one is cut off."""
ANSWERS = 128
"""Evaluations kept, the most recent: an edit undone, or a kept combination shown again, is
answered at once (an evaluation depends on its parameters alone)."""
STATIC = Path(__file__).resolve().parent / "static"
VIEWER = Path(__file__).resolve().parent.parent / "export" / "viewer"
FILES = {"app.js": (STATIC / "app.js", "text/javascript"), "app.css": (STATIC / "app.css", "text/css"),
         "viewer.min.js": (VIEWER / "viewer.min.js", "text/javascript"),
         "LICENSE-three.txt": (VIEWER / "LICENSE-three.txt", "text/plain")}
"""The only files served, all from the package (no request names a path)."""
_CLIENT = re.compile(r"^[A-Za-z0-9_-]{1,64}$")
CSP = ("default-src 'self'; script-src 'self'; connect-src 'self'; img-src 'self' data: blob:; "
       "style-src 'self' 'unsafe-inline'; object-src 'none'; base-uri 'none'; form-action 'none'; "
       "frame-ancestors 'none'")
"""The page may load and talk to this server alone: the browser itself refuses anything else."""


class BadRequest(Exception):
    """A request refused before its parameters are read: (status, message)."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status, self.message = status, message


@dataclass
class Settings:
    """What one server serves, and its limits."""

    served: Served
    token: str
    hosts: set[str]
    evaluate_workers: int = 2
    check_limit: int = 2
    evaluate_limit_s: float = 10.0
    state: dict[str, Any] = field(default_factory=dict)


def _errors(status: int, message: str, key: str = "") -> JSONResponse:
    return JSONResponse({"errors": [{"key": key, "message": message}]}, status_code=status)


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise BadRequest(400, f"the number {text[:40]} is out of range")
    return value


def _constant(text: str) -> float:
    raise BadRequest(400, f"{text} is not a number JSON allows")


async def _body(request: Request) -> dict[str, Any]:
    """The request's JSON object, at most ``MAX_BODY`` bytes.

    Raises:
        BadRequest: too large (413), not JSON or not an object (400).
    """
    length = request.headers.get("content-length")
    if length is not None and (not length.isdigit() or int(length) > MAX_BODY):
        if length.isdigit() and int(length) <= DRAIN:
            async for _ in request.stream():      # read and dropped, so the client hears the 413
                pass
        raise BadRequest(413, f"the request body is over {MAX_BODY} bytes")
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > MAX_BODY:
            raise BadRequest(413, f"the request body is over {MAX_BODY} bytes")
        chunks.append(chunk)
    try:
        data = json.loads(b"".join(chunks).decode("utf-8"), parse_float=_finite, parse_constant=_constant)
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise BadRequest(400, f"the body is not JSON: {str(exc)[:200]}") from None
    if not isinstance(data, dict):
        raise BadRequest(400, "the body must be a JSON object")
    return data


def _params(body: dict[str, Any], served: Served) -> dict[str, Any]:
    """The body's ``params``, checked; raises ``BadRequest`` (422) naming each refused key."""
    params = body.get("params")
    if not isinstance(params, dict):
        raise BadRequest(422, "the body needs \"params\": the parameter file's tables as a JSON object")
    mechanism = served.params.mechanism
    if params.get("mechanism") != mechanism:
        raise _Invalid([{"key": "mechanism", "message": f"{served.path.name}: key 'mechanism': this server serves "
                                                         f"a {mechanism} (allowed: \"{mechanism}\")"}])
    problems = served.problems(params)
    if problems:
        raise _Invalid([{"key": p.key or "", "message": str(p)} for p in problems])
    return params


class _Invalid(Exception):
    def __init__(self, errors: list[dict[str, str]]) -> None:
        super().__init__(errors[0]["message"] if errors else "invalid")
        self.errors = errors


def _client(request: Request) -> str:
    named = request.headers.get("x-geomgen-client", "")
    return named if _CLIENT.match(named) else (request.client.host if request.client else "?")


class Handlers:
    """The app's request handlers over one ``Settings``: the page, the static files and the API."""

    def __init__(self, settings: Settings) -> None:
        self.settings, self.served = settings, settings.served

    def _refused(self, request: Request, *, token_in_query: bool = False) -> Response | None:
        """The answer to a request from another Host (421) or without the token (401), or None."""
        hosts = self.settings.hosts
        if hosts and request.headers.get("host", "") not in hosts:
            return _errors(421, "this server answers only to the address it printed")
        if token_in_query:
            given, wanted = request.query_params.get("token", ""), self.settings.token
        else:
            given, wanted = request.headers.get("authorization", ""), f"Bearer {self.settings.token}"
        if not hmac.compare_digest(given.encode(), wanted.encode()):
            if token_in_query:
                return Response("geomgen serve: open the address it printed, with its ?token=", status_code=401,
                                media_type="text/plain")
            return _errors(401, "missing or wrong token: send Authorization: Bearer TOKEN")
        return None

    def guard(self, handler: Any) -> Any:
        """``handler`` behind the Host and token checks, its refusals as JSON errors."""
        async def wrapped(request: Request) -> Response:
            refused = self._refused(request)
            if refused is not None:
                return refused
            try:
                return await handler(request)
            except BadRequest as exc:
                return _errors(exc.status, exc.message)
            except _Invalid as exc:
                return JSONResponse({"errors": exc.errors}, status_code=422)
            except GaveUp as exc:
                return _errors(504, str(exc))
            except SaveError as exc:
                return _errors(exc.status, str(exc), exc.key)
        return wrapped

    async def index(self, request: Request) -> Response:
        refused = self._refused(request, token_in_query=True)
        if refused is not None:
            return refused
        return FileResponse(STATIC / "index.html", media_type="text/html",
                            headers={"Cache-Control": "no-store", "Referrer-Policy": "no-referrer",
                                     "Content-Security-Policy": CSP, "X-Frame-Options": "DENY"})

    async def static(self, request: Request) -> Response:
        found = FILES.get(request.path_params["name"])
        if found is None:
            return Response("not found", status_code=404, media_type="text/plain")
        return FileResponse(found[0], media_type=found[1])

    async def form(self, request: Request) -> Response:
        return JSONResponse(self.served.form())

    async def evaluate(self, request: Request) -> Response:
        params = _params(await _body(request), self.served)
        key = json.dumps(params, sort_keys=True, separators=(",", ":"))
        cache = self.settings.state["answers"]
        if key not in cache:
            cache[key] = await self.settings.state["evaluator"].run(evaluate_task, params, self.served.path.name)
            while len(cache) > ANSWERS:
                cache.popitem(last=False)
        cache.move_to_end(key)
        status, value = cache[key]
        if status == "ok":
            return Response(value, media_type="application/json")
        return JSONResponse({"errors": value}, status_code=422)

    async def model(self, request: Request) -> Response:
        params = _params(await _body(request), self.served)
        status, value = await self.settings.state["evaluator"].run(model_task, params, self.served.path.name)
        if status == "ok":
            return Response(value, media_type="model/gltf-binary")
        return JSONResponse({"errors": value}, status_code=422)

    async def check(self, request: Request) -> Response:
        params = _params(await _body(request), self.served)
        text = self.served.text_with(params)
        job = self.settings.state["jobs"].start(_client(request), text, self.served.path.name)
        if job is None:
            return _errors(429, f"{self.settings.check_limit} checks are running already; try again when one ends")
        return JSONResponse({"job": job.id}, status_code=202)

    async def job(self, request: Request) -> Response:
        found = self.settings.state["jobs"].get(request.path_params["job"])
        if found is None:
            return _errors(404, "no such job")
        if request.method == "DELETE":
            found.cancel()
        return JSONResponse(found.view())

    async def save(self, request: Request) -> Response:
        body = await _body(request)
        params = _params(body, self.served)
        return JSONResponse(self.served.save(body.get("name"), params, overwrite=body.get("overwrite") is True))

    @asynccontextmanager
    async def lifespan(self, app: Starlette) -> AsyncIterator[None]:
        """Start the evaluation workers (warmed) and the jobs; stop both when the server stops."""
        settings = self.settings
        evaluator = Evaluator(settings.evaluate_workers, settings.evaluate_limit_s, warm_with=str(self.served.path))
        settings.state.update(evaluator=evaluator, jobs=Jobs(settings.check_limit), answers=OrderedDict())
        await asyncio.get_running_loop().run_in_executor(None, evaluator.warm)
        try:
            yield
        finally:
            settings.state["jobs"].stop_all()
            evaluator.close()


def create_app(settings: Settings) -> Starlette:
    """The app serving ``settings.served``; its worker processes start and stop with it."""
    h = Handlers(settings)
    routes = [Route("/", h.index), Route("/static/{name}", h.static),
              Route("/api/form", h.guard(h.form)), Route("/api/evaluate", h.guard(h.evaluate), methods=["POST"]),
              Route("/api/model", h.guard(h.model), methods=["POST"]),
              Route("/api/check", h.guard(h.check), methods=["POST"]),
              Route("/api/jobs/{job}", h.guard(h.job), methods=["GET", "DELETE"]),
              Route("/api/save", h.guard(h.save), methods=["POST"])]
    return Starlette(routes=routes, lifespan=h.lifespan)
