"""A run as recorded in an LCM log (lcm-logger): its episodes, each with
the robot's path, outcome and, on request, the range readings.

One run per log: the run id of the first it2nav message in it; messages of
other runs (two runs on one URL) are counted in `other_runs` and left out,
as are messages failing their size or CRC check (`undecodable`).

Needs `lcm` and the generated `it2nav` types (see viz.boot)."""
import lcm
from it2nav import episode_event_t, robot_pose_t, sensor_frame_t

from it2lab.common import lcmwire

OUTCOMES = {episode_event_t.GOAL: "goal", episode_event_t.COLLISION: "collision",
            episode_event_t.TIMEOUT: "timeout", episode_event_t.ABORTED: "aborted"}
TYPES = {"IT2_POSE": robot_pose_t, "IT2_SENSORS": sensor_frame_t,
         "IT2_EPISODE": episode_event_t}


class Episode:
    def __init__(self, index):
        self.index = index
        self.eval = False
        self.outcome = None      # "goal", "collision", "timeout", "aborted"; None if cut short
        self.steps = None        # from the end event
        self.reward = None
        self.poses = []          # (seq, step, x, y, theta) in seq order, no resends
        self.ranges = {}         # seq -> (ranges, range_max), when asked for

    def path(self):
        return [(p[2], p[3]) for p in self.poses]


class RunLog:
    def __init__(self):
        self.episodes = {}       # index -> Episode
        self.counts = {}         # channel -> messages in the log, resends included
        self.undecodable = 0     # it2nav channels: wrong size, no decode, bad CRC
        self.run_id = None       # the run read (the first one in the log)
        self.other_runs = 0      # messages of other runs, left out
        self.done = False        # the done frame is in the log
        self.done_seqs = set()
        self.first_utime = None  # receive times (lcm-logger's clock), us
        self.last_utime = None

    def episode(self, index):
        if index not in self.episodes:
            self.episodes[index] = Episode(index)
        return self.episodes[index]

    def ordered(self):
        return [self.episodes[k] for k in sorted(self.episodes)]

    def eval_episode(self):
        evals = [e for e in self.ordered() if e.eval]
        return evals[-1] if evals else None

    def training(self):
        return [e for e in self.ordered() if not e.eval]


def read(path, ranges_of=None):
    """Read the log at path. ranges_of: None, or a function of the episode
    index that says whether to keep that episode's range readings.
    Raises OSError/IOError when the file is not an LCM log."""
    run = RunLog()
    seen_pose, seen_frame = set(), set()
    log = lcm.EventLog(path, "r")
    try:
        for ev in log:
            ch = ev.channel
            run.counts[ch] = run.counts.get(ch, 0) + 1
            if run.first_utime is None:
                run.first_utime = ev.timestamp
            run.last_utime = ev.timestamp
            if ch not in TYPES:
                continue
            try:
                m = lcmwire.open_msg(TYPES[ch], ev.data)
            except lcmwire.Dropped:             # a foreign type, truncated, corrupt
                run.undecodable += 1
                continue
            if run.run_id is None:
                run.run_id = m.run_id
            if m.run_id != run.run_id:
                run.other_runs += 1
                continue
            _take(run, ch, m, seen_pose, seen_frame, ranges_of)
    finally:
        log.close()
    for ep in run.episodes.values():
        ep.poses = sorted(p for p in ep.poses if p[0] not in run.done_seqs)
    return run


def _take(run, ch, m, seen_pose, seen_frame, ranges_of):
    if ch == "IT2_POSE":
        p = m
        if p.seq not in seen_pose:
            seen_pose.add(p.seq)
            run.episode(p.episode).poses.append((p.seq, p.step, p.x_m, p.y_m, p.theta_rad))
    elif ch == "IT2_SENSORS":
        f = m
        if f.done:  # its pose repeats the last one and belongs to no step
            run.done = True
            run.done_seqs.add(f.seq)
            return
        if f.seq in seen_frame:
            return
        seen_frame.add(f.seq)
        ep = run.episode(f.episode)
        ep.eval = ep.eval or bool(f.eval)
        if ranges_of is not None and ranges_of(f.episode):
            ep.ranges[f.seq] = (tuple(f.ranges_m), f.range_max_m)
    elif ch == "IT2_EPISODE":
        e = m
        ep = run.episode(e.episode)
        ep.eval = ep.eval or bool(e.eval)
        if e.kind in OUTCOMES:
            ep.outcome, ep.steps, ep.reward = OUTCOMES[e.kind], e.steps, e.reward
