"""Where a sweep's runs execute. it2 sweep --engine local (the default)
runs them in a thread pool on this machine (sweep.py); --engine ray runs
each as a task on a Ray cluster, here.

  --engine ray --address HOST:6379   an existing cluster (`ray start --head`)
  --engine ray                       a local Ray instance of --jobs CPUs,
                                     started for the sweep and shut down after

A task is one run: on the worker it writes the map it was sent into a
temporary directory, runs that worker's it2 run (IT2_ROOT/tools/
experiment, else the driver's checkout path; IT2_EXPERIMENT overrides),
which starts the simulator and the controller as two processes on a
private LCM URL of that machine, and returns every file the run wrote
(result.json, sim.json, params.bin) with its output (run.log). Workers need
share no file system with the driver: the driver writes what comes back
into the sweep directory, exactly where --engine local would have, so the
summary is the same bytes. What the driver skips (runs already done with
the cell's config_id) is never submitted.

Each task takes 1 CPU of Ray's resources (a run is two processes that step
in lockstep: about one core). A run that fails is submitted once more, as
with the local engine, and run.log keeps both attempts. A run whose
result.json carries another `version` than the driver's build (a worker
built at another commit) is not kept: its result goes to
result.other-version.json, run.log says which node and version, and the
run counts as failed (exit 1) after its retry. Every run.log of a Ray run
ends with a line naming the node, its host and the version it ran.

This module is pickled by value into the tasks (ray.cloudpickle), so a
worker needs Ray (the same version, same Python) and the built checkout,
not this package on its path. docs/tools.md, "Sweeps on a cluster".
"""
import logging
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

from it2lab.common import atomic

ENGINES = ("local", "ray")
TASK_CPUS = 1
OBJECT_STORE_BYTES = 128 * 1024 * 1024   # results are kilobytes; Ray's floor is 75 MiB


class EngineError(Exception):
    """The engine could not start (no Ray, no cluster at the address)."""


def import_ray():
    try:
        import ray
    except ImportError as e:
        raise EngineError("--engine ray: ray is not importable by %s (%s); `make ray` installs "
                          "it (the ray extra) into build/venv" % (sys.executable, e))
    return ray


# ---------------------------------------------------------------- on the worker

def _place_map(tmp, map_arg, data):
    """(the --map argument, the working directory) of the worker's run, so
    that result.json's "map" reads as on the driver: an absolute path that
    holds the same bytes on the worker is used as it is; a relative one
    gets the bytes written at that path under tmp/cwd, the run's working
    directory; any other (absent or other bytes, or above the working
    directory) is written as tmp/cwd/<file name>."""
    cwd = os.path.join(tmp, "cwd")
    arg = map_arg
    if os.path.isabs(map_arg):
        try:
            with open(map_arg, "rb") as f:
                if f.read() == data:
                    os.makedirs(cwd)
                    return map_arg, cwd
        except OSError:
            pass
        arg = os.path.basename(map_arg)
    elif os.path.normpath(map_arg).split(os.sep)[0] == os.pardir:
        arg = os.path.basename(map_arg)
    path = os.path.join(cwd, os.path.normpath(arg))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
    return arg, cwd


def worker_run(spec):
    """The task: one it2 run run on this node. spec: args (without
    --map, --seed, --out), map_arg, map_bytes, seed, root (the driver's
    checkout), timeout_s. Returns {rc, files {name: bytes}, log, host,
    node_id, secs, experiment}."""
    t0 = time.monotonic()
    out = {"host": socket.gethostname(), "node_id": None, "files": {}, "log": b""}
    try:
        import ray
        out["node_id"] = ray.get_runtime_context().get_node_id()
    except Exception:  # noqa: BLE001 - the node id is a label only
        pass
    root = os.environ.get("IT2_ROOT") or spec["root"]
    experiment = os.environ.get("IT2_EXPERIMENT") or os.path.join(root, "tools", "experiment")
    out["experiment"] = experiment
    if not os.access(experiment, os.X_OK):
        out["rc"] = "no %s on %s (same checkout path, or IT2_ROOT)" % (experiment, out["host"])
        out["secs"] = time.monotonic() - t0
        return out
    _remove_stale_task_dirs()
    tmp = tempfile.mkdtemp(prefix="it2-task-%d-" % os.getpid())
    try:
        map_arg, cwd = _place_map(tmp, spec["map_arg"], spec["map_bytes"])
        rdir = os.path.join(tmp, "run")
        cmd = [experiment, "--map", map_arg] + list(spec["args"]) + [
            "--seed", str(spec["seed"]), "--out", rdir, "--quiet"]
        try:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               stdin=subprocess.DEVNULL, cwd=cwd, timeout=spec["timeout_s"])
            out["rc"], out["log"] = p.returncode, p.stdout
        except subprocess.TimeoutExpired as e:
            out["rc"], out["log"] = "timeout", e.stdout or b""
        except OSError as e:
            out["rc"] = "%s: %s" % (experiment, e)
        if os.path.isdir(rdir):
            for name in sorted(os.listdir(rdir)):
                path = os.path.join(rdir, name)
                if os.path.isfile(path) and not name.endswith(".tmp"):
                    with open(path, "rb") as f:
                        out["files"][name] = f.read()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    out["secs"] = time.monotonic() - t0
    return out


