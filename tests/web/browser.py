"""Headless Chromium on SwiftShader and a local server for build-web/: what the page's test
(page_test.py) and its benchmark (bench/web_bench.py) drive."""
import functools
import http.server
import threading
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service


class Quiet(http.server.SimpleHTTPRequestHandler):
    isolate = False

    def log_message(self, *args):
        pass

    def end_headers(self):
        if self.isolate:  # what a server sends for the page's threads (SharedArrayBuffer)
            self.send_header("Cross-Origin-Opener-Policy", "same-origin")
            self.send_header("Cross-Origin-Embedder-Policy", "require-corp")
        super().end_headers()


class Isolating(Quiet):
    isolate = True


def serve(root, isolate=False):
    """A local server of root; isolate: with the cross-origin isolation headers."""
    handler = Isolating if isolate else Quiet
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(handler, directory=root))
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd


def browser():
    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/lib/chromium/chromium"
    # WebGL2 on SwiftShader without a GPU (../shared/WEB.md); --no-sandbox as CI runs as root.
    for flag in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--use-angle=swiftshader",
                 "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist", "--window-size=1100,800"):
        opts.add_argument(flag)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)


def open_page(driver, url, timeout=180):
    driver.get("about:blank")
    driver.get(url)
    start = time.time()
    while time.time() - start < timeout:
        if driver.execute_script("return window.surfcastReady === true"):
            return driver.execute_script("return window.surfcastFirstPictureMs")
        status = driver.execute_script("var s = document.getElementById('status'); return s && s.textContent")
        if status and status.startswith(("this browser", "WebGL2 lacks", "render failed")):
            raise SystemExit("page_test: the page failed to start: " + status)
        time.sleep(0.1)
    raise SystemExit(f"page_test: the page was not ready after {timeout} s")
