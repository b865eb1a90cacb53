"""Writing a result file so that a reader sees the old file or the whole
new one, never a part: written beside it as PATH.tmp, then renamed over it
(a rename within one directory is atomic). A run cut short leaves at most
a PATH.tmp, which resuming tools ignore."""
import json
import os


def write(path, data):
    """data (str or bytes) to path, atomically."""
    tmp = path + ".tmp"
    with open(tmp, "wb" if isinstance(data, (bytes, bytearray)) else "w") as f:
        f.write(data)
    os.replace(tmp, path)


def write_json(path, doc, indent=None, sort_keys=False):
    """doc as JSON and a newline; one line with ", " and ": " unless indent."""
    sep = (", ", ": ") if indent is None else None
    write(path, json.dumps(doc, indent=indent, sort_keys=sort_keys, separators=sep) + "\n")
