"""Helpers of the viz tests: private LCM URLs, an Xvfb display of its own,
screenshots, colour counts, a recorded short run, an LCM listener.

Every missing tool is an AssertionError naming the package group, so a
test that cannot run fails with a clear line instead of passing."""
import collections
import os
import select
import shutil
import subprocess
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from it2lab.common.lcm_url import private_url  # noqa: E402,F401  (the cases' URLs)
# `it2`, as the venv installs it (make it2)
IT2 = os.path.join(os.environ.get("IT2_VENV") or os.path.join(ROOT, "build", "venv"), "bin", "it2")
BUILD = os.environ.get("IT2_BUILD", os.path.join(ROOT, "build", "host"))
TYPES_JAR = os.environ.get("IT2_TYPES_JAR",
                           os.path.join(BUILD, "gen", "java", "it2nav_types.jar"))
MAP = os.path.join(ROOT, "maps", "default.json")
DOCS_IMG = os.environ.get("IT2_VIZ_DOCS")   # a folder: keep the screenshots there too
TMP = tempfile.mkdtemp(prefix="it2-viz-")



def pil_image():
    try:
        from PIL import Image
    except ImportError as e:
        raise AssertionError("%s: the viz extra (make it2) did not"
                             " install pillow" % e)
    return Image


def need(exe, group="viz"):
    path = shutil.which(exe)
    assert path, "%s not found: `scripts/deps.sh %s` could not install it" % (exe, group)
    return path


def tool(name, *args, timeout=60, **kw):
    return subprocess.run([IT2, name] + list(args), capture_output=True,
                          text=True, timeout=timeout, **kw)


def experiment_args(out, episodes=2, seed=1):
    return ["--map", MAP, "--algo", "it2fnn-q", "--episodes", str(episodes),
            "--seed", str(seed), "--out", out, "--quiet"]


class PortCollision(Exception):
    """Another process on this machine holds the random port without
    SO_REUSEADDR (seen once in many runs): the runner tries the case again
    on fresh URLs."""


def experiment(url, out, episodes=2, seed=1):
    p = tool("run", *experiment_args(out, episodes, seed), "--lcm", url, timeout=120)
    if p.returncode != 0 and "bind: Address already in use" in p.stderr:
        raise PortCollision("%s: %s" % (url, p.stderr.strip().splitlines()[0]))
    assert p.returncode == 0, "experiment failed: %s" % p.stderr
    return p


class Recorded:
    """A short run recorded once per suite with it2 log."""
    _one = None

    def __init__(self):
        self.dir = os.path.join(TMP, "recorded")
        self.log = os.path.join(self.dir, "run.lcmlog")
        self.run_dir = os.path.join(self.dir, "run")
        t0 = time.monotonic()
        self.proc = tool("log", "--out", self.log, "--",
                         *experiment_args(self.run_dir, episodes=3), timeout=120)
        self.seconds = time.monotonic() - t0
        assert self.proc.returncode == 0, "it2 log failed: %s%s" % (self.proc.stdout,
                                                                      self.proc.stderr)

    @classmethod
    def get(cls):
        if cls._one is None:
            cls._one = cls()
        return cls._one


class Display:
    """An Xvfb server on a display number it picks itself (-displayfd), so
    parallel runs never share one."""

    def __init__(self, size="1280x800x24"):
        need("Xvfb")
        r, w = os.pipe()
        self.errlog = tempfile.NamedTemporaryFile("w+", prefix="xvfb-", dir=TMP, delete=False)
        self.proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", size,
                                      "-nolisten", "tcp"], pass_fds=(w,),
                                     stdout=subprocess.DEVNULL, stderr=self.errlog)
        os.close(w)
        # Xvfb writes the number and the newline in two writes, and dies if
        # the pipe is closed between them: read up to the newline.
        got, deadline = b"", time.monotonic() + 10
        while not got.endswith(b"\n") and time.monotonic() < deadline:
            ready, _, _ = select.select([r], [], [], max(0.0, deadline - time.monotonic()))
            chunk = os.read(r, 32) if ready else b""
            if not chunk:
                break
            got += chunk
        os.close(r)
        num = got.decode().strip() if got.endswith(b"\n") else ""
        if not num:
            self.close()
            raise AssertionError("Xvfb did not start within 10 s")
        self.name = ":" + num
        self.env = dict(os.environ, DISPLAY=self.name)

    def screenshot(self, path):
        need("import")
        p = subprocess.run(["import", "-display", self.name, "-window", "root", path],
                           capture_output=True, text=True, timeout=30)
        if p.returncode != 0 or not os.path.exists(path):
            state = "running" if self.proc.poll() is None else "exited %s" % self.proc.returncode
            with open(self.errlog.name) as f:
                xlog = f.read()[-400:]
            raise AssertionError("import failed: %s (Xvfb %s: %s)" % (p.stderr.strip(), state, xlog))
        return pil_image().open(path).convert("RGB")

    def close(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def stop(proc, timeout=5):
    """SIGTERM, then SIGKILL: only the process this test started."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def colour_count(img, hex_colour, tol=24):
    """Pixels within tol (per channel) of the colour."""
    from it2lab.viz.palette import rgb
    r0, g0, b0 = rgb(hex_colour)
    n = 0
    for r, g, b in img.getdata():
        if abs(r - r0) <= tol and abs(g - g0) <= tol and abs(b - b0) <= tol:
            n += 1
    return n


def content_box(img):
    """Bounding box of what is not the black root window (the windows)."""
    return img.convert("L").point(lambda v: 255 if v > 8 else 0).getbbox()


def keep(img, name):
    """Copy a screenshot into IT2_VIZ_DOCS, cropped to the windows."""
    if DOCS_IMG:
        os.makedirs(DOCS_IMG, exist_ok=True)
        img.crop(content_box(img)).save(os.path.join(DOCS_IMG, name), optimize=True)


class Listener:
    """Counts the IT2_* messages heard on a URL, in a thread."""

    def __init__(self, url):
        import lcm
        from it2lab.common import lcm_url
        self.lc = lcm.LCM(lcm_url.listen_url(url))
        self.counts = collections.Counter()
        self.lc.subscribe("IT2_.*", self._on).set_queue_capacity(100000)
        self._stop = False
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def _on(self, channel, data):
        self.counts[channel] += 1

    def wait_for(self, want, timeout=10.0):
        """Until the counts are want (a dict), or timeout seconds: a loaded
        machine may take longer than any fixed pause to deliver them."""
        t0 = time.monotonic()
        while dict(self.counts) != want and time.monotonic() - t0 < timeout:
            time.sleep(0.02)

    def _loop(self):
        while not self._stop:
            self.lc.handle_timeout(50)

    def close(self):
        self._stop = True
        self.thread.join(timeout=5)
