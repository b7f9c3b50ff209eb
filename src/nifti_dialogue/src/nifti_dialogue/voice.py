"""The robot's voice: espeak-ng into a loud WAV, played on the sound card when there is one.

ROS-free. `synthesize` runs espeak-ng (argument lists, never a shell; the text goes on stdin, so text that
starts with '-' is spoken, not read as an option), then scales the samples so that the WAV peaks at
`peak_dbfs` (default -0.5 dBFS: loud, without clipping), or by a fixed `gain_db` held below clipping.
`AudioArchive` keeps every utterance as `<stamp>_<kind>_<slug>.wav` plus a line of `utterances.jsonl`.
Levels are dB relative to full scale with full scale 32768, as `sox FILE -n stats` prints "Pk lev dB".
"""
import array
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import unicodedata
import wave

__all__ = ["synthesize", "check_settings", "play", "wav_peak_dbfs", "wav_duration", "sound_card_available",
           "clean_text", "slug", "utterance_name", "AudioArchive", "VoiceError", "MAX_TEXT_CHARS", "ESPEAK"]

ESPEAK = "espeak-ng"
MAX_TEXT_CHARS = 600
"""Longer text is cut at a word boundary: a report is a sentence or two, not a document."""
_VOICE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_+\-/.]{0,63}$")
_FULL_SCALE = 32768.0
_TYPECODES = {2: "h", 4: "i"}


class VoiceError(RuntimeError):
    """espeak-ng (or sox) failed, or wrote no usable audio."""


