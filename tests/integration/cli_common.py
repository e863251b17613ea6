"""Shared by the CLI tests: the coarse optical-engine configuration they run on."""
import os
import re

COARSE_RING = {"crank_step_deg": "4.0", "nodes_around": "21", "nodes_across": "31",
               "bore_axial_nodes": "40", "max_cycles": "2"}


def coarse_config(src, tmp, extra=None, name="coarse.toml"):
    """tools/configs/optical_engine.toml with COARSE_RING and `extra` (key -> value text)
    substituted, written to tmp/name; every key must occur exactly once."""
    text = open(os.path.join(src, "tools/configs/optical_engine.toml")).read()
    subs = dict(COARSE_RING)
    subs.update(extra or {})
    for key, value in subs.items():
        text, n = re.subn(r"(?m)^%s\s*=\s*[^#\n]*" % key, "%s = %s " % (key, value), text)
        assert n == 1, key
    path = os.path.join(tmp, name)
    open(path, "w").write(text)
    return path
