"""A protocol run on a droplet object: the engine's stepper, the states it recorded, and what the
droplet keeps when it finishes (final state, shape keys per state, state table, plot).

The engine's ``Protocol`` relaxes the droplet at each volume in turn, starting from the previous
state; ``ProtocolRun.step`` does one solver step of it and keeps the Droplet of every state the
protocol records (its ``state`` at that moment), so that each can be baked to a shape key. The
modal operator drives ``step`` on a timer; a script runs it to the end at once.
"""
from __future__ import annotations

import json
import math

from .. import bake, display, engine_link, records, settings, snapshot, store
from ..limits import InputError
from . import plot_image
from .properties import SETTINGS

MAX_VOLUMES = 1000


def parse_volumes(text: str) -> list[float]:
    """Volumes from "V0,V1,..." (finite, > 0, at most MAX_VOLUMES); InputError naming ``volumes``."""
    parts = [p.strip() for p in text.replace(";", ",").split(",") if p.strip()]
    if not parts:
        raise InputError("volumes must list at least one volume, e.g. volumes=\"1,1.5,2\"")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise InputError(f"volumes must be comma-separated numbers, got {text!r}") from None
    bad = [v for v in values if not (math.isfinite(v) and v > 0)]
    if bad:
        raise InputError(f"volumes must be finite numbers > 0, got {bad[0]!r}")
    if len(values) > MAX_VOLUMES:
        raise InputError(f"volumes: at most {MAX_VOLUMES} volumes, got {len(values)}")
    return values


def volume_range(start: float, end: float, count: int) -> list[float]:
    """``count`` volumes evenly spaced from ``start`` to ``end`` (checked like parse_volumes)."""
    if not 1 <= count <= MAX_VOLUMES:
        raise InputError(f"count must be an integer from 1 to {MAX_VOLUMES}, got {count}")
    for name, v in (("volume_start", start), ("volume_end", end)):
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"{name} must be a finite number > 0, got {v!r}")
    if count == 1:
        return [float(start)]
    return [start + (end - start) * k / (count - 1) for k in range(count)]


class ProtocolRun:
    """The engine's Protocol on the droplet ``obj`` with the object's physics and solver settings."""

    def __init__(self, obj, volumes: list[float]):
        drop = settings.with_settings(obj, store.load(obj))
        options = settings.solver_options(obj)
        if options.get("method") == "default":  # the engine's default; its hysteresis stepper takes no method
            options.pop("method")
        try:
            self.protocol = engine_link.load("droplet.protocol").Protocol(drop, volumes, **options)
        except ValueError as exc:
            raise InputError(str(exc)) from None
        self.volumes = volumes
        self.captured: list = []  # the Droplet of each recorded state

    @property
    def done(self) -> bool:
        return self.protocol.done

    @property
    def progress(self) -> float:
        return 1.0 if self.protocol.done else float(self.protocol.progress)

    # what the Run panel and the running registry read of a session
    @property
    def stepper(self):
        return self

    @property
    def steps(self) -> int:
        return len(self.protocol.states)

    @property
    def max_steps(self) -> int:
        return len(self.volumes)

    residual = None  # the Run panel shows a residual for relaxations only
    tol = None

    def step(self) -> bool:
        """One solver step of the protocol; False once it is done."""
        if self.protocol.done:
            return False
        self.protocol.step()
        while len(self.captured) < len(self.protocol.states):
            self.captured.append(self.protocol.state)
        return True

    def run(self) -> None:
        while self.step():
            pass

    def status(self) -> str:
        n = len(self.protocol.states)
        head = f"Droplet protocol: state {n} of {len(self.volumes)} ({100 * self.progress:.0f} %)"
        if n:
            last = self.protocol.states[-1]
            head += f" | V {last['volume']:.6g} | contact angle {plot_image._stat(last, 'contact_angle_deg'):.2f} deg"
        return head + " | Esc or right-click cancels"


def capture(obj) -> dict:
    """What a protocol run changes on ``obj`` (for Esc): the relax snapshot and the protocol table."""
    p = obj.droplet_protocol
    return {"droplet": snapshot.capture(obj),
            "protocol": {name: getattr(p, name) for name in ("table", "jumps", "message", *SETTINGS)}}


def restore(obj, snap: dict) -> None:
    snapshot.restore(obj, snap["droplet"])
    p = obj.droplet_protocol
    for name, value in snap["protocol"].items():
        setattr(p, name, value)


def states_of(obj) -> list[dict]:
    text = obj.droplet_protocol.table
    if not text:
        return []
    try:
        states = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"Droplet {obj.name!r}: its stored protocol table is damaged ({exc})") from None
    if not isinstance(states, list):
        raise InputError(f"Droplet {obj.name!r}: its stored protocol table is damaged (not a list)")
    return states


def jumps_of(obj) -> list:
    text = obj.droplet_protocol.jumps
    try:
        return json.loads(text) if text else []
    except json.JSONDecodeError as exc:
        raise InputError(f"Droplet {obj.name!r}: its stored protocol jumps are damaged ({exc})") from None


def commit(obj, run: ProtocolRun, scene, frames_per_state: int) -> None:
    """Keep the finished protocol on the droplet: the last state (shown, statistics), one shape key
    per recorded state on the timeline, the state table and jumps, and the plot image."""
    p = run.protocol
    if not p.states:
        raise InputError("the protocol recorded no state")
    final = p.state
    bake.clear(obj)
    store.save(obj, final)
    display.show(obj, final)
    message = p.message or ("protocol done" if p.converged else "protocol: not every state converged")
    records.record_stats(obj, engine_link.droplet().diagnose(final), converged=bool(p.converged), message=message)
    frames = [store.tessellator(obj, s).update(s).vertices for s in run.captured]
    names = [f"{bake.KEY_PREFIX}state {k} V {s['volume']:.6g}" for k, s in enumerate(p.states)]
    bake.write(obj, frames, names, scene.frame_start, frames_per_state)
    scene.frame_end = max(scene.frame_end, scene.frame_start + frames_per_state * (len(frames) - 1))
    settings_ = obj.droplet_protocol
    settings_.table = json.dumps(p.states)
    settings_.jumps = json.dumps(list(p.jumps))
    settings_.message = message
    plot_image.write(obj, p.states, p.jumps)
