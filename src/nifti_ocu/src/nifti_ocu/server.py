"""The OCU's web server (aiohttp): the page, its static files and the websocket, all behind the access token.

`OcuServer(hub, handler, token, web_dir, hello)` serves:
- `GET /` the page (sets the `ocu_token` cookie), `GET /static/...` its files (nothing outside `web_dir`);
- `GET /ws` the websocket of PROTOCOL.md: the hub's state out, the page's commands in, validated by
  `protocol` and handed to `handler.handle(command, reply) -> (ok, reason)` (a coroutine; `reply(dict)`
  sends a message to that page only). The handler is where commands become ROS calls.
A request without the token gets 403; a bad message gets an `error` or a failed `ack` with the reason, and the
connection stays up.
"""
import asyncio
import hmac
import itertools
import logging
import os
import secrets
import time

from aiohttp import WSMsgType, web

from .hub import encode_text
from .protocol import MAX_AUDIO_BYTES, MAX_HEADER, Rejected, TokenBucket, parse_binary_command, parse_command

__all__ = ["OcuServer", "new_token", "TOKEN_COOKIE"]

TOKEN_COOKIE = "ocu_token"
TOKEN_HEADER = "X-OCU-Token"


def new_token():
    return secrets.token_urlsafe(18)


class OcuServer:
    def __init__(self, hub, handler, token, web_dir, hello, rate=20.0, burst=40.0, send_timeout=5.0,
                 max_text=300, log=None):
        if not token:
            raise ValueError("the OCU needs a non-empty access token")
        self.hub, self.handler, self.token = hub, handler, token
        self.web_dir = os.path.abspath(web_dir)
        self.hello = dict(hello, type="hello")
        self.rate, self.burst, self.send_timeout, self.max_text = rate, burst, send_timeout, max_text
        self.log = log or logging.getLogger("nifti_ocu").warning
        self.rejected = 0
        self._runner = None
        self._replies = itertools.count()

    # --- HTTP -------------------------------------------------------------------------------------
    def app(self):
        app = web.Application(middlewares=[self._require_token], client_max_size=64 * 1024)
        app.router.add_get("/", self._index)
        app.router.add_get("/ws", self._websocket)
        app.router.add_static("/static/", self.web_dir, follow_symlinks=False, append_version=False)
        return app

    async def start(self, host, port):
        self._runner = web.AppRunner(self.app(), access_log=None, handle_signals=False)
        await self._runner.setup()
        site = web.TCPSite(self._runner, host, port, reuse_address=True)
        await site.start()
        return site

    async def stop(self):
        if self._runner is not None:
            await self._runner.cleanup()
            self._runner = None

    def _token_ok(self, request):
        given = request.query.get("token") or request.headers.get(TOKEN_HEADER) or request.cookies.get(TOKEN_COOKIE)
        return bool(given) and hmac.compare_digest(given.encode("utf-8", "replace"), self.token.encode("utf-8"))

    @web.middleware
    async def _require_token(self, request, handler):
        if not self._token_ok(request):
            self.rejected += 1
            return web.Response(status=403, text="403: missing or wrong access token (open the URL the OCU logs)\n")
        return await handler(request)

    async def _index(self, request):
        response = web.FileResponse(os.path.join(self.web_dir, "index.html"))
        response.headers["Cache-Control"] = "no-store"
        response.set_cookie(TOKEN_COOKIE, self.token, httponly=True, samesite="Strict", path="/")
        return response

    # --- websocket --------------------------------------------------------------------------------
    async def _websocket(self, request):
        ws = web.WebSocketResponse(max_msg_size=MAX_AUDIO_BYTES + MAX_HEADER + 4, heartbeat=10.0)
        await ws.prepare(request)
        box = self.hub.connect(dict(self.hello, server_time=time.time()))
        sender = asyncio.ensure_future(self._send_loop(ws, box))
        bucket = TokenBucket(self.rate, self.burst)
        recognizing = []
        try:
            async for msg in ws:
                if msg.type not in (WSMsgType.TEXT, WSMsgType.BINARY):
                    break
                if not bucket.take(time.monotonic()):
                    self._refuse(box, Rejected("too many messages (at most %g a second)" % self.rate))
                    continue
                try:
                    if msg.type == WSMsgType.TEXT:
                        command = parse_command(msg.data, self.max_text)
                        await self._run(command, box)
                    else:
                        command = parse_binary_command(msg.data)
                        recognizing[:] = [t for t in recognizing if not t.done()]
                        if recognizing:
                            raise Rejected("still recognizing the last recording", command.id)
                        recognizing.append(asyncio.ensure_future(self._run(command, box)))
                except Rejected as rejected:
                    self._refuse(box, rejected)
        finally:
            self.hub.disconnect(box)
            sender.cancel()
            for task in recognizing:
                task.cancel()
        return ws

    async def _run(self, command, box):
        def reply(message):
            box.put(("reply", next(self._replies)), encode_text(message))
        try:
            ok, reason = await self.handler.handle(command, reply)
        except Exception as error:  # a failing ROS call must not end the connection
            ok, reason = False, "the robot could not take that: %s" % error
        reply({"type": "ack", "id": command.id, "ok": bool(ok), "reason": reason or ""})

    def _refuse(self, box, rejected):
        self.rejected += 1
        self.log("OCU: refused a message from the page: %s" % rejected)
        message = {"type": "error", "reason": str(rejected)}
        if rejected.message_id is not None:
            message = {"type": "ack", "id": rejected.message_id, "ok": False, "reason": str(rejected)}
        box.put(("reply", next(self._replies)), encode_text(message))

    async def _send_loop(self, ws, box):
        try:
            while not ws.closed:
                await box.event.wait()
                if box.overflowed:
                    self.log("OCU: a page reads too slowly; closing it (it will reconnect)")
                    await ws.close(code=1013, message=b"too slow")
                    return
                for data in box.take():
                    send = ws.send_str if isinstance(data, str) else ws.send_bytes
                    await asyncio.wait_for(send(data), self.send_timeout)
        except asyncio.TimeoutError:
            self.log("OCU: a page did not read for %.0f s; closing it" % self.send_timeout)
            await ws.close(code=1013, message=b"send timeout")
        except (ConnectionResetError, RuntimeError):
            pass
