#!/usr/bin/env python3
"""The speech node: spoken commands recognized with the grammar of the robot's current knowledge.

Service: ~recognize (nifti_msgs/Recognize): a WAV file's bytes (any sample rate and channel count) -> text,
confidence, accepted; success false with the reason in message when the bytes are not a WAV file. The
service only answers, unless ~publish_service_results is true: then its results are published as below.
Topics in: planner/knowledge (nifti_msgs/KnowledgeSnapshot): the grammar is rebuilt when its colours, types
or regions change; ~push_to_talk (std_msgs/Bool, only with ~device): true starts recording from the ALSA
device (arecord -D DEVICE -f S16_LE -r RATE -c 1), false stops it and recognizes what was said.
Topics out: dialogue/operator (nifti_msgs/OperatorTurn, source SOURCE_SPEECH): accepted text;
dialogue/robot (nifti_msgs/RobotTurn, kind CLARIFICATION): "Sorry, I did not catch that. Please say it
again." for a result that is not accepted (out of grammar, low confidence, nothing heard).

Parameters (defaults):
  ~min_confidence 0.5     accept a result at this confidence or above (recognizer.DEFAULT_MIN_CONFIDENCE)
  ~device ""              ALSA capture device for push-to-talk, e.g. "default" or "hw:0"; empty: no capture
  ~sample_rate 16000      Hz, the capture rate asked of arecord (the recognizer resamples to 16 kHz)
  ~max_record_seconds 20  a push-to-talk recording is stopped and recognized after this long
  ~publish true           publish push-to-talk results
  ~publish_service_results false   publish the service's results too
"""
import subprocess
import threading

import numpy as np
import rospy
from std_msgs.msg import Bool

from nifti_msgs.msg import KnowledgeSnapshot, OperatorTurn, RobotTurn
from nifti_msgs.srv import Recognize, RecognizeResponse

NOT_CAUGHT = "Sorry, I did not catch that. Please say it again."


