"""A small DevTools-protocol client for headless Chromium (Debian's chromium and
python3-websocket): open a page from file://, collect its console errors and
exceptions, evaluate JavaScript, take screenshots. WebGL runs on SwiftShader
(there is no GPU): --use-angle=swiftshader --enable-unsafe-swiftshader."""

import base64
import json
import os
import re
import shutil
import subprocess
import tempfile
import threading
import time
import urllib.request

import websocket


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    def __init__(self, chromium, width=1200, height=900):
        self.profile = tempfile.mkdtemp(prefix="volskin-cdp-")
        args = [chromium, "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                "--disable-gpu-sandbox", "--no-first-run", "--no-default-browser-check", "--disable-extensions",
                "--remote-debugging-port=0", "--user-data-dir=" + self.profile,
                "--window-size=%d,%d" % (width, height), "about:blank"]
        self.proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        port = None
        deadline = time.time() + 60
        while time.time() < deadline and port is None:
            line = self.proc.stderr.readline()
            if not line and self.proc.poll() is not None:
                raise RuntimeError("chromium exited (code %s) before its DevTools port" % self.proc.returncode)
            m = re.search(r"DevTools listening on ws://[^:]+:(\d+)/", line)
            if m:
                port = int(m.group(1))
        if port is None:
            raise RuntimeError("chromium gave no DevTools port in 60 s")
        # Its stderr (D-Bus complaints and the like) is drained, or a full pipe would stall it.
        threading.Thread(target=lambda: [None for _ in self.proc.stderr], daemon=True).start()
        pages = json.load(urllib.request.urlopen("http://127.0.0.1:%d/json/list" % port))
        page = next(p for p in pages if p.get("type") == "page")
        self.ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=120)
        self.next_id = 0
        self.errors = []
        self.loaded = False
        self.navigated = self.load_seconds = 0
        for domain in ("Page", "Runtime", "Log"):
            self.call(domain + ".enable")
        self.call("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1, mobile=False)

    def _event(self, msg):
        method, p = msg.get("method"), msg.get("params", {})
        if method == "Runtime.exceptionThrown":
            d = p["exceptionDetails"]
            self.errors.append("exception: " + d.get("exception", {}).get("description", d.get("text", "")))
        elif method == "Runtime.consoleAPICalled" and p["type"] in ("error", "assert"):
            self.errors.append("console.%s: %s" % (p["type"], " ".join(str(a.get("value", a.get("description")))
                                                                        for a in p["args"])))
        elif method == "Log.entryAdded" and p["entry"]["level"] == "error":
            self.errors.append("log: " + p["entry"]["text"])
        elif method == "Page.loadEventFired":
            self.loaded = True
            self.load_seconds = time.time() - self.navigated

    def call(self, method, **params):
        self.next_id += 1
        my = self.next_id
        self.ws.send(json.dumps({"id": my, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == my:
                if "error" in msg:
                    raise RuntimeError("%s: %s" % (method, msg["error"]))
                return msg.get("result", {})
            self._event(msg)

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError("evaluate %r: %s" % (expression[:80], r["exceptionDetails"]))
        return r["result"].get("value")

    def open(self, path, ready="true", timeout=60):
        """Navigates to file://path and waits for the load event and for `ready` (JS) to be true.
        Returns the seconds from navigation to ready."""
        self.loaded = False
        start = self.navigated = time.time()
        self.call("Page.navigate", url="file://" + os.path.abspath(path))
        while time.time() - start < timeout:
            if self.loaded and self.evaluate("!!(%s)" % ready):
                return time.time() - start
            self.ws.settimeout(0.05)
            try:
                self._event(json.loads(self.ws.recv()))
            except websocket.WebSocketTimeoutException:
                pass
            finally:
                self.ws.settimeout(120)
        raise RuntimeError("%s: not ready after %d s (%s); errors: %s" % (path, timeout, ready, self.errors))

    def screenshot(self, path, height=None):
        clip = None
        if height:
            clip = {"x": 0, "y": 0, "width": self.evaluate("document.documentElement.clientWidth"),
                    "height": height, "scale": 1}
        r = self.call("Page.captureScreenshot", format="png", **({"clip": clip, "captureBeyondViewport": True}
                                                                 if clip else {}))
        with open(path, "wb") as f:
            f.write(base64.b64decode(r["data"]))

    def close(self):
        try:
            self.ws.close()
        finally:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
            shutil.rmtree(self.profile, ignore_errors=True)
