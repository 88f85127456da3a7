#!/usr/bin/python3
"""Loads an HTML page in headless Chromium and checks it as a reader's browser would show it.

Drives Chromium through the DevTools protocol over --remote-debugging-pipe (file descriptors 3
and 4, NUL-terminated JSON messages), so that it needs Python's standard library and Debian's
`chromium` only. It checks that every <img> of the page loaded (complete, naturalWidth > 0),
that the page logged no console error, no uncaught exception and no failed resource load, and
that it holds at least --min-images images; it saves a screenshot of the whole page.

  chromium_page_check.py PAGE.html --screenshot OUT.png [--min-images N] [--json OUT.json]
                         [--width 1400] [--chromium chromium] [--timeout 90]
                         [--expect-text TEXT]... [--reject-text TEXT]...

--expect-text / --reject-text check the text the reader sees (document.body.innerText, after
layout): each expected text must be on the page, each rejected one must not.

Prints one line per problem and a summary line; exit status 0 when the page passed, 1 when a
check failed, 2 when Chromium could not be run.
"""
import argparse
import base64
import json
import os
import pathlib
import select
import shutil
import subprocess
import sys
import tempfile
import time

# The flags that let Chromium run headless as root in a container without a GPU, a sandbox, a
# network or a first-run dialog, and that keep it from calling home.
FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-dev-shm-usage", "--hide-scrollbars", "--mute-audio", "--remote-debugging-pipe",
]

# What the page reports about its images once every one has loaded or failed.
IMAGES_SCRIPT = """
(async () => {
  const images = Array.from(document.images);
  await Promise.all(images.map(i => i.complete ? null
      : new Promise(resolve => { i.addEventListener('load', resolve); i.addEventListener('error', resolve); })));
  await Promise.all(images.map(i => i.decode ? i.decode().catch(() => null) : null));
  return JSON.stringify(images.map(i => ({
    src: i.src.startsWith('data:') ? i.src.slice(0, 40) + '…' : i.src,
    alt: i.alt, complete: i.complete, width: i.naturalWidth, height: i.naturalHeight,
    shown_width: i.getBoundingClientRect().width })));
})()
"""


class Browser:
    """One headless Chromium with a DevTools pipe."""

    def __init__(self, chromium, profile, timeout):
        self.timeout = timeout
        self.next_id = 0
        self.events = []
        self.buffer = b""
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()
        # Chromium reads commands on fd 3 and writes on fd 4 (kept open: pass_fds names them as they are
        # in the child, after child_fds has moved the pipe ends there).
        def child_fds():
            os.dup2(to_browser_r, 3)
            os.dup2(from_browser_w, 4)
        self.stderr = open(os.path.join(profile, "chromium.log"), "wb")
        self.process = subprocess.Popen(
            [chromium, *FLAGS, "--user-data-dir=" + profile, "about:blank"],
            stdin=subprocess.DEVNULL, stdout=self.stderr, stderr=self.stderr,
            preexec_fn=child_fds, pass_fds=(3, 4))
        os.close(to_browser_r)
        os.close(from_browser_w)

    def send(self, method, params=None, session=None):
        """Sends a command and waits for its answer; events meanwhile are kept in self.events."""
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        while True:
            reply = self.receive()
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"DevTools {method}: {reply['error'].get('message')}")
                return reply.get("result", {})

    def receive(self, deadline=None):
        deadline = deadline or time.monotonic() + self.timeout
        while b"\0" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("Chromium did not answer within the timeout")
            ready, _, _ = select.select([self.from_browser], [], [], left)
            if ready:
                chunk = os.read(self.from_browser, 1 << 20)
                if not chunk:
                    raise RuntimeError("Chromium closed its DevTools pipe (it exited): " + self.log_tail())
                self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        parsed = json.loads(message)
        if "method" in parsed:
            self.events.append(parsed)
        return parsed

    def log_tail(self):
        self.stderr.flush()
        lines = pathlib.Path(self.stderr.name).read_text(errors="replace").splitlines()
        lines = [l for l in lines if "dbus" not in l]  # a container has no D-Bus; Chromium says so, harmlessly
        return " | ".join(lines[-5:]) or "no message"

    def wait_for(self, method, session, seconds):
        """Waits for an event (already received or to come)."""
        deadline = time.monotonic() + seconds
        while True:
            for e in self.events:
                if e["method"] == method and e.get("sessionId") == session:
                    return e
            self.receive(deadline)

    def close(self):
        try:
            self.send("Browser.close")
        except Exception:
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self.stderr.close()


