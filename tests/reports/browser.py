"""Headless Chromium driven over the DevTools protocol, for the report tests.

Starts Debian's ``chromium`` with a fresh profile under a temporary folder (and HOME there,
so nothing is written elsewhere), opens one page, and collects what a reader's browser
would show: console errors, uncaught exceptions, network requests, JavaScript dialogs, the
result of a script, a PNG screenshot.
"""

from __future__ import annotations

import base64
import itertools
import json
import os
import re
import shutil
import signal
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--disable-default-apps", "--hide-scrollbars", "--remote-debugging-port=0")
LISTENING = re.compile(r"DevTools listening on (ws://\S+)")


def executable() -> str | None:
    """The Chromium binary on PATH, if any."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


@dataclass
class PageLog:
    """What happened while a page was open."""

    errors: list[str] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)
    dialogs: list[str] = field(default_factory=list)
    loaded: bool = False


class Browser:
    """One headless Chromium process with one page (a context manager)."""

    def __init__(self, workdir: Path, width: int = 1280, height: int = 2000):
        self.workdir, self.width, self.height = Path(workdir), width, height
        self.ids = itertools.count(1)
        self.log = PageLog()

    def __enter__(self) -> "Browser":
        import websocket

        home = self.workdir / "home"
        home.mkdir(parents=True, exist_ok=True)
        env = {**os.environ, "HOME": str(home), "XDG_CONFIG_HOME": str(home / ".config"),
               "XDG_CACHE_HOME": str(home / ".cache")}
        self.stderr = open(self.workdir / "chromium.log", "w+", encoding="utf-8")
        self.proc = subprocess.Popen(
            [executable(), *FLAGS, f"--user-data-dir={self.workdir / 'profile'}",
             "about:blank"], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            stderr=self.stderr, env=env, start_new_session=True)
        self.ws = websocket.create_connection(self._endpoint(), timeout=60,
                                              suppress_origin=True)
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target,
                                 flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.call(f"{domain}.enable", session=True)
        self.call("Emulation.setDeviceMetricsOverride", session=True, width=self.width,
                  height=self.height, deviceScaleFactor=1, mobile=False)
        return self

    def _endpoint(self, timeout: float = 60.0) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.stderr.seek(0)
            found = LISTENING.search(self.stderr.read())
            if found:
                return found.group(1)
            if self.proc.poll() is not None:
                break
            time.sleep(0.05)
        self.stderr.seek(0)
        raise RuntimeError(f"chromium did not start: {self.stderr.read()[-2000:]}")

    def __exit__(self, *exc) -> None:
        try:
            self.ws.send(json.dumps({"id": next(self.ids), "method": "Browser.close"}))
            self.proc.wait(timeout=10)
        except Exception:  # noqa: BLE001 - fall back to ending the process group we started
            os.killpg(self.proc.pid, signal.SIGTERM)
            self.proc.wait(timeout=10)
        finally:
            self.ws.close()
            self.stderr.close()

    def _note(self, event: dict) -> None:
        method, params = event.get("method"), event.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            self.log.errors.append(" ".join(str(a.get("value", a.get("description")))
                                            for a in params.get("args", [])))
        elif method == "Runtime.exceptionThrown":
            details = params.get("exceptionDetails", {})
            self.log.errors.append(details.get("exception", {}).get("description")
                                   or details.get("text", "exception"))
        elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
            self.log.errors.append(params["entry"].get("text", ""))
        elif method == "Network.requestWillBeSent":
            self.log.requests.append(params["request"]["url"])
        elif method == "Page.javascriptDialogOpening":
            self.log.dialogs.append(params.get("message", ""))
            self.call("Page.handleJavaScriptDialog", session=True, accept=True, wait=False)
        elif method == "Page.loadEventFired":
            self.log.loaded = True

    def call(self, method: str, *, session: bool = False, wait: bool = True, **params):
        """Send one command; return its result (events met meanwhile are logged)."""
        msg_id = next(self.ids)
        msg = {"id": msg_id, "method": method, "params": params}
        if session:
            msg["sessionId"] = self.session
        self.ws.send(json.dumps(msg))
        while wait:
            reply = json.loads(self.ws.recv())
            if reply.get("id") == msg_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self._note(reply)
        return None

    def pump(self, seconds: float) -> None:
        """Log events for ``seconds``."""
        import websocket

        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.ws.settimeout(max(0.01, deadline - time.monotonic()))
            try:
                self._note(json.loads(self.ws.recv()))
            except websocket.WebSocketTimeoutException:
                break
        self.ws.settimeout(60)

    def open(self, path: Path, timeout: float = 60.0) -> None:
        """Navigate to the file ``path`` and wait for its load event."""
        self.call("Page.navigate", session=True, url=Path(path).resolve().as_uri())
        deadline = time.monotonic() + timeout
        while not self.log.loaded and time.monotonic() < deadline:
            self.pump(0.2)
        if not self.log.loaded:
            raise TimeoutError(f"{path}: no load event within {timeout:g} s")

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page (promises are awaited)."""
        result = self.call("Runtime.evaluate", session=True, expression=expression,
                           returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"page script failed: {result['exceptionDetails']}")
        return result["result"].get("value")

    def wait_for(self, expression: str, timeout: float = 60.0):
        """Poll ``expression`` until it is truthy; return its value (or the last falsy one)."""
        deadline = time.monotonic() + timeout
        value = self.evaluate(expression)
        while not value and time.monotonic() < deadline:
            self.pump(0.2)
            value = self.evaluate(expression)
        return value

    def screenshot(self, out: Path) -> Path:
        """A PNG of the whole page (not only the viewport), written to ``out``."""
        size = self.call("Page.getLayoutMetrics", session=True)["cssContentSize"]
        clip = {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1}
        data = self.call("Page.captureScreenshot", session=True, format="png", clip=clip,
                         captureBeyondViewport=True)["data"]
        Path(out).write_bytes(base64.b64decode(data))
        return Path(out)