def _remove_stale_task_dirs():
    """The temporary directories of tasks whose worker process is gone (Ray
    kills a worker whose driver ended in the middle of a run): named
    it2-task-<pid>-*, removed when no process <pid> is alive."""
    base = tempfile.gettempdir()
    if not os.path.isdir("/proc/self"):     # no way to tell who is alive
        return
    try:
        names = os.listdir(base)
    except OSError:
        return
    for name in names:
        parts = name.split("-")
        if len(parts) < 4 or parts[:2] != ["it2", "task"] or not parts[2].isdigit():
            continue
        if not os.path.exists("/proc/%s" % parts[2]):
            shutil.rmtree(os.path.join(base, name), ignore_errors=True)


# ---------------------------------------------------------------- on the driver

_write_bytes = atomic.write


def _version_of(data):
    import json
    try:
        doc = json.loads(data)
    except ValueError:
        return None
    return doc.get("version") if isinstance(doc, dict) else None


class RayEngine:
    """A connection to a Ray cluster for one sweep: start(), run(), stop()."""

    def __init__(self, address=None, jobs=1, jobs_given=True, root=None, timeout_s=3600):
        self.address, self.jobs, self.jobs_given = address, jobs, jobs_given
        self.root, self.timeout_s = root, timeout_s
        self.ray = None
        self.temp_dir = None
        self.nodes = {}
        self.submitted = 0
        self.started_s = 0.0
        self.status = None

    def start(self):
        """Connect (or start the local instance); EngineError when it fails.
        Returns one line saying what it connected to."""
        # Ray reads these when imported: set before the first import.
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        if not self.address and "RAY_AUTH_MODE" not in os.environ:
            # A token of this sweep's own: auth on, as Ray wants for local
            # clusters, and nothing written to ~/.ray.
            os.environ["RAY_AUTH_MODE"] = "token"
            os.environ["RAY_AUTH_TOKEN"] = os.urandom(32).hex()
        if not self.address:
            # Ray turns 127.0.0.1 into the host's outward address unless
            # it runs "without clusters" (its switch for macOS and
            # Windows): the local instance then talks on loopback only.
            os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
        ray = import_ray()
        self._on_term()     # during ray.init too; set again after it (Ray sets its own)
        t0 = time.monotonic()
        kw = dict(logging_level=logging.WARNING, log_to_driver=False, include_dashboard=False,
                  configure_logging=True)
        if self.address:
            what = "cluster at %s" % self.address
            try:
                ray.init(address=self.address, **kw)
            except Exception as e:  # noqa: BLE001 - ConnectionError, auth, version skew
                raise EngineError("--address %s: %s" % (self.address, _one_line(e)))
        else:
            what = "local instance"
            base = "/tmp" if os.path.isdir("/tmp") else None    # socket paths stay short
            # Two tries: Ray gives its raylet 30 s to register, which a
            # loaded machine can miss ("timed out during startup").
            for attempt in (1, 2):
                self.temp_dir = tempfile.mkdtemp(prefix="it2-ray-", dir=base)
                try:
                    # "local": a new instance, never a cluster that Ray
                    # finds running on this machine (RAY_ADDRESS, its processes)
                    ray.init(address="local", num_cpus=self.jobs, num_gpus=0,
                             object_store_memory=OBJECT_STORE_BYTES, _temp_dir=self.temp_dir,
                             _node_ip_address="127.0.0.1", **kw)
                    break
                except Exception as e:  # noqa: BLE001
                    self.ray = ray
                    self.stop()
                    if attempt == 2:
                        raise EngineError("ray.init (twice): %s" % _one_line(e))
                    print("sweep: ray.init failed (%s); once more" % _one_line(e),
                          file=sys.stderr, flush=True)
        self.ray = ray
        self._on_term()
        ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
        self._remote = ray.remote(num_cpus=TASK_CPUS)(worker_run)
        self.started_s = time.monotonic() - t0
        res = ray.cluster_resources()
        alive = [n for n in ray.nodes() if n.get("Alive")]
        self.status = "ray %s: %s, %d node%s, %g CPUs (%.1f s to start)" % (
            ray.__version__, what, len(alive), "" if len(alive) == 1 else "s",
            res.get("CPU", 0), self.started_s)
        return self.status

    @staticmethod
    def _on_term():
        """SIGTERM ends the sweep as Ctrl-C does (stop() runs: the local
        instance is shut down), not through Ray's own handler, which aborts."""
        def term(signum, frame):
            raise SystemExit(128 + signum)
        try:
            signal.signal(signal.SIGTERM, term)
        except ValueError:      # not the main thread: leave Ray's
            pass

    def stop(self):
        if self.ray is not None:
            self.ray.shutdown()     # the local instance ends; a cluster is only left
            self.ray = None
        if self.temp_dir:
            # Ray's agents may still be starting, and writing there, as
            # they end: wait for every process of this instance (they name
            # the directory on their command lines) first.
            _wait_for_processes_naming(self.temp_dir, 60.0)
            shutil.rmtree(self.temp_dir, ignore_errors=True)
            self.temp_dir = None

    def _node(self, node_id, host):
        if node_id and node_id not in self.nodes:
            try:
                for n in self.ray.nodes():
                    self.nodes[n["NodeID"]] = n.get("NodeManagerAddress", "?")
            except Exception:  # noqa: BLE001
                pass
        return "%s (%s)" % (self.nodes.get(node_id, "?"), host)

    def _spec(self, job):
        with open(job.cell.map_path, "rb") as f:
            data = f.read()
        args = job.cell.args
        assert args[0] == "--map"
        return {"args": args[2:], "map_arg": args[1], "map_bytes": data, "seed": job.seed,
                "root": self.root, "timeout_s": self.timeout_s}

    def _land(self, job, attempt, got, expected_version):
        """Write what a task returned into job.dir; (result or None, note)."""
        os.makedirs(job.dir, exist_ok=True)
        node = self._node(got.get("node_id"), got.get("host", "?"))
        files = dict(got.get("files") or {})
        version = _version_of(files["result.json"]) if "result.json" in files else None
        other = version is not None and version != expected_version
        tail = "sweep: ray attempt %d on node %s: status %s, version %s, %.1f s\n" % (
            attempt, node, got.get("rc"), version or "-", got.get("secs", 0.0))
        if other:
            tail += ("sweep: the worker's build is version %s, the driver's %s: its result is "
                     "not kept (result.other-version.json)\n" % (version, expected_version))
        with open(os.path.join(job.dir, "run.log"), "wb" if attempt == 1 else "ab") as log:
            log.write(got.get("log") or b"")
            log.write(tail.encode())
        if other:
            _write_bytes(os.path.join(job.dir, "result.other-version.json"), files["result.json"])
            return None, "version %s on node %s, expected %s" % (version, node, expected_version)
        for name in sorted(files):
            if name != "result.json":
                _write_bytes(os.path.join(job.dir, name), files[name])
        if "result.json" in files:      # last, so a result never lacks its files
            _write_bytes(os.path.join(job.dir, "result.json"), files["result.json"])
        return (job.load() if got.get("rc") == 0 else None), None

    def run(self, todo, finish, load_any):
        """Submit every job of todo (at most --jobs in flight when given or
        on the local instance); finish(job, result or None, secs, note,
        where) as each ends. load_any(path) parses a result.json whatever
        its settings (for the failure note)."""
        ray = self.ray
        cap = self.jobs if (self.jobs_given or not self.address) else len(todo)
        queue = [(job, 1, 0.0, "") for job in todo]
        queue.reverse()
        pending = {}
        while queue or pending:
            while queue and len(pending) < max(1, cap):
                job, attempt, secs, note = queue.pop()
                spec = self._spec(job)
                pending[self._remote.remote(spec)] = (job, attempt, secs, note,
                                                      job.cell.doc["version"])
                self.submitted += 1
            ready, _ = ray.wait(list(pending), num_returns=1)
            ref = ready[0]
            job, attempt, secs, note, expected = pending.pop(ref)
            try:
                got = ray.get(ref)
            except Exception as e:  # noqa: BLE001 - the task or its node died
                got = {"rc": "ray: %s" % _one_line(e), "files": {}, "secs": 0.0, "host": "?",
                       "log": ("sweep: ray: %s\n" % _one_line(e)).encode()}
            secs += got.get("secs", 0.0)
            r, why = self._land(job, attempt, got, expected)
            where = self._node(got.get("node_id"), got.get("host", "?"))
            if r is not None:
                finish(job, r, secs, note, where)
                continue
            rc = got.get("rc")
            if why:
                rc = "%s, but %s" % (rc, why)
            elif rc == 0:
                back = load_any(os.path.join(job.dir, "result.json"))
                rc = "0, but config_id %s, expected %s" % (
                    back.get("config_id") if back else None, job.config_id)
            note = "attempt %d failed (status %s)" % (attempt, rc)
            if attempt == 1:
                queue.append((job, 2, secs, note))
            else:
                finish(job, None, secs, note, where)


def _wait_for_processes_naming(text, timeout_s):
    """Until no process's command line holds text (Linux /proc), at most
    timeout_s."""
    me = str(os.getpid())
    end = time.monotonic() + timeout_s
    key = text.encode()
    while time.monotonic() < end:
        try:
            pids = [p for p in os.listdir("/proc") if p.isdigit() and p != me]
        except OSError:
            return
        alive = False
        for pid in pids:
            try:
                with open("/proc/%s/cmdline" % pid, "rb") as f:
                    if key in f.read():
                        alive = True
                        break
            except OSError:
                continue
        if not alive:
            return
        time.sleep(0.2)


def _one_line(e):
    text = str(e).strip().splitlines()
    return "%s: %s" % (type(e).__name__, text[0] if text else "")