def problems_of_events(events):
    """Console errors, uncaught exceptions and failed loads the page logged."""
    out = []
    for e in events:
        p = e.get("params", {})
        if e["method"] == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            out.append(f"console {p['type']}: {text}")
        elif e["method"] == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            out.append("uncaught exception: " + d.get("exception", {}).get("description", d.get("text", "")))
        elif e["method"] == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            entry = p["entry"]
            out.append(f"console error ({entry.get('source')}): {entry.get('text')} {entry.get('url', '')}".rstrip())
        elif e["method"] == "Network.loadingFailed" and not p.get("canceled"):
            out.append(f"failed to load a resource: {p.get('errorText')}")
    return out


def check_page(page, screenshot, min_images, width, chromium, timeout, expect_text=(), reject_text=()):
    profile = tempfile.mkdtemp(prefix="vodoe-chromium-")
    browser = Browser(chromium, profile, timeout)
    try:
        target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            browser.send(domain + ".enable", session=session)
        browser.send("Emulation.setDeviceMetricsOverride",
                     {"width": width, "height": 900, "deviceScaleFactor": 1, "mobile": False}, session)
        browser.events.clear()
        browser.send("Page.navigate", {"url": pathlib.Path(page).resolve().as_uri()}, session)
        browser.wait_for("Page.loadEventFired", session, timeout)
        result = browser.send("Runtime.evaluate", {"expression": IMAGES_SCRIPT, "awaitPromise": True,
                                                   "returnByValue": True}, session)
        if "exceptionDetails" in result:
            raise RuntimeError("the image check script failed: " + json.dumps(result["exceptionDetails"]))
        images = json.loads(result["result"]["value"])
        title = browser.send("Runtime.evaluate", {"expression": "document.title", "returnByValue": True},
                             session)["result"].get("value", "")
        text = browser.send("Runtime.evaluate", {"expression": "document.body.innerText", "returnByValue": True},
                            session)["result"].get("value", "")
        # The whole page in one picture: the viewport as tall as the content.
        metrics = browser.send("Page.getLayoutMetrics", session=session)
        height = int(min(metrics["cssContentSize"]["height"], 30000))
        browser.send("Emulation.setDeviceMetricsOverride",
                     {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False}, session)
        shot = browser.send("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True}, session)
        pathlib.Path(screenshot).parent.mkdir(parents=True, exist_ok=True)
        pathlib.Path(screenshot).write_bytes(base64.b64decode(shot["data"]))
        problems = problems_of_events(browser.events)
    finally:
        browser.close()
        shutil.rmtree(profile, ignore_errors=True)
    for i in images:
        if not i["complete"] or i["width"] <= 0 or i["height"] <= 0:
            problems.append(f"figure not loaded: {i['src']} (alt \"{i['alt']}\", naturalWidth {i['width']})")
        elif i["shown_width"] <= 0:
            problems.append(f"figure not shown: {i['src']} (drawn 0 px wide)")
    if len(images) < min_images:
        problems.append(f"the page has {len(images)} images, expected at least {min_images}")
    for t in expect_text:
        if t not in text:
            problems.append(f"the page does not show the text \"{t}\"")
    for t in reject_text:
        if t in text:
            problems.append(f"the page shows the text \"{t}\", which it must not")
    return {"page": str(page), "title": title, "images": images, "problems": problems,
            "screenshot": str(screenshot), "page_height": height}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("page")
    parser.add_argument("--screenshot", required=True)
    parser.add_argument("--min-images", type=int, default=1)
    parser.add_argument("--json", help="write the findings here as JSON")
    parser.add_argument("--width", type=int, default=1400)
    parser.add_argument("--chromium", default=os.environ.get("VODOE_CHROMIUM", "chromium"))
    parser.add_argument("--timeout", type=float, default=90.0)
    parser.add_argument("--expect-text", action="append", default=[], help="text the page must show")
    parser.add_argument("--reject-text", action="append", default=[], help="text the page must not show")
    a = parser.parse_args()
    if not pathlib.Path(a.page).is_file():
        print(f"chromium_page_check: {a.page}: no such page.", file=sys.stderr)
        return 2
    if shutil.which(a.chromium) is None:
        print(f"chromium_page_check: the browser '{a.chromium}' was not found; "
              "scripts/install-deps.sh installs Debian's chromium.", file=sys.stderr)
        return 2
    try:
        r = check_page(a.page, a.screenshot, a.min_images, a.width, a.chromium, a.timeout, a.expect_text,
                       a.reject_text)
    except (RuntimeError, TimeoutError, OSError) as e:
        print(f"chromium_page_check: {a.page}: {e}", file=sys.stderr)
        return 2
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(r, indent=2) + "\n")
    for p in r["problems"]:
        print(f"{a.page}: {p}")
    loaded = sum(1 for i in r["images"] if i["complete"] and i["width"] > 0)
    print(f"{a.page}: {loaded} of {len(r['images'])} figures loaded, {len(r['problems'])} problems; "
          f"screenshot {a.screenshot} ({a.width}x{r['page_height']})")
    return 1 if r["problems"] else 0


if __name__ == "__main__":
    sys.exit(main())