def clean_text(text, max_chars=MAX_TEXT_CHARS) -> str:
    """The text as data: control and format characters (NUL, escape sequences' ESC, bidi marks, ...) become
    spaces, whitespace is collapsed, and the length is capped at a word boundary."""
    chars = [" " if unicodedata.category(c) in ("Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp") else c
             for c in str(text)]
    text = " ".join("".join(chars).split())
    if len(text) > max_chars:
        cut = text[:max_chars]
        text = (cut.rsplit(" ", 1)[0] if " " in cut[max_chars // 2:] else cut).rstrip()
    return text


def _read_samples(path):
    """(samples as array, sample width in bytes, frame rate, channels) of a PCM WAV."""
    try:
        with wave.open(str(path), "rb") as w:
            width, rate, channels, frames = w.getsampwidth(), w.getframerate(), w.getnchannels(), w.getnframes()
            data = w.readframes(frames)
    except (wave.Error, EOFError) as error:
        raise VoiceError(f"{path}: not a PCM WAV: {error}") from None
    if width not in _TYPECODES:
        raise VoiceError(f"{path}: {8 * width}-bit samples; 16 or 32-bit PCM expected")
    samples = array.array(_TYPECODES[width])
    samples.frombytes(data[:len(data) - len(data) % width])
    if sys.byteorder == "big":
        samples.byteswap()
    return samples, width, rate, channels


def _write_samples(path, samples, width, rate, channels):
    out = array.array(samples.typecode, samples)
    if sys.byteorder == "big":
        out.byteswap()
    with wave.open(str(path), "wb") as w:
        w.setnchannels(channels)
        w.setsampwidth(width)
        w.setframerate(rate)
        w.writeframes(out.tobytes())


def _peak_dbfs(samples, width):
    peak = max((abs(s) for s in samples), default=0)
    full_scale = _FULL_SCALE if width == 2 else 2.0 ** 31
    return 20.0 * math.log10(peak / full_scale) if peak else -math.inf


def wav_peak_dbfs(path) -> float:
    """The peak sample level of a WAV in dBFS (-inf for silence), as sox's "Pk lev dB"."""
    samples, width, _, _ = _read_samples(path)
    return _peak_dbfs(samples, width)


def wav_duration(path) -> float:
    with wave.open(str(path), "rb") as w:
        return w.getnframes() / float(w.getframerate())


def _scaled(samples, width, factor):
    top = 2 ** (8 * width - 1)
    return array.array(samples.typecode, (max(-top, min(top - 1, int(round(s * factor)))) for s in samples))


def check_settings(voice="en-us", speed=160, amplitude=200, gain_db=None, peak_dbfs=-0.5, sample_rate=None):
    """(voice, speed, amplitude) checked; ValueError for a setting synthesize cannot use."""
    voice = str(voice)
    if not _VOICE_NAME.match(voice):
        raise ValueError(f"bad espeak-ng voice name {voice!r}")
    speed, amplitude = int(speed), int(amplitude)
    if not 80 <= speed <= 500:
        raise ValueError(f"speed must be 80..500 words per minute, got {speed}")
    if not 0 <= amplitude <= 200:
        raise ValueError(f"amplitude must be 0..200, got {amplitude}")
    if gain_db is None and not (math.isfinite(float(peak_dbfs)) and float(peak_dbfs) <= 0.0):
        raise ValueError(f"peak_dbfs must be <= 0, got {peak_dbfs}")
    if gain_db is not None and not math.isfinite(float(gain_db)):
        raise ValueError(f"gain_db must be finite, got {gain_db}")
    if sample_rate is not None and not 8000 <= int(sample_rate) <= 192000:
        raise ValueError(f"sample_rate must be 8000..192000 Hz, got {sample_rate}")
    return voice, speed, amplitude


def synthesize(text, path, voice="en-us", speed=160, amplitude=200, gain_db=None, peak_dbfs=-0.5,
               sample_rate=None, timeout_s=60.0):
    """Speak `text` into the WAV `path`; returns (path, peak_dbfs_measured, duration_s).

    gain_db None: the samples are scaled so that the WAV peaks at peak_dbfs (<= 0); else they are scaled by
    gain_db, less where that would clip (the peak then sits just under full scale). sample_rate: resampled
    with sox (espeak-ng writes 22050 Hz). Raises ValueError for text with nothing to say or bad settings,
    VoiceError when espeak-ng fails."""
    text = clean_text(text)
    if not any(c.isalnum() for c in text):
        raise ValueError("nothing to say: the text has no letters or digits")
    voice, speed, amplitude = check_settings(voice, speed, amplitude, gain_db, peak_dbfs, sample_rate)
    if shutil.which(ESPEAK) is None:
        raise VoiceError(f"{ESPEAK} is not installed")

    path = str(path)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, raw = tempfile.mkstemp(prefix=".voice_", suffix=".wav", dir=folder)
    os.close(fd)
    try:
        _run([ESPEAK, "-b", "1", "-v", voice, "-s", str(speed), "-a", str(amplitude), "-w", raw, "--stdin"],
             text.encode("utf-8"), timeout_s, "espeak-ng")
        resample_gain_db = 0.0  # resampling overshoots near full scale: done with headroom, given back below
        if sample_rate is not None:
            with wave.open(raw, "rb") as w:
                rate = w.getframerate()
            if rate != int(sample_rate):
                resampled = raw[:-4] + f"_{int(sample_rate)}.wav"
                resample_gain_db = -6.0
                try:
                    _run(["sox", "-D", raw, resampled, "gain", str(resample_gain_db), "rate", str(int(sample_rate))],
                         None, timeout_s, "sox")
                    os.replace(resampled, raw)
                finally:
                    if os.path.exists(resampled):
                        os.unlink(resampled)
        samples, width, rate, channels = _read_samples(raw)
        if not samples:
            raise VoiceError("espeak-ng wrote no audio")
        peak = _peak_dbfs(samples, width)
        if math.isfinite(peak):
            headroom = -20.0 * math.log10((2 ** (8 * width - 1)) / (2 ** (8 * width - 1) - 1))  # just below full
            wanted = float(peak_dbfs) - peak if gain_db is None else float(gain_db) - resample_gain_db
            samples = _scaled(samples, width, 10.0 ** (min(wanted, headroom - peak) / 20.0))
        _write_samples(raw, samples, width, rate, channels)
        os.chmod(raw, 0o644)  # mkstemp makes it private; the archive is for whoever reviews the mission
        os.replace(raw, path)
    finally:
        if os.path.exists(raw):
            os.unlink(raw)
    return path, wav_peak_dbfs(path), wav_duration(path)


def _run(args, stdin, timeout_s, what):
    try:
        done = subprocess.run(args, input=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout_s,
                              check=False)
    except subprocess.TimeoutExpired:
        raise VoiceError(f"{what} took more than {timeout_s:.0f} s") from None
    except OSError as error:
        raise VoiceError(f"{what} could not run: {error}") from None
    if done.returncode != 0:
        message = done.stderr.decode("utf-8", "replace").strip() or f"exit status {done.returncode}"
        raise VoiceError(f"{what} failed: {message}")


def sound_card_available() -> bool:
    """True when aplay is installed and `aplay -l` lists a sound card."""
    aplay = shutil.which("aplay")
    if aplay is None:
        return False
    try:
        listing = subprocess.run([aplay, "-l"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=10,
                                 check=False).stdout.decode("utf-8", "replace")
    except (OSError, subprocess.TimeoutExpired):
        return False
    return re.search(r"^card \d+:", listing, re.MULTILINE) is not None


def play(path, device=None) -> bool:
    """Play a WAV with aplay (on ALSA `device`, else the default); False, without error, when there is no
    sound card or playing failed."""
    if not sound_card_available():
        return False
    args = [shutil.which("aplay"), "-q"] + (["-D", str(device)] if device else []) + ["--", str(path)]
    try:
        timeout = wav_duration(path) + 10.0
        return subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=timeout,
                              check=False).returncode == 0
    except (OSError, wave.Error, EOFError, subprocess.TimeoutExpired):
        return False


# --- the archive of what was said ---------------------------------------------------------------------------
def slug(text, words=5, max_chars=40) -> str:
    """A few words of the text for a file name: "i-found-a-red-car"; "empty" without any."""
    tokens = re.findall(r"[a-z0-9]+", unicodedata.normalize("NFKD", str(text)).encode("ascii", "ignore")
                        .decode("ascii").lower())
    out = "-".join(tokens[:words])[:max_chars].strip("-")
    return out or "empty"


def utterance_name(stamp, kind, text) -> str:
    """`<stamp>_<kind>_<slug>.wav`: stamp in seconds as 0000001234.567 (sorts in time order)."""
    stamp = max(0.0, float(stamp))
    seconds = int(stamp)
    millis = min(999, int(round((stamp - seconds) * 1000)))
    kind = re.sub(r"[^a-z0-9]+", "-", str(kind).lower()).strip("-") or "turn"
    return f"{seconds:010d}.{millis:03d}_{kind}_{slug(text)}.wav"


class AudioArchive:
    """Writes each utterance into `audio_dir` as a WAV and a line of `audio_dir/utterances.jsonl`:
    {"wav": file name in audio_dir, "text", "kind", "stamp", "peak_dbfs", "duration_s"}."""

    LOG_NAME = "utterances.jsonl"

    def __init__(self, audio_dir, **voice):
        self.audio_dir = os.path.abspath(os.path.expanduser(str(audio_dir)))
        self.voice = voice  # synthesize's keyword arguments: voice, speed, amplitude, gain_db, peak_dbfs, ...
        check_settings(**{k: v for k, v in voice.items() if k != "timeout_s"})
        os.makedirs(self.audio_dir, exist_ok=True)
        self.log_path = os.path.join(self.audio_dir, self.LOG_NAME)
        self._lock = threading.Lock()

    def record(self, text, kind, stamp) -> dict:
        """Synthesizes the text into a new WAV and logs it; returns the log entry. Raises as synthesize."""
        name = utterance_name(stamp, kind, text)
        with self._lock:
            base, n = name[:-4], 1
            while os.path.exists(os.path.join(self.audio_dir, name)):
                n += 1
                name = f"{base}_{n}.wav"
            path, peak, duration = synthesize(text, os.path.join(self.audio_dir, name), **self.voice)
            entry = {"wav": os.path.basename(path), "text": clean_text(text), "kind": str(kind),
                     "stamp": float(stamp), "peak_dbfs": round(peak, 2) if math.isfinite(peak) else None,
                     "duration_s": round(duration, 3)}
            with open(self.log_path, "a", encoding="utf-8") as log:
                log.write(json.dumps(entry) + "\n")
        return entry

    def entries(self):
        """The log's entries, oldest first."""
        if not os.path.exists(self.log_path):
            return []
        with open(self.log_path, encoding="utf-8") as log:
            return [json.loads(line) for line in log if line.strip()]
