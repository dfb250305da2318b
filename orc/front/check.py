"""`orc check` through the front-end cache: a spec checked before, unchanged, is not checked
again; its diagnostics (or the schedule report) are printed as they were, with the same status."""
from __future__ import annotations

import argparse

from . import cached


def _full(args: argparse.Namespace) -> int:
    from ..pipeline import cmd_check  # the whole checker: only when the cache cannot answer

    return cmd_check(args)


def cmd_check(args: argparse.Namespace) -> int:
    if not cached.enabled() or "-" in args.files:  # the standard input: read once, not cached
        return _full(args)
    options = {"schedule": bool(getattr(args, "schedule", False)), "root": getattr(args, "root", None),
               "robots": getattr(args, "robots", None), "set": list(getattr(args, "set", None) or []),
               "horizon": getattr(args, "horizon", None)}
    key, context = cached.keys("check", options, list(args.files))
    payload = cached.lookup(key) if key is not None else None
    if payload is not None:
        return cached.replay(payload)

    def run() -> tuple[int, None, int]:
        status = _full(args)
        return status, None, status

    return cached.compute(key, run, context)
