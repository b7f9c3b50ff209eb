"""The recognizer: WAV reading (rates, channels, sample formats), espeak-ng commands recognized with the
knowledge's grammar, silence / noise / out-of-grammar speech not accepted, bad files, the recognize CLI."""
import io
import json
import shutil
import subprocess
import sys
import wave
from pathlib import Path

import numpy as np
import pytest
from scipy.io import wavfile

from nifti_dialogue.kb import Knowledge

pytest.importorskip("pocketsphinx")
from nifti_dialogue.recognizer import (AudioError, Recognizer, read_wav, reduce_noise,  # noqa: E402
                                       to_16k_mono)

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "recognize"
KB = {"robot": {"x": 0.0, "y": 0.0, "yaw": 0.0, "region": 1}, "start_region": 1,
      "regions": [{"id": 1, "x": 0.0, "y": 0.0}, {"id": 2, "x": 8.0, "y": 0.0}, {"id": 3, "x": 8.0, "y": 8.0}],
      "objects": [{"id": "car_1", "type": "car", "color": "red", "x": 5.0, "y": 2.0, "region": 2},
                  {"id": "container_1", "type": "container", "color": "green", "x": 6.0, "y": 7.0, "region": 3}]}
COMMANDS = ["go to the red car", "explore region two", "where are you", "cancel the task"]
needs_espeak = pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="needs espeak-ng")


def wav_bytes(samples, rate, sampwidth=2):
    """PCM WAV bytes through the wave module; samples frames x channels of ints for that width."""
    samples = np.asarray(samples)
    channels = 1 if samples.ndim == 1 else samples.shape[1]
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(channels)
        w.setsampwidth(sampwidth)
        w.setframerate(rate)
        if sampwidth == 3:
            v = samples.astype(np.int32).reshape(-1)
            raw = np.stack([v & 0xFF, (v >> 8) & 0xFF, (v >> 16) & 0xFF], axis=1).astype(np.uint8).tobytes()
        else:
            raw = samples.astype({1: np.uint8, 2: "<i2", 4: "<i4"}[sampwidth]).tobytes()
        w.writeframes(raw)
    return buf.getvalue()


def tone(rate, seconds=0.5, freq=440.0):
    t = np.arange(int(rate * seconds)) / rate
    return 0.5 * np.sin(2 * np.pi * freq * t)


# --- reading WAV ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("rate", [8000, 16000, 22050, 44100, 48000])
def test_any_rate_is_16k(rate):
    out = read_wav(wav_bytes(np.round(tone(rate) * 32767), rate))
    assert out.dtype == np.int16 and abs(len(out) - 8000) <= 2
    assert 0.45 < np.abs(out).max() / 32767 < 0.55  # amplitude kept through the resampler


@pytest.mark.parametrize("width,scale,offset", [(1, 127, 128), (2, 32767, 0), (3, 8388607, 0), (4, 2147483647, 0)])
def test_pcm_widths_and_stereo(width, scale, offset):
    mono = np.round(tone(22050) * scale) + offset
    stereo = np.stack([mono, mono], axis=1)
    for data in (mono, stereo):
        out = read_wav(wav_bytes(data, 22050, width))
        assert abs(len(out) - 8000) <= 2 and 0.45 < np.abs(out).max() / 32767 < 0.55


def test_float_wav_and_files(tmp_path):
    path = tmp_path / "float.wav"
    wavfile.write(path, 44100, np.stack([tone(44100), -tone(44100)], axis=1).astype(np.float32))
    out = read_wav(path)  # stereo in antiphase averages to silence
    assert abs(len(out) - 8000) <= 2 and np.abs(out).max() < 50
    wavfile.write(path, 32000, tone(32000).astype(np.float32))
    assert 0.45 < np.abs(read_wav(str(path))).max() / 32767 < 0.55
    with open(path, "rb") as f:
        assert len(read_wav(f)) == len(read_wav(path))


def test_not_a_wav_is_a_clear_error(tmp_path):
    text = tmp_path / "notes.wav"
    text.write_text("this is not audio at all, just text pretending to be a WAV file\n")
    with pytest.raises(AudioError, match="not a WAV file"):
        read_wav(text)
    with pytest.raises(AudioError, match="not a WAV file"):
        read_wav(b"\x00\x01garbage bytes that are not RIFF")
    with pytest.raises(AudioError, match="no such file"):
        read_wav(tmp_path / "missing.wav")
    truncated = wav_bytes(np.zeros(1000), 16000)[:30]
    with pytest.raises(AudioError):
        read_wav(truncated)


def test_to_16k_mono_checks_its_input():
    with pytest.raises(AudioError):
        to_16k_mono(np.zeros((10, 2, 2)), 16000)
    with pytest.raises(AudioError):
        to_16k_mono(np.zeros(10), 0)
    assert len(to_16k_mono(np.zeros(0, np.int16), 44100)) == 0


def test_noise_reduction_keeps_clean_audio_and_lowers_noise():
    rng = np.random.default_rng(0)
    speechlike = np.round(tone(16000, 2.0) * 20000 * (np.arange(32000) % 8000 < 5000)).astype(np.int16)
    assert np.abs(reduce_noise(speechlike).astype(int) - speechlike).max() < 200
    noise = rng.normal(0, 2000, 32000)
    noisy = np.clip(speechlike + noise, -32768, 32767).astype(np.int16)
    gaps = np.arange(32000) % 8000 >= 5500  # where there is only noise
    assert np.std(reduce_noise(noisy)[gaps]) < 0.6 * np.std(noisy[gaps])


