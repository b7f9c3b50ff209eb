"""The dialogue manager: acts on what the operator said (posts tasks, interrupts, answers, asks back) and
turns perception and plan events into spoken reports.

ROS-free: the planner is any object with `post(task, arguments) -> (accepted, plan_id, reason)` and
`interrupt(reason) -> (ok, message)`; what the robot says goes to `say(text, kind)` with kind one of
REPORT, ANSWER, CLARIFICATION, ERROR (nifti_msgs/RobotTurn). `dialogue_node.py` wires it to ROS.
"""
import threading

from .kb import Knowledge
from .reports import DialogueHistory, ObjectReporter, PlanNarrator, readable_reason, report_interpretation
from .understanding import Conversation, DialogueParams

__all__ = ["DialogueManager", "REPORT", "ANSWER", "CLARIFICATION", "ERROR", "SPEAKER_OPERATOR", "SPEAKER_ROBOT"]

REPORT, ANSWER, CLARIFICATION, ERROR = 0, 1, 2, 3  # nifti_msgs/RobotTurn kinds
SPEAKER_OPERATOR, SPEAKER_ROBOT = 0, 1              # nifti_msgs/DialogueTurn speakers
_KIND_OF = {"task": ANSWER, "sequence": ANSWER, "control": ANSWER, "query": ANSWER, "clarify": CLARIFICATION,
            "refuse": ERROR}


class DialogueManager:
    def __init__(self, planner, say, clock, params=None, history_size=50, stable_updates=3, move_threshold=1.5,
                 reported=None):
        self.planner = planner
        self._say = say
        self.clock = clock
        self.lock = threading.RLock()
        self.conversation = Conversation(params or DialogueParams())
        self.history = DialogueHistory(history_size)
        self.kb = Knowledge()
        self.reporter = ObjectReporter(stable_updates=stable_updates, move_threshold=move_threshold,
                                       reported=reported)
        self.narrator = PlanNarrator(lambda: self.kb)
        self.running = None     # (plan_id, task, arguments) of the plan running now
        self.own_plans = set()  # plan ids the dialogue posted: their acceptance was already answered

    # --- knowledge --------------------------------------------------------------------------------------
    def set_knowledge(self, kb):
        with self.lock:
            self.kb = kb

    # --- the operator -----------------------------------------------------------------------------------
    def on_operator(self, text, source=0, point=None, selected=None):
        """Interpret one operator turn and act on it; returns the Interpretation."""
        with self.lock:
            result = self.conversation.interpret(text, self.kb, point, selected)
            self.history.add(SPEAKER_OPERATOR, text if isinstance(text, str) else "", self.clock(), source=source,
                             interpretation=result.summary())
            if result.kind == "task":
                self._post([(result.task, result.arguments)], result.say, result.interrupt)
            elif result.kind == "sequence":
                self._post([(t["task"], t["arguments"]) for t in result.tasks], result.say, result.interrupt)
            elif result.kind == "control" and result.control == "stop":
                self._stop()
            elif result.kind == "control" and result.control == "resume":
                self._post([(result.task, result.arguments)], result.say, False)
            else:
                self.say(result.say, _KIND_OF[result.kind])
            return result

    def _interrupt(self, reason):
        """Interrupt the running plan, remembered for "resume"; (ok, message) from the planner."""
        if self.running is not None:
            self.conversation.note_interrupted(self.running[1], self.running[2])
        return self.planner.interrupt(reason)

    def _stop(self):
        ok, message = self._interrupt("stopped by the operator")
        if ok:
            self.say("Stopping.", ANSWER)
        else:
            self.say("I am not doing anything that I could stop." if "no plan" in message else
                     f"I could not stop: {message}.", ANSWER if "no plan" in message else ERROR)

    def _post(self, tasks, said, interrupt):
        if interrupt:
            self._interrupt("replaced by the operator's new task")
        for i, (task, arguments) in enumerate(tasks):
            accepted, plan_id, reason = self.planner.post(task, list(arguments))
            if not accepted:
                done = f"I did the first {i} of your steps but " if i else ""
                self.say(f"Sorry, {done}I cannot {self.narrator.task_phrase(task, arguments)}: "
                         f"{readable_reason(reason)}.", ERROR)
                return False
            self.own_plans.add(plan_id)
        self.say(said, ANSWER)
        return True

    # --- the planner and perception ---------------------------------------------------------------------
    def on_plan(self, plan):
        """A nifti_msgs/Plan (by attribute name): remember what runs, and report its events."""
        with self.lock:
            if int(plan.status) == 1:
                self.running = (plan.plan_id, plan.task.task, list(plan.task.arguments))
            elif self.running is not None and self.running[0] == plan.plan_id:
                self.running = None
            for event in self.narrator.update(plan):
                if event.kind == "accepted" and plan.plan_id in self.own_plans:
                    continue
                self.say(event.text, REPORT)

    def on_objects(self, objects):
        """The localized objects (kb.Obj list): a spoken report for each new or corrected object."""
        with self.lock:
            types = {o.id: o.type for o in objects}
            for report in self.reporter.update(objects, self.kb):
                self.say(report.text, REPORT, report_interpretation(report, types.get(report.object_id, "object")))

    def say(self, text, kind, interpretation=""):
        """Says it; `interpretation` (history only): for an object report "found TYPE ID" or "corrected TYPE ID"."""
        self.history.add(SPEAKER_ROBOT, text, self.clock(), kind=kind, interpretation=interpretation)
        self._say(text, kind)
