"""Steps per second of it2sim in lockstep with a trivial responder (this
script answers every frame at once with fixed wheel speeds that spin the robot
on the spot, so every episode runs to --max-steps).

  bench.py [--sim PATH] [--map FILE] [--episodes N] [--max-steps N] [--port P]
"""
import argparse
import json
import os
import random
import subprocess
import tempfile
import time

import lcm
from it2nav import motor_command_t, sensor_frame_t

from it2lab.common import lcm_url, lcmwire  # noqa: E402  (run id, claim, CRC)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--sim", default="build/host/it2sim")
    p.add_argument("--map", default="maps/default.json")
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--max-steps", type=int, default=2000)
    p.add_argument("--port", type=int,
                   default=lcm_url.private_port(random.Random(os.urandom(8))))
    a = p.parse_args()

    url = "udpm://239.255.76.67:%d?ttl=0" % a.port
    lc = lcm.LCM(url)
    cmd = motor_command_t()
    cmd.left_mps, cmd.right_mps, cmd.action, cmd.q = -0.3, 0.3, -1, [0.0] * 5
    done = []
    keys = lcmwire.key_file()            # signed, as every run over LCM is
    key_path, key = keys.__enter__()
    pairing = lcmwire.Pairing(key=key)

    def on_frame(_channel, data):
        f = lcmwire.open_msg(sensor_frame_t, data, key)
        verdict = pairing.take(f)
        if verdict == "claim":
            lc.publish("IT2_MOTORS", pairing.claim_for(f, motor_command_t))
            return
        if verdict is None:
            return
        if f.done:
            done.append(f.seq)
            return
        cmd.seq, cmd.utime = f.seq, f.utime
        lc.publish("IT2_MOTORS", pairing.stamp(cmd))

    lc.subscribe("IT2_SENSORS", on_frame)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out.json")
        t0 = time.monotonic()
        sim = subprocess.Popen([a.sim, "--map", a.map, "--lcm", url, "--key-file", key_path,
                                "--episodes",
                                str(a.episodes), "--max-steps", str(a.max_steps), "--quiet",
                                "--out", out])
        while sim.poll() is None:
            lc.handle_timeout(50)
        wall = time.monotonic() - t0
        if sim.returncode != 0:
            raise SystemExit("it2sim exited with %d" % sim.returncode)
        with open(out) as f:
            r = json.load(f)
    keys.__exit__(None, None, None)
    steps = sum(e["steps"] for e in r["episodes"]) + r["eval"]["steps"]
    frames = steps + len(r["episodes"]) + 1  # + the step-0 frame of each episode
    print("%d steps (%d frames) in %.2f s: %.0f steps/s, %.0f frames/s"
          % (steps, frames, wall, steps / wall, frames / wall))


if __name__ == "__main__":
    main()
