"""The modal relax operator's logic without Blender (engine.host.session): steps per tick within
the time budget, display reserve, cancel restores exactly, and a session reproduces a plain run."""
import numpy as np
import pytest

from engine.droplet import bump_perturbation, make_solver, spherical_cap
from engine.host import RelaxSession, TickBudget, status_text, tolerance_progress


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


class FakeStepper:
    """Steps that cost ``cost`` seconds of the fake clock; done after ``total`` steps."""

    def __init__(self, clock, cost, total, max_steps=100):
        self.clock, self.cost, self.total, self.max_steps = clock, cost, total, max_steps
        self.steps, self.done, self.state, self.message = 0, False, 0, "running"
        self.history = []

    def step(self):
        self.clock.t += self.cost
        self.steps += 1
        self.state = self.steps
        if self.steps >= self.total:
            self.done, self.message = True, "converged"
        self.history.append({"step": self.steps, "energy": 1.0 / self.steps, "volume_rel_error": 0.0,
                             "contact_angle_deg": 90.0})
        return self.history[-1]


def session(cost, total, display=0.0, budget=0.030, max_steps=100):
    clock = Clock()
    stepper = FakeStepper(clock, cost, total, max_steps)
    shown = []

    def show(state):
        clock.t += display
        shown.append(state)
    return RelaxSession(stepper, show, capture=lambda: None, restore=lambda s: None, budget_s=budget,
                        clock=clock), shown


def test_as_many_steps_as_fit_in_the_budget():
    # 7 ms steps in a 30 ms tick: after 4 steps (28 ms) a fifth would end at 35 ms > 30 ms
    s, shown = session(cost=0.007, total=1000)
    assert s.tick().steps == 4
    assert shown == [4]  # one display update per tick, of the newest state


def test_display_time_is_reserved_in_the_next_tick():
    # the display took 5 ms: the next tick has 25 ms for steps, 3 x 7 = 21 fits, 28 does not
    s, _ = session(cost=0.007, total=1000, display=0.005)
    first, second = s.tick(), s.tick()
    assert (first.steps, second.steps) == (4, 3)
    assert s.budget.reserve_s == pytest.approx(0.005)


def test_a_step_longer_than_the_budget_still_advances_one_per_tick():
    s, _ = session(cost=0.050, total=1000)
    assert [s.tick().steps for _ in range(3)] == [1, 1, 1]


def test_run_stops_at_done_and_progress_reaches_one():
    s, shown = session(cost=0.001, total=45, max_steps=100)
    reports, progress = [], []
    while not s.done:
        reports.append(s.tick())
        progress.append(s.progress)
    assert sum(r.steps for r in reports) == 45 and reports[-1].done
    assert s.stepper.steps == 45
    assert [rec["step"] for r in reports for rec in r.records] == list(range(1, 46))  # each tick its own
    assert all(b >= a for a, b in zip(progress, progress[1:])) and progress[-1] == 1.0
    assert s.tick().steps == 0  # a finished session does nothing


def test_cancel_restores_exactly_what_capture_saw():
    mesh = {"co": np.random.default_rng(1).random((50, 3)).astype(np.float32)}
    original = mesh["co"].copy()
    stepper = make_solver(bump_perturbation(spherical_cap(10), 0.05, 0.3), max_steps=50)

    def show(drop):  # the host writes the new state: here, a fake mesh
        mesh["co"] = (mesh["co"] + np.float32(drop.points[1, 0, 2])).astype(np.float32)

    def capture():
        return {"co": mesh["co"].copy()}

    def restore(snap):
        mesh["co"] = snap["co"]

    s = RelaxSession(stepper, show, capture, restore)
    s.tick()
    s.tick()
    assert not np.array_equal(mesh["co"], original)
    s.cancel()
    assert s.done and s.cancelled
    assert mesh["co"].dtype == np.float32 and np.array_equal(mesh["co"], original)


def test_session_reproduces_a_plain_run_bit_for_bit():
    start = bump_perturbation(spherical_cap(12), 0.04, 0.3)
    plain = make_solver(start, max_steps=200).run()
    s = RelaxSession(make_solver(start, max_steps=200), show=lambda d: None, capture=lambda: None,
                     restore=lambda snap: None, budget_s=0.002)
    ticks = 0
    while not s.done:
        s.tick()
        ticks += 1
    assert s.stepper.steps == plain.steps and s.stepper.converged == plain.converged
    assert ticks > 1  # it really was sliced
    np.testing.assert_array_equal(s.stepper.state.points, plain.state.points)
    assert [r.energy for r in s.stepper.history] == [r.energy for r in plain.history]


def test_tolerance_progress_is_the_log_residual_way_to_the_tolerance():
    # from 1e-1 down to tol 1e-7 is six decades: 1e-4 is half way, 1e-6 five sixths
    assert tolerance_progress([1e-1, 1e-2, 1e-4], 1e-7) == pytest.approx(0.5)
    assert tolerance_progress([1e-1, 1e-6], 1e-7) == pytest.approx(5 / 6)
    assert tolerance_progress([1e-1, 1e-4, 1e-3], 1e-7) == pytest.approx(0.5)  # never goes back
    assert tolerance_progress([1e-1, 1e-8], 1e-7) == 1.0 and tolerance_progress([1e-9], 1e-7) == 1.0
    assert tolerance_progress([1e-1, 2e-1], 1e-7) == 0.0 and tolerance_progress([], 1e-7) == 0.0


def test_a_real_run_shows_progress_towards_the_tolerance_not_the_step_limit():
    """A run that converges in a few dozen of 100000 allowed steps: the progress follows the
    residual (most of the way before the end), where steps / max_steps would read 0 %."""
    stepper = make_solver(bump_perturbation(spherical_cap(12), 0.04, 0.3), max_steps=100000, tol=1e-7)
    s = RelaxSession(stepper, show=lambda d: None, capture=lambda: None, restore=lambda snap: None)
    seen = []
    while not stepper.done:
        stepper.step()
        seen.append(s.progress)
    assert stepper.converged and stepper.steps < 1000
    assert all(b >= a for a, b in zip(seen, seen[1:])) and seen[-1] == 1.0
    residuals = [r.residual for r in stepper.history]
    half = next(i for i, r in enumerate(residuals) if r <= np.sqrt(residuals[0] * 1e-7))  # half way in log
    assert seen[half] >= 0.5 > seen[0] and seen[half] > 100 * stepper.steps / 100000
    assert s.residual == residuals[-1]


def test_status_text_shows_step_energy_volume_error_and_angle():
    text = status_text({"energy": 6.2831853, "volume_rel_error": 2e-16, "contact_angle_deg": 90.0001}, 12,
                       500)
    assert "step 12/500" in text and "E 6.2831853" in text and "2.0e-16" in text and "90.000" in text
    assert "Esc" in text
    assert "converged" in status_text({"energy": 1, "volume_rel_error": 0, "contact_angle_deg": 1}, 3, 9,
                                      "converged")
    assert "starting" in status_text(None, 0, 10)


def test_budget_must_be_positive():
    with pytest.raises(ValueError, match="budget_s"):
        TickBudget(0.0)