# --- recognition ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def recognizer():
    return Recognizer(Knowledge.from_json(KB))


@pytest.fixture(scope="module")
def speech(tmp_path_factory):
    """espeak-ng commands at its native 22050 Hz mono, and a 22050 Hz stereo copy of the first."""
    if shutil.which("espeak-ng") is None:
        pytest.skip("needs espeak-ng")
    folder = tmp_path_factory.mktemp("speech")
    out = {}
    for i, text in enumerate(COMMANDS + ["the weather is nice today isn't it"]):
        path = folder / ("u%d.wav" % i)
        subprocess.run(["espeak-ng", "-v", "en-us", "-s", "150", "-w", str(path), text], check=True)
        out[text] = path
    rate, mono = wavfile.read(out[COMMANDS[0]])
    assert rate == 22050
    stereo = folder / "stereo.wav"
    wavfile.write(stereo, rate, np.stack([mono, (mono * 0.8).astype(np.int16)], axis=1))
    out["stereo"] = stereo
    return out


@needs_espeak
def test_commands_are_recognized(recognizer, speech):
    for text in COMMANDS:
        r = recognizer.recognize(speech[text])
        assert (r.text, r.in_grammar, r.accepted) == (text, True, True), (text, r)
        assert 0.5 <= r.confidence <= 1.0 and r.duration > 0.3


@needs_espeak
def test_stereo_22050_and_bytes(recognizer, speech):
    r = recognizer.recognize(speech["stereo"])
    assert r.text == COMMANDS[0] and r.accepted
    assert recognizer.recognize(speech["stereo"].read_bytes()).text == COMMANDS[0]


@needs_espeak
def test_out_of_grammar_speech_is_not_accepted(recognizer, speech):
    r = recognizer.recognize(speech["the weather is nice today isn't it"])
    assert not r.accepted and r.confidence < recognizer.min_confidence


def test_silence_noise_and_empty_are_not_accepted(recognizer):
    rng = np.random.default_rng(1)
    cases = {"silence": np.zeros(32000, np.int16), "hum": np.full(16000, 30, np.int16),
             "white noise": np.round(rng.normal(0, 3000, 32000)).astype(np.int16),
             "clicks": (np.arange(32000) % 4000 == 0).astype(np.int16) * 20000,
             "empty": np.zeros(0, np.int16), "tiny": np.array([5000, -5000], np.int16)}
    for name, samples in cases.items():
        r = recognizer.recognize(samples)
        assert not r.accepted, name
        assert 0.0 <= r.confidence < recognizer.min_confidence, name
        if name in ("silence", "hum", "empty", "tiny"):
            assert (r.text, r.confidence) == ("", 0.0), name
    assert recognizer.recognize(wav_bytes(np.zeros(0), 16000)).text == ""
    assert recognizer.recognize(b"") == recognizer.recognize(np.zeros(0, np.int16))
    with pytest.raises(AudioError):
        recognizer.recognize(b"definitely not a wav")


@needs_espeak
def test_grammar_follows_the_knowledge(speech, tmp_path):
    r = Recognizer(None)
    key = r.grammar_key
    assert not r.set_knowledge(None) and r.grammar_key == key  # same vocabulary: no rebuild
    assert not r.in_grammar("go to the red car")
    assert r.recognize(speech[COMMANDS[0]]).text != COMMANDS[0]  # no red object, no region 2 known
    assert r.set_knowledge(Knowledge.from_json(KB)) and r.grammar_key != key
    assert r.in_grammar("go to the red car") and r.recognize(speech[COMMANDS[0]]).text == COMMANDS[0]
    moved = dict(KB, objects=[dict(o, x=o["x"] + 1.0) for o in KB["objects"]])
    assert not r.set_knowledge(Knowledge.from_json(moved))
    assert r.in_grammar("explore region two") and not r.in_grammar("go to the") and not r.in_grammar("")


# --- the CLI -------------------------------------------------------------------------------------------
@needs_espeak
def test_cli_prints_json_lines_and_fails_on_bad_files(speech, tmp_path):
    kb = tmp_path / "kb.json"
    kb.write_text(json.dumps(KB))
    bad = tmp_path / "bad.wav"
    bad.write_bytes(b"not a wav file")
    out = subprocess.run([sys.executable, str(SCRIPT), "--kb", str(kb), str(speech["stereo"]), str(bad),
                          str(speech["cancel the task"])], capture_output=True, text=True, timeout=120)
    lines = [json.loads(line) for line in out.stdout.splitlines()]
    assert out.returncode == 1 and "Traceback" not in out.stderr
    assert [line["wav"] for line in lines] == [str(speech["stereo"]), str(bad), str(speech["cancel the task"])]
    assert lines[0]["text"] == COMMANDS[0] and lines[0]["accepted"] is True and 0 <= lines[0]["confidence"] <= 1
    assert "error" in lines[1] and "not a WAV file" in lines[1]["error"]
    assert lines[2]["text"] == "cancel the task"
    ok = subprocess.run([sys.executable, str(SCRIPT), str(speech["where are you"])], capture_output=True,
                        text=True, timeout=120)
    assert ok.returncode == 0 and json.loads(ok.stdout)["text"] == "where are you"  # no --kb: still a grammar


def test_cli_bad_knowledge_base(tmp_path):
    kb = tmp_path / "kb.json"
    kb.write_text("{not json")
    out = subprocess.run([sys.executable, str(SCRIPT), "--kb", str(kb), "x.wav"], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 2 and "knowledge base" in out.stderr and "Traceback" not in out.stderr
