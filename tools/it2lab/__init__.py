"""it2lab: the Python side of it2nav. `import it2lab.gym` registers the
Gymnasium environment It2Nav-v0 (docs/gym.md)."""
