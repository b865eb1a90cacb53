"""Paper-reproduction tooling: map geometry, the shortest-path planner,
statistics, the experiment sweep and its summary, and the figures.
Standard library only, except `figures` (matplotlib)."""
