"""Execution monitor (ROS-free): runs the plans the planner generates, one action at a time.

For each action, as soon as the one before it succeeded: check its preconditions against the current knowledge,
dispatch it to the robot, and at every tick read its state and check its deadline; when it succeeded, check
its expected effects, progress the situation and send the next action. On a failure the rest of the plan is
aborted with a reason, as in the original system; beyond it, a recoverable failure (a blocked or unreachable
passage, an object that moved, an effect that did not hold) re-plans the task once from the current state and
says so in the plan's notes. A node that left the graph (the segmentation changed) is a graph_changed failure:
the optional `remap(task, args) -> (args, note)` names the node that now covers the old one's place before
re-planning.

The planner is duck-typed (nifti_planner.engine.PrologEngine): plan(task, args, constraints=...) -> result with ok, steps
[(action, args, earliest_start, latest_end)], reason; check(action, args) -> (ok, reason); progress(action,
args, time, phase) with phase "start" or "end"; effects_hold(action, args) -> (ok, reason). The dispatcher
has dispatch(action, args, timeout) -> handle with poll() -> (state, reason, failure_kind) and cancel().
"""
import itertools
import math
from dataclasses import dataclass, field

PENDING, RUNNING, SUCCEEDED, FAILED, CANCELLED = range(5)  # as nifti_msgs/Plan and PlanStep
STATUS_NAMES = {PENDING: "pending", RUNNING: "running", SUCCEEDED: "succeeded", FAILED: "failed",
                CANCELLED: "cancelled"}
RECOVERABLE = ("blocked", "unreachable", "object_moved", "effect_not_reached", "graph_changed")


class TaskRefused(Exception):
    """The planner found no plan: the message says why (unknown node, inconsistent constraints, ...)."""


@dataclass
class Step:
    index: int
    action: str
    arguments: list
    earliest_start: float
    latest_end: float
    status: int = PENDING
    reason: str = ""
    started: float = math.nan
    succeeded_at: float = None  # when the robot reported success (effects are checked from then on)


@dataclass
class PlanRecord:
    plan_id: int
    task: str
    arguments: list
    steps: list
    status: int = PENDING
    reason: str = ""
    started: float = math.nan     # time the first step could start; steps' bounds are relative to it
    replans: int = 0
    notes: list = field(default_factory=list)
    constraints: list = field(default_factory=list)  # temporal constraints of the request

    @property
    def current_step(self):
        return next((s for s in self.steps or [] if s.status in (PENDING, RUNNING)), None)

    @property
    def finished(self):
        return self.status in (SUCCEEDED, FAILED, CANCELLED)


def _steps(raw, first_index=0):
    return [Step(first_index + i, str(action), [str(a) for a in args], float(earliest), float(latest))
            for i, (action, args, earliest, latest) in enumerate(raw)]


