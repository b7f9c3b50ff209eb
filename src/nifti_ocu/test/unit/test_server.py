import asyncio
import json

import aiohttp
import pytest
from aiohttp.test_utils import TestClient, TestServer

from nifti_ocu import Hub, OcuServer, pack

TOKEN = "s3cret-token"


class RecordingHandler:
    """Stands in for the ROS side: records the commands, fails on request."""

    def __init__(self):
        self.commands = []

    async def handle(self, command, reply):
        self.commands.append(command)
        if command.type == "direct" and command.direction == "back":
            raise RuntimeError("planner/direct is down")
        if command.type == "recognize":
            reply({"type": "recognized", "id": command.id, "text": "stop", "confidence": 0.9, "accepted": True,
                   "message": ""})
        return True, ""


@pytest.fixture
def web_dir(tmp_path):
    (tmp_path / "index.html").write_text("<html>OCU</html>")
    (tmp_path / "js").mkdir()
    (tmp_path / "js" / "main.js").write_text("export const x = 1;")
    (tmp_path.parent / "secret.txt").write_text("not for the page")
    return tmp_path


def with_client(web_dir, body, rate=20.0):
    async def main():
        hub, handler = Hub(), RecordingHandler()
        hub.publish("pose", {"type": "pose", "x": 1.0})
        server = OcuServer(hub, handler, TOKEN, str(web_dir), {"click_grace_s": 2.0}, rate=rate, burst=rate,
                           log=lambda text: None)
        async with TestClient(TestServer(server.app())) as client:
            await body(client, handler, server)
    asyncio.new_event_loop().run_until_complete(main())


async def receive_until(ws, kind, limit=20):
    for _ in range(limit):
        msg = await asyncio.wait_for(ws.receive(), 5.0)
        if msg.type == aiohttp.WSMsgType.TEXT and json.loads(msg.data)["type"] == kind:
            return json.loads(msg.data)
    raise AssertionError("no %s message" % kind)


def test_http_needs_the_token(web_dir):
    async def body(client, handler, server):
        for path in ("/", "/?token=wrong", "/static/js/main.js", "/ws"):
            response = await client.get(path)
            assert response.status == 403, path
        response = await client.get("/?token=" + TOKEN)
        assert response.status == 200 and "OCU" in await response.text()
        assert response.cookies["ocu_token"].value == TOKEN and response.cookies["ocu_token"]["httponly"]
        response = await client.get("/static/js/main.js")           # the cookie now carries the token
        assert response.status == 200
        response = await client.get("/static/js/main.js", headers={"X-OCU-Token": TOKEN})
        assert response.status == 200
        response = await client.get("/static/../secret.txt?token=" + TOKEN)
        assert response.status in (403, 404)
        response = await client.get("/static/%2e%2e/secret.txt?token=" + TOKEN)
        assert response.status in (403, 404)
    with_client(web_dir, body)


def test_websocket_refuses_a_missing_token(web_dir):
    async def body(client, handler, server):
        with pytest.raises(aiohttp.WSServerHandshakeError) as info:
            await client.ws_connect("/ws?token=nope")
        assert info.value.status == 403
    with_client(web_dir, body)


def test_websocket_sends_state_and_takes_commands(web_dir):
    async def body(client, handler, server):
        ws = await client.ws_connect("/ws?token=" + TOKEN)
        hello = await receive_until(ws, "hello")
        assert hello["click_grace_s"] == 2.0
        assert (await receive_until(ws, "pose"))["x"] == 1.0
        await ws.send_str(json.dumps({"type": "say", "id": 1, "text": "go behind the car", "object_id": "car_1"}))
        ack = await receive_until(ws, "ack")
        assert ack == {"type": "ack", "id": 1, "ok": True, "reason": ""}
        assert handler.commands[-1].text == "go behind the car" and handler.commands[-1].object_id == "car_1"
        await ws.send_bytes(pack({"type": "recognize", "id": 2}, b"RIFF fake wav"))
        assert (await receive_until(ws, "recognized"))["text"] == "stop"
        server.hub.publish("pose", {"type": "pose", "x": 2.0})
        assert (await receive_until(ws, "pose"))["x"] == 2.0
        await ws.close()
    with_client(web_dir, body)


def test_bad_messages_get_reasons_and_the_connection_stays(web_dir):
    async def body(client, handler, server):
        ws = await client.ws_connect("/ws?token=" + TOKEN)
        await ws.send_str("{not json")
        assert "not JSON" in (await receive_until(ws, "error"))["reason"]
        await ws.send_str(json.dumps({"type": "button", "id": 5, "name": "self_destruct"}))
        ack = await receive_until(ws, "ack")
        assert ack["id"] == 5 and not ack["ok"] and "name must be one of" in ack["reason"]
        await ws.send_str(json.dumps({"type": "say", "text": "x" * 20000}))
        assert "too large" in (await receive_until(ws, "error"))["reason"]
        await ws.send_bytes(b"\x00\x01")
        assert "shorter" in (await receive_until(ws, "error"))["reason"]
        await ws.send_str(json.dumps({"type": "direct", "id": 6, "direction": "back"}))
        ack = await receive_until(ws, "ack")
        assert not ack["ok"] and "planner/direct is down" in ack["reason"]
        await ws.send_str(json.dumps({"type": "button", "id": 7, "name": "stop"}))
        assert (await receive_until(ws, "ack"))["ok"]
        assert [c.type for c in handler.commands] == ["direct", "button"]
        assert server.rejected == 4
    with_client(web_dir, body)


def test_oversized_frames_close_only_that_connection(web_dir):
    async def body(client, handler, server):
        ws = await client.ws_connect("/ws?token=" + TOKEN)
        await ws.send_bytes(b"\x00" * (3 * 1024 * 1024))
        msg = None
        for _ in range(20):
            msg = await asyncio.wait_for(ws.receive(), 5.0)
            if msg.type in (aiohttp.WSMsgType.CLOSE, aiohttp.WSMsgType.CLOSED, aiohttp.WSMsgType.CLOSING):
                break
        assert msg.type in (aiohttp.WSMsgType.CLOSE, aiohttp.WSMsgType.CLOSED, aiohttp.WSMsgType.CLOSING)
        again = await client.ws_connect("/ws?token=" + TOKEN)
        await again.send_str(json.dumps({"type": "button", "id": 1, "name": "explore"}))
        assert (await receive_until(again, "ack"))["ok"]
    with_client(web_dir, body)


def test_message_flood_is_rate_limited(web_dir):
    async def body(client, handler, server):
        ws = await client.ws_connect("/ws?token=" + TOKEN)
        for i in range(30):
            await ws.send_str(json.dumps({"type": "button", "id": i, "name": "resume"}))
        errors = 0
        acks = 0
        while acks + errors < 30:
            msg = json.loads((await asyncio.wait_for(ws.receive(), 5.0)).data)
            errors += msg["type"] == "error" and "too many" in msg["reason"]
            acks += msg["type"] == "ack"
        assert 8 <= acks <= 14 and errors == 30 - acks and len(handler.commands) == acks
    with_client(web_dir, body, rate=10.0)
