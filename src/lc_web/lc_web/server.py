"""The page's web server: static files and one WebSocket per page, on 127.0.0.1 only (aiohttp).

It runs its own asyncio loop in a thread, so the ROS node (or the bag viewer) goes on as before: frames are
handed over with ``broadcast`` (thread-safe: serialised once, sent to every page, a slow page drops frames
instead of queueing them), and each message a page sends goes to ``on_message(text, wall_s)`` on the server's
thread.  The page (``static/``) is plain HTML and JavaScript, nothing built, nothing fetched from elsewhere.
"""
from __future__ import annotations

import asyncio
import json
import threading
import time
from pathlib import Path
from typing import Callable

from aiohttp import WSMsgType, web

STATIC = Path(__file__).resolve().parent / "static"
HOST = "127.0.0.1"
SEND_QUEUE_MAX = 4      # frames waiting for a slow page before the oldest is dropped


class PageServer:
    def __init__(self, port: int, hello: dict, on_message: Callable[[str, float], None] = lambda t, w: None,
                 on_clients: Callable[[int], None] = lambda n: None, frames: list | None = None):
        """``hello``: sent to each page as it connects (its mode, the road, ...); ``frames``: a recording's
        frames, served as /frames.json (the viewer)."""
        self.port, self.hello = port, hello
        self.on_message, self.on_clients = on_message, on_clients
        self.frames_json = json.dumps(frames, separators=(",", ":")) if frames is not None else None
        self.loop: asyncio.AbstractEventLoop | None = None
        self.queues: set[asyncio.Queue] = set()
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self._runner: web.AppRunner | None = None
        self._thread: threading.Thread | None = None
        self._stopped: asyncio.Event | None = None

    # -- the thread ---------------------------------------------------------------------
    def start(self, timeout_s: float = 10.0) -> str:
        """Bind and serve; the page's URL.  OSError when the port cannot be bound."""
        self._thread = threading.Thread(target=self._run, name="lc_web-server", daemon=True)
        self._thread.start()
        if not self._ready.wait(timeout_s):
            raise OSError(f"the web server did not start within {timeout_s:g} s")
        if self._error is not None:
            raise self._error
        return f"http://{HOST}:{self.port}/"

    def _run(self) -> None:
        self.loop = asyncio.new_event_loop()
        asyncio.set_event_loop(self.loop)
        try:
            self.loop.run_until_complete(self._serve())
        except BaseException as exc:  # noqa: BLE001 - handed to start()
            self._error = exc
            self._ready.set()
        finally:
            self.loop.close()

    async def _serve(self) -> None:
        app = web.Application()
        app.router.add_get("/", self._index)
        app.router.add_get("/ws", self._ws)
        app.router.add_get("/frames.json", self._frames)
        app.router.add_static("/static/", STATIC, show_index=False)
        self._runner = web.AppRunner(app, access_log=None)
        await self._runner.setup()
        site = web.TCPSite(self._runner, HOST, self.port)
        await site.start()
        self.port = self._runner.addresses[0][1]       # the one the system gave for port 0
        self._stopped = asyncio.Event()
        self._ready.set()
        await self._stopped.wait()
        for q in list(self.queues):
            q.put_nowait(None)
        await self._runner.cleanup()

    def stop(self) -> None:
        if self.loop is not None and self._stopped is not None and not self.loop.is_closed():
            self.loop.call_soon_threadsafe(self._stopped.set)
        if self._thread is not None:
            self._thread.join(5.0)

    # -- handlers -----------------------------------------------------------------------
    async def _index(self, request: web.Request) -> web.FileResponse:
        return web.FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-store"})

    async def _frames(self, request: web.Request) -> web.Response:
        if self.frames_json is None:
            raise web.HTTPNotFound(text="no recording here (bringup/view.py serves one)")
        return web.Response(text=self.frames_json, content_type="application/json")

    async def _ws(self, request: web.Request) -> web.WebSocketResponse:
        ws = web.WebSocketResponse(heartbeat=None, max_msg_size=1 << 16)
        await ws.prepare(request)
        queue: asyncio.Queue = asyncio.Queue(SEND_QUEUE_MAX)
        self.queues.add(queue)
        self.on_clients(len(self.queues))
        sender = asyncio.ensure_future(self._send(ws, queue))
        try:
            await ws.send_str(json.dumps({"type": "hello", **self.hello}))
            async for msg in ws:
                if msg.type == WSMsgType.TEXT:
                    self.on_message(msg.data, time.perf_counter())
                elif msg.type == WSMsgType.BINARY:
                    self.on_message("<binary>", time.perf_counter())
        finally:
            self.queues.discard(queue)
            sender.cancel()
            self.on_clients(len(self.queues))
        return ws

    async def _send(self, ws: web.WebSocketResponse, queue: asyncio.Queue) -> None:
        while True:
            text = await queue.get()
            if text is None:
                await ws.close()
                return
            try:
                await ws.send_str(text)
            except (ConnectionError, RuntimeError):
                return

    # -- from any thread ----------------------------------------------------------------
    def broadcast(self, message: dict) -> None:
        if self.loop is None or self.loop.is_closed() or not self.queues:
            return
        text = json.dumps(message, separators=(",", ":"))
        try:
            self.loop.call_soon_threadsafe(self._enqueue, text)
        except RuntimeError:        # the loop closed meanwhile
            pass

    def _enqueue(self, text: str) -> None:
        for q in self.queues:
            if q.full():
                q.get_nowait()      # a slow page gets the newest frame, not a backlog
            q.put_nowait(text)

    @property
    def clients(self) -> int:
        return len(self.queues)