class ExecutionMonitor:
    def __init__(self, planner, dispatcher, clock, replan_limit=2, deadline_slack=30.0, effect_grace=2.0,
                 history_size=50, on_change=None, log=None, remap=None):
        self.planner = planner
        self.dispatcher = dispatcher
        self.clock = clock
        self.replan_limit = int(replan_limit)
        self.deadline_slack = float(deadline_slack)  # s past a step's latest end before it counts as late
        self.effect_grace = float(effect_grace)  # s an action's effects may take to show in the knowledge
        self.history_size = int(history_size)
        self.on_change = on_change or (lambda record: None)
        self.log = log or (lambda text: None)
        self.remap = remap
        self.current = None
        self.queue = []
        self.history = []
        self._handle = None
        self._ids = itertools.count(1)

    # --- requests -------------------------------------------------------------------------------------
    def submit(self, task, arguments, constraints=()):
        """Plans the task now when nothing runs (raises TaskRefused with the planner's reason, e.g. the violated
        temporal constraint); while a plan runs, the task is queued unplanned and planned from the state it
        finds when its turn comes. constraints: temporal constraints as the planner takes them."""
        if self.current is not None or self.queue:
            record = PlanRecord(next(self._ids), task, list(arguments), steps=None, constraints=list(constraints))
            record.notes.append("queued: planned when plan %d ends" % (self.queue or [self.current])[-1].plan_id)
            self.queue.append(record)
            self.on_change(record)
            return record
        result = self.planner.plan(task, list(arguments), constraints=list(constraints))
        if not result.ok:
            raise TaskRefused(result.reason)
        record = self.submit_steps(task, arguments, result.steps)
        record.constraints = list(constraints)
        return record

    def submit_steps(self, task, arguments, steps, first=False):
        """Queues given steps [(action, args, earliest_start, latest_end)] as a plan (direct control: first)."""
        record = PlanRecord(next(self._ids), task, list(arguments), _steps(steps))
        self.queue.insert(0 if first else len(self.queue), record)
        self.log("plan %d for %s%s: %s" % (record.plan_id, task, list(arguments), self.describe(record)))
        self.on_change(record)
        return record

    def interrupt(self, plan_id=0, reason="interrupted by the operator"):
        """Stops the current plan (plan_id 0 or its id) or drops a queued one; False when there is none."""
        if self.current is not None and plan_id in (0, self.current.plan_id):
            self._finish(self.current, CANCELLED, reason)
            return True
        for record in self.queue:
            if record.plan_id == plan_id:
                self.queue.remove(record)
                for step in record.steps or []:
                    step.status, step.reason = CANCELLED, reason
                record.status, record.reason = CANCELLED, reason
                self._remember(record)
                return True
        return False

    # --- the monitoring cycle -------------------------------------------------------------------------
    def tick(self):
        """One monitoring cycle; call at a regular rate."""
        if self.current is None:
            if not self.queue:
                return
            record = self.queue.pop(0)
            if record.steps is None:  # queued while another plan ran: planned now
                result = self.planner.plan(record.task, record.arguments, constraints=record.constraints)
                if not result.ok:
                    record.steps = []
                    record.status, record.reason = FAILED, "refused when its turn came: %s" % result.reason
                    return self._remember(record)
                record.steps = _steps(result.steps)
                self.log("plan %d for %s%s: %s" % (record.plan_id, record.task, record.arguments,
                                                   self.describe(record)))
            self.current = record
            self.current.status, self.current.started = RUNNING, self.clock()
            self.on_change(self.current)
        record = self.current
        step = record.current_step
        if step is None:
            return self._finish(record, SUCCEEDED, "all %d actions done" % len(record.steps))
        now = self.clock()
        if step.status == PENDING:
            # Steps run back to back: the earliest starts are the plan's expectation, not a wait.
            ok, reason = self.planner.check(step.action, step.arguments)
            if not ok:
                kind = "graph_changed" if "unknown_node" in reason else "precondition"
                return self._failed(record, step, "precondition of %s failed: %s" % (step.action, reason), kind)
            timeout = 0.0
            if math.isfinite(step.latest_end):
                timeout = max(1.0, record.started + step.latest_end + self.deadline_slack - now)
            self._handle = self.dispatcher.dispatch(step.action, step.arguments, timeout)
            self.planner.progress(step.action, step.arguments, now, "start")
            step.status, step.started = RUNNING, now
            self.log("plan %d: step %d %s%s dispatched" % (record.plan_id, step.index, step.action, step.arguments))
            return self.on_change(record)
        if step.succeeded_at is not None:  # done: waiting for the knowledge to show its effects
            return self._check_effects(record, step, now, step.reason)
        state, reason, kind = self._handle.poll()
        if state == RUNNING:
            if math.isfinite(step.latest_end) and now > record.started + step.latest_end + self.deadline_slack:
                self._handle.cancel()
                return self._failed(record, step, "%s missed its deadline (%.0f s after the plan start)"
                                    % (step.action, step.latest_end), "deadline")
            return
        self._handle = None
        if state != SUCCEEDED:
            return self._failed(record, step, "%s failed: %s" % (step.action, reason), kind or "failed")
        step.succeeded_at, step.reason = now, reason
        self._check_effects(record, step, now, reason)

    def _check_effects(self, record, step, now, reason):
        ok, why = self.planner.effects_hold(step.action, step.arguments)
        if not ok:
            if now - step.succeeded_at < self.effect_grace:
                return  # perception may lag the action's result by a moment
            kind = "graph_changed" if "unknown_node" in why else "effect_not_reached"
            return self._failed(record, step, "%s reported success but %s" % (step.action, why), kind)
        self.planner.progress(step.action, step.arguments, now, "end")
        step.status, step.reason = SUCCEEDED, reason
        self.log("plan %d: step %d %s done" % (record.plan_id, step.index, step.action))
        self.on_change(record)

    # --- failures and endings -------------------------------------------------------------------------
    def _failed(self, record, step, reason, kind):
        step.status, step.reason = FAILED, reason
        self.planner.progress(step.action, step.arguments, self.clock(), "end")
        if kind in RECOVERABLE and record.replans < self.replan_limit:
            record.replans += 1
            if kind == "graph_changed" and self.remap is not None:
                arguments, note = self.remap(record.task, record.arguments)
                if note:
                    record.arguments = list(arguments)
                    record.notes.append(note)
            result = self.planner.plan(record.task, record.arguments, constraints=record.constraints)
            if result.ok:
                done = [s for s in record.steps if s.status != PENDING]
                record.steps = done + _steps(result.steps, first_index=len(done))
                record.started = self.clock()
                note = "re-planned after: %s" % reason
                record.notes.append(note)
                self.log("plan %d: %s -> %s" % (record.plan_id, note, self.describe(record)))
                return self.on_change(record)
            reason = "%s; re-planning failed: %s" % (reason, result.reason)
        self._finish(record, FAILED, reason)

    def _finish(self, record, status, reason):
        if self._handle is not None and record is self.current:
            self._handle.cancel()
            self._handle = None
        for step in record.steps or []:
            if step.status in (PENDING, RUNNING):
                if step.status == RUNNING:
                    self.planner.progress(step.action, step.arguments, self.clock(), "end")
                step.status, step.reason = CANCELLED, reason
        record.status, record.reason = status, reason
        self.log("plan %d %s: %s" % (record.plan_id, STATUS_NAMES[status], reason))
        if record is self.current:
            self.current = None
        self._remember(record)

    def _remember(self, record):
        self.history.append(record)
        del self.history[:-self.history_size]
        self.on_change(record)

    @staticmethod
    def describe(record):
        if record.steps is None:
            return "(not planned yet)"
        return ", ".join("%s(%s)" % (s.action, ",".join(s.arguments)) for s in record.steps) or "(no actions)"
