"""A headless browser on the OCU page, for tests, benchmarks and screenshots (Debian's chromium driven by
Playwright; needs the `playwright` PyPI package, never its browser download)."""
import time
import urllib.parse

__all__ = ["OcuBrowser", "page_url", "CHROMIUM"]

CHROMIUM = "/usr/bin/chromium"


def page_url(base, token):
    return base.rstrip("/") + "/?" + urllib.parse.urlencode({"token": token})


class OcuBrowser:
    """with OcuBrowser(base_url, token) as browser: browser.page is the OCU page, connected."""

    def __init__(self, base, token, width=1400, height=900, connect_timeout=60.0, chromium_args=()):
        self.url = page_url(base, token)
        self.size = {"width": width, "height": height}
        self.connect_timeout = connect_timeout
        self.chromium_args = ["--no-sandbox", "--use-fake-ui-for-media-stream"] + list(chromium_args)
        self.console_errors = []
        self.page = None

    def __enter__(self):
        from playwright.sync_api import sync_playwright
        self._playwright = sync_playwright().start()
        self._browser = self._playwright.chromium.launch(executable_path=CHROMIUM, headless=True,
                                                         args=self.chromium_args)
        self.page = self._browser.new_page(viewport=self.size)
        self.page.on("console", lambda m: m.type == "error" and self.console_errors.append(m.text))
        self.page.on("pageerror", lambda e: self.console_errors.append(str(e)))
        deadline = time.monotonic() + self.connect_timeout
        while True:  # the server may still be starting
            try:
                self.page.goto(self.url)
                break
            except Exception as error:  # playwright's Error: connection refused and the like
                if time.monotonic() > deadline:
                    raise AssertionError("the OCU page at %s did not load: %s" % (self.url, error))
                time.sleep(0.5)
        self.wait_for("window.ocu && window.ocu.connected", self.connect_timeout, "the page did not connect")
        return self

    def __exit__(self, *exc):
        self._browser.close()
        self._playwright.stop()

    def evaluate(self, script, arg=None):
        return self.page.evaluate(script, arg)

    def wait_for(self, script, timeout, what, arg=None, poll=0.1):
        """The first truthy value of the page expression `script` within timeout (wall) seconds."""
        deadline = time.monotonic() + timeout
        while True:
            value = self.page.evaluate(script, arg) if arg is not None else self.page.evaluate(script)
            if value:
                return value
            if time.monotonic() > deadline:
                raise AssertionError("%s within %.0f s" % (what, timeout))
            self.page.wait_for_timeout(poll * 1000)

    def canvas_pixels(self, selector, points):
        """RGBA of the canvas at CSS-pixel points [[x, y], ...] relative to the element's top-left."""
        return self.page.evaluate("""([selector, points]) => {
            const c = document.querySelector(selector), r = c.getBoundingClientRect();
            const ctx = c.getContext('2d'), sx = c.width / r.width, sy = c.height / r.height;
            return points.map(([x, y]) => Array.from(ctx.getImageData(Math.floor(x * sx), Math.floor(y * sy), 1, 1).data));
        }""", [selector, points])

    def click_world(self, x, y):
        """Click the map canvas at the map-frame point (x, y); False when it is outside the canvas."""
        px, py = self.page.evaluate("([x, y]) => window.ocu.worldToCanvas(x, y)", [x, y])
        box = self.page.locator("#map").bounding_box()
        if not (0 <= px < box["width"] and 0 <= py < box["height"]):
            return False
        self.page.mouse.click(box["x"] + px, box["y"] + py)
        return True

    def screenshot(self, path):
        self.page.screenshot(path=path)
