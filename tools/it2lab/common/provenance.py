"""The rule every result uses to name its settings: a file's SHA-256, and
config_id, the first 12 hex digits of the SHA-256 of the settings without
their seeds as canonical JSON (sorted keys, no spaces). it2 run
and it2 curriculum both name results by it (docs/runs.md)."""
import hashlib
import json


def file_sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def without_seeds(config):
    """A copy of {section: {key: value}} with each section's "seed" left out."""
    return {k: {kk: vv for kk, vv in v.items() if kk != "seed"} if isinstance(v, dict) else v
            for k, v in config.items()}


def config_id(doc):
    key = json.dumps(doc, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(key.encode()).hexdigest()[:12]