class Capture:
    """One arecord process writing raw S16_LE mono samples to a pipe, read by a thread."""

    def __init__(self, device, rate):
        self.rate = rate
        self.chunks = []
        self.process = subprocess.Popen(["arecord", "-q", "-D", device, "-f", "S16_LE", "-r", str(rate), "-c", "1",
                                         "-t", "raw"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for chunk in iter(lambda: self.process.stdout.read(3200), b""):
            self.chunks.append(chunk)

    def failed(self, wait=0.3):
        """The error text when arecord exited within `wait` seconds with an error, else ''."""
        try:
            code = self.process.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            return ""
        if code == 0:
            return ""
        return self.process.stderr.read().decode("utf-8", "replace").strip() or "arecord exited with %d" % code

    def stop(self):
        """Stop recording; the samples (int16) recorded."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.reader.join(timeout=2.0)
        raw = b"".join(self.chunks)
        return np.frombuffer(raw[: len(raw) // 2 * 2], "<i2")


class SpeechNode:
    def __init__(self):
        from nifti_dialogue.recognizer import DEFAULT_MIN_CONFIDENCE, Recognizer

        p = rospy.get_param
        self.min_confidence = float(p("~min_confidence", DEFAULT_MIN_CONFIDENCE))
        self.device = str(p("~device", "") or "")
        self.sample_rate = int(p("~sample_rate", 16000))
        self.max_record_seconds = float(p("~max_record_seconds", 20.0))
        self.publish = bool(p("~publish", True))
        self.publish_service_results = bool(p("~publish_service_results", False))
        self.recognizer = Recognizer(None, min_confidence=self.min_confidence)
        self.lock = threading.Lock()
        self.capture = None
        self.capture_timer = None
        self.capture_broken = False
        self.operator_pub = rospy.Publisher("dialogue/operator", OperatorTurn, queue_size=10)
        self.robot_pub = rospy.Publisher("dialogue/robot", RobotTurn, queue_size=10)
        rospy.Subscriber("planner/knowledge", KnowledgeSnapshot, self.on_knowledge, queue_size=1)
        rospy.Service("~recognize", Recognize, self.on_recognize)
        if self.device:
            rospy.Subscriber("~push_to_talk", Bool, self.on_push_to_talk, queue_size=10)
            rospy.loginfo("speech: push-to-talk on %s at %d Hz", self.device, self.sample_rate)
        else:
            rospy.loginfo("speech: no ~device, push-to-talk off; serving ~recognize")
        rospy.loginfo("speech: ready (grammar %s)", self.recognizer.grammar_key)

    # --- knowledge ------------------------------------------------------------------------------------
    def on_knowledge(self, msg):
        from nifti_dialogue.kb import Knowledge

        try:
            if self.recognizer.set_knowledge(Knowledge.from_snapshot(msg)):
                rospy.loginfo("speech: grammar %s for knowledge revision %d", self.recognizer.grammar_key,
                              msg.revision)
        except Exception as error:  # keep the grammar we had
            rospy.logwarn_throttle(10, "speech: knowledge revision %d not used: %s", msg.revision, error)

    # --- service --------------------------------------------------------------------------------------
    def on_recognize(self, req):
        from nifti_dialogue.recognizer import AudioError

        try:
            result = self.recognizer.recognize(bytes(bytearray(req.wav)))
        except AudioError as error:
            return RecognizeResponse(success=False, message=str(error))
        except Exception as error:  # never die on a request
            rospy.logerr("speech: recognition failed: %s", error)
            return RecognizeResponse(success=False, message="recognition failed: %s" % error)
        if self.publish_service_results:
            self.publish_result(result)
        return RecognizeResponse(success=True, text=result.text, confidence=float(result.confidence),
                                 accepted=bool(result.accepted), message=self.describe(result))

    # --- push-to-talk ---------------------------------------------------------------------------------
    def on_push_to_talk(self, msg):
        if msg.data:
            self.start_recording()
        else:
            self.stop_recording()

    def start_recording(self):
        with self.lock:
            if self.capture is not None or self.capture_broken:
                return
            try:
                capture = Capture(self.device, self.sample_rate)
            except OSError as error:
                self.capture_broken = True
                rospy.logerr("speech: cannot run arecord (%s): push-to-talk off, ~recognize still served", error)
                return
            problem = capture.failed()
            if problem:
                self.capture_broken = True
                rospy.logerr("speech: arecord -D %s failed (%s): push-to-talk off, ~recognize still served",
                             self.device, problem)
                return
            self.capture = capture
            self.capture_timer = threading.Timer(self.max_record_seconds, self.stop_recording)
            self.capture_timer.daemon = True
            self.capture_timer.start()

    def stop_recording(self):
        with self.lock:
            capture, self.capture = self.capture, None
            if self.capture_timer is not None:
                self.capture_timer.cancel()
                self.capture_timer = None
        if capture is None:
            return
        from nifti_dialogue.recognizer import to_16k_mono

        samples = capture.stop()
        try:
            result = self.recognizer.recognize(to_16k_mono(samples, capture.rate))
        except Exception as error:
            rospy.logerr("speech: recognition failed: %s", error)
            return
        rospy.loginfo("speech: %s", self.describe(result))
        if self.publish:
            self.publish_result(result)

    # --- outputs --------------------------------------------------------------------------------------
    @staticmethod
    def describe(result):
        if not result.text:
            return "nothing recognized (%.1f s of audio)" % result.duration
        return "%r confidence %.2f %s%s" % (result.text, result.confidence,
                                            "accepted" if result.accepted else "not accepted",
                                            "" if result.in_grammar else " (not a complete command)")

    def publish_result(self, result):
        now = rospy.Time.now()
        if result.accepted:
            turn = OperatorTurn(text=result.text, source=OperatorTurn.SOURCE_SPEECH)
            turn.header.stamp = now
            self.operator_pub.publish(turn)
        else:
            turn = RobotTurn(text=NOT_CAUGHT, kind=RobotTurn.CLARIFICATION)
            turn.header.stamp = now
            self.robot_pub.publish(turn)

    def shutdown(self):
        with self.lock:
            capture, self.capture = self.capture, None
        if capture is not None:
            capture.stop()


def main():
    rospy.init_node("speech")
    try:
        node = SpeechNode()
    except Exception as error:  # pocketsphinx missing or its model broken
        rospy.logfatal("speech: cannot start the recognizer: %s", error)
        raise SystemExit(1)
    rospy.on_shutdown(node.shutdown)
    rospy.spin()


if __name__ == "__main__":
    main()
