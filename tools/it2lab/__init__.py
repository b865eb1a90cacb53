"""it2lab: the Python side of it2nav, and its one command `it2` (cli.py).

  common/  what every tool shares: the robot's constants (hal.h), the map
           geometry, the LCM wire, paths, atomic writes, the algorithms
  run/     one run: it2 run, pil, soak, log, replay, spy
  study/   many runs and their statistics: sweep, zeroshot, curriculum,
           type2, learning-speed, mapgen, planner, map check, figures
  viz/     watch and render, and what they draw with
  mcu/     the MCU image: size, profile, bench, the PIL bridge
  gym.py   `import it2lab.gym` registers the Gymnasium environment It2Nav-v0
           (docs/gym.md); drl.py, compare.py the deep-RL study;
           mcap_export.py, foxglove_live.py the standard viewers
"""
