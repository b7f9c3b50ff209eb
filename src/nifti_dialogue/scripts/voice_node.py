#!/usr/bin/env python3
"""Voice node: speaks the robot's dialogue turns with espeak-ng, loud, and keeps every utterance as a WAV.

In: dialogue/robot (nifti_msgs/RobotTurn). Each turn is synthesized (nifti_dialogue.voice.synthesize) into
~audio_dir/<stamp>_<kind>_<slug>.wav (stamp: the turn's header stamp, else now, in s as 0000001234.567; kind:
report, answer, clarification or error; slug: the first words of the text), logged as one JSON line
{"wav", "text", "kind", "stamp", "peak_dbfs", "duration_s"} in ~audio_dir/utterances.jsonl, and played with
aplay when there is a sound card. The WAV is always written, with or without a card. Turns are spoken in the
order received by one worker thread (the callback only queues); a turn that fails (espeak-ng missing or
failing, a full disk) is logged as an error and the node goes on.

Parameters (defaults):
  ~voice       en-us   espeak-ng voice (espeak-ng --voices lists them; e.g. en-us+f3, en-gb)
  ~speed       160     words per minute (80..500)
  ~amplitude   200     espeak-ng amplitude (0..200; 200 is the loudest it makes)
  ~gain_db     null    null: normalize every utterance to peak at ~peak_dbfs; a number: that fixed gain in
                       dB instead (held below clipping)
  ~peak_dbfs   -0.5    dBFS peak of the normalized WAV (within 1 dB of full scale: loud)
  ~sample_rate null    null: espeak-ng's 22050 Hz; else resampled to it (e.g. 48000 for a card without 22050)
  ~audio_dir   $ROS_HOME/nifti_voice (~/.ros/nifti_voice without ROS_HOME)
  ~device      auto    auto: play on ALSA's default device when `aplay -l` lists a card; none: never play
                       (WAVs only); else an ALSA device for aplay -D, e.g. plughw:1,0
  ~queue_size  50      turns waiting to be spoken; beyond it the oldest waiting turn is dropped (logged)
"""
import os
import queue
import threading
import time

import rospy

from nifti_msgs.msg import RobotTurn
from nifti_dialogue.voice import AudioArchive, VoiceError, play, sound_card_available

KIND_NAMES = {RobotTurn.REPORT: "report", RobotTurn.ANSWER: "answer", RobotTurn.CLARIFICATION: "clarification",
              RobotTurn.ERROR: "error"}
_STOP = object()


def _optional_number(value, what):
    if value is None or (isinstance(value, str) and value.strip().lower() in ("", "null", "none")):
        return None
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError("%s must be a number or null, got %r" % (what, value)) from None


class VoiceNode:
    def __init__(self):
        ros_home = os.environ.get("ROS_HOME") or os.path.join(os.path.expanduser("~"), ".ros")
        audio_dir = rospy.get_param("~audio_dir", os.path.join(ros_home, "nifti_voice"))
        sample_rate = _optional_number(rospy.get_param("~sample_rate", None), "~sample_rate")
        self.archive = AudioArchive(
            audio_dir, voice=str(rospy.get_param("~voice", "en-us")), speed=int(rospy.get_param("~speed", 160)),
            amplitude=int(rospy.get_param("~amplitude", 200)),
            gain_db=_optional_number(rospy.get_param("~gain_db", None), "~gain_db"),
            peak_dbfs=float(rospy.get_param("~peak_dbfs", -0.5)),
            sample_rate=int(sample_rate) if sample_rate is not None else None)
        device = str(rospy.get_param("~device", "auto")).strip()
        self.play_enabled = device.lower() not in ("none", "off", "false", "")
        self.device = None if device.lower() == "auto" else device
        self.turns = queue.Queue(maxsize=max(1, int(rospy.get_param("~queue_size", 50))))
        card = sound_card_available()
        if self.play_enabled and not card:
            rospy.logwarn("voice: no sound card (aplay -l lists none): utterances go to %s only",
                          self.archive.audio_dir)
        rospy.loginfo("voice: %s, WAVs and utterances.jsonl in %s", "playing on %s" % (self.device or "the default "
                      "device") if self.play_enabled and card else "not playing", self.archive.audio_dir)
        self.worker = threading.Thread(target=self.speak_loop, name="voice", daemon=True)
        self.worker.start()
        rospy.on_shutdown(self.shutdown)
        self.sub = rospy.Subscriber("dialogue/robot", RobotTurn, self.on_turn, queue_size=20)

    def on_turn(self, msg):
        stamp = msg.header.stamp.to_sec() if not msg.header.stamp.is_zero() else rospy.get_time() or time.time()
        item = (msg.text, KIND_NAMES.get(msg.kind, "kind%d" % msg.kind), stamp)
        while True:
            try:
                self.turns.put_nowait(item)
                return
            except queue.Full:
                try:
                    dropped = self.turns.get_nowait()
                    rospy.logwarn("voice: too many turns waiting; not speaking %r", dropped[0])
                except queue.Empty:
                    pass

    def speak_loop(self):
        while True:
            item = self.turns.get()
            if item is _STOP:
                return
            text, kind, stamp = item
            try:
                entry = self.archive.record(text, kind, stamp)
            except ValueError as error:  # nothing to say (empty text) or a bad setting
                rospy.logwarn("voice: not speaking %r: %s", text, error)
                continue
            except (VoiceError, OSError) as error:
                rospy.logerr("voice: could not synthesize %r: %s", text, error)
                continue
            path = os.path.join(self.archive.audio_dir, entry["wav"])
            played = self.play_enabled and play(path, self.device)
            rospy.loginfo("voice: %s %r (%s, peak %s dBFS)", "said" if played else "wrote", entry["text"],
                          entry["wav"], entry["peak_dbfs"])

    def shutdown(self):
        try:
            self.turns.put_nowait(_STOP)
        except queue.Full:
            pass


def main():
    rospy.init_node("voice")
    try:
        VoiceNode()
    except ValueError as error:
        rospy.logfatal("voice: %s", error)
        raise SystemExit(1)
    rospy.spin()


if __name__ == "__main__":
    main()
