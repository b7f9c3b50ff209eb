"""Spoken command recognition: pocketsphinx constrained by the command grammar of the current knowledge.

ROS-free. `read_wav` turns WAV bytes or a file (any sample rate and channel count; 8/16/24/32-bit PCM or
32/64-bit float) into 16 kHz mono int16. `Recognizer.recognize` checks that the audio holds speech at all
(`speech_seconds`), reduces stationary noise (`reduce_noise`), pads it with silence and decodes it twice: with
the grammar (`grammar.build_grammar`), which gives the text, and with a free phone loop (a grammar of any
sequence of the model's 39 phones, same acoustic model and search), which gives the best acoustic score a
phone sequence reaches on the same audio.

Confidence: for every word of the grammar hypothesis, the acoustic log-likelihood per frame of the grammar
path minus that of the phone loop over the word's frames (<= 0 in theory: the phone loop is free to follow the
audio, the grammar is not; clipped at 0). Speech the grammar covers stays close to the phone loop; speech
forced into the grammar (out-of-grammar words) falls far below. The utterance score is
(1 - WORST_WORD_WEIGHT) x the mean over words + WORST_WORD_WEIGHT x the worst word, mapped to [0, 1] by
1 / (1 + exp(-(score - CONFIDENCE_CENTER) / CONFIDENCE_SCALE)), fitted on espeak-ng speech (doc_speech.md).
A result is accepted when the text is a complete sentence of the grammar (a search that ends outside a final
state returns a fragment) and its confidence is at least `min_confidence`.
"""
import io
import logging
import math
import os
import threading
import warnings
from dataclasses import dataclass, field
from math import gcd

import numpy as np

from . import grammar as command_grammar

__all__ = ["AudioError", "Result", "Recognizer", "read_wav", "to_16k_mono", "reduce_noise", "speech_seconds",
           "SAMPLE_RATE", "DEFAULT_MIN_CONFIDENCE"]

log = logging.getLogger(__name__)

SAMPLE_RATE = 16000
DEFAULT_MIN_CONFIDENCE = 0.5
"""Accept at confidence 0.5, i.e. at the score CONFIDENCE_CENTER (doc_speech.md: chosen on espeak-ng voices
that the benchmark does not use)."""

# Confidence model (module docstring). Scores are log-likelihood ratios in nats per frame (10 ms).
CONFIDENCE_CENTER = -3.6
CONFIDENCE_SCALE = 0.5
WORST_WORD_WEIGHT = 0.25

# pocketsphinx settings. bestpath off: its lattice pass doubled the decoding time for no better text. Wider
# beams than the defaults: with the default word beam a long grammar path is often pruned before it ends.
DECODER_OPTIONS = dict(loglevel="FATAL", bestpath=False, beam=1e-60, wbeam=1e-40)
PHONE_LOOP_OPTIONS = dict(lw=2.0)
"""The reference phone loop: a low language weight, so that it follows the audio rather than its priors."""
SCORE_SHIFT = 1024.0
"""pocketsphinx's word scores are scaled down by 2**10 (SENSCR_SHIFT): times this they are natural logs."""
_ARPABET = ("AA AE AH AO AW AY B CH D DH EH ER EY F G HH IH IY JH K L M N NG OW OY P R S SH T TH UH UW V W Y Z "
            "ZH").split()

NOISE_OVERSUBTRACTION = 4.0
NOISE_FLOOR = 0.2
NOISE_FRAMES_FRACTION = 0.15
"""Noise reduction (`reduce_noise`) settings: on the espeak-ng bench with 10 dB white and pink noise they
raised the intent accuracy of noisy speech by about 6 points and left clean speech as it was."""
PAD_SECONDS = 0.3
"""Silence added before and after the audio: the decoder needs some at both ends, and push-to-talk cuts it."""
DITHER = 32.0
"""Gaussian noise (int16 units, fixed seed) added to the audio: digital silence (exact zeros) from synthesizers
or gated microphones breaks pocketsphinx's noise and energy estimates."""
MIN_PEAK = 100
"""Audio whose absolute peak is below this (int16) is silence: nothing to recognize."""
MIN_SPEECH_SECONDS = 0.18
SPEECH_MARGIN_DB = 6.0
"""Audio with less than MIN_SPEECH_SECONDS of 20 ms frames SPEECH_MARGIN_DB above its noise floor (the 10th
percentile of frame energies) holds no speech: steady noise, hum or silence. Forced through the grammar, steady
noise matches fricative words ("the tenth") about as well as the phone loop does, so the confidence alone
cannot reject it."""
MAX_SECONDS = 30.0


class AudioError(ValueError):
    """Audio that cannot be read as a WAV file."""


@dataclass(frozen=True)
class Result:
    text: str = ""
    confidence: float = 0.0
    accepted: bool = False
    in_grammar: bool = False
    duration: float = 0.0
    """Seconds of audio (16 kHz, without padding)."""
    details: dict = field(default_factory=dict, compare=False)
    """Scores behind the confidence: per-word ratios, mean, worst, frames; empty without a hypothesis."""


# --- audio -----------------------------------------------------------------------------------------------
def read_wav(source):
    """16 kHz mono int16 samples of a WAV file: `source` bytes, a path or a binary file object.
    Raises AudioError with the reason when it is not a readable WAV file."""
    rate, data = _read_wav_any(source)
    return to_16k_mono(data, rate)


def _read_wav_any(source):
    from scipy.io import wavfile

    what = "WAV data" if isinstance(source, (bytes, bytearray, memoryview)) else str(source)
    if isinstance(source, (bytes, bytearray, memoryview)):
        raw = bytes(source)
        if not raw:
            raise AudioError("empty audio: no WAV data")
        if raw[:4] not in (b"RIFF", b"RIFX", b"RF64") or raw[8:12] != b"WAVE":
            raise AudioError("not a WAV file (no RIFF/WAVE header)")
        handle = io.BytesIO(raw)
    elif hasattr(source, "read"):
        handle = source
    else:
        if not os.path.isfile(str(source)):
            raise AudioError("%s: no such file" % source)
        with open(source, "rb") as f:
            head = f.read(12)
        if len(head) < 12 or head[:4] not in (b"RIFF", b"RIFX", b"RF64") or head[8:12] != b"WAVE":
            raise AudioError("%s: not a WAV file (no RIFF/WAVE header)" % source)
        handle = str(source)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # unknown chunks (LIST, fact) are fine
            rate, data = wavfile.read(handle)
    except Exception as exc:  # scipy raises ValueError, EOFError, struct.error... on broken files
        rate, data = _read_with_wave_module(source, what, exc)
    if rate <= 0:
        raise AudioError("%s: sample rate %d" % (what, rate))
    return int(rate), data


def _read_with_wave_module(source, what, first_error):
    """Fallback for PCM files scipy refuses (e.g. a streamed header with wrong sizes)."""
    import wave

    try:
        handle = io.BytesIO(bytes(source)) if isinstance(source, (bytes, bytearray, memoryview)) else source
        if hasattr(handle, "seek"):
            handle.seek(0)
        with wave.open(handle, "rb") as w:
            width, channels, rate = w.getsampwidth(), w.getnchannels(), w.getframerate()
            frames = w.readframes(w.getnframes())
    except Exception as exc:
        raise AudioError("%s: cannot read WAV (%s; %s)" % (what, first_error, exc)) from None
    if width == 1:
        data = np.frombuffer(frames, np.uint8)
    elif width == 2:
        data = np.frombuffer(frames, "<i2")
    elif width == 3:
        b = np.frombuffer(frames[: len(frames) // 3 * 3], np.uint8).reshape(-1, 3).astype(np.int32)
        data = (b[:, 0] << 8 | b[:, 1] << 16 | b[:, 2] << 24).astype(np.int32)
    elif width == 4:
        data = np.frombuffer(frames, "<i4")
    else:
        raise AudioError("%s: %d-byte samples not supported" % (what, width))
    n = len(data) // channels * channels
    return rate, data[:n].reshape(-1, channels) if channels > 1 else data[:n]


def to_16k_mono(data, rate):
    """int16 16 kHz mono from samples `data` (1-D or frames x channels; uint8, int16, int32 or float in
    [-1, 1]) at `rate` Hz."""
    from scipy.signal import resample_poly

    data = np.asarray(data)
    if data.ndim == 2:
        if data.shape[1] == 0:
            raise AudioError("audio has no channels")
        x = _as_float(data).mean(axis=1)
    elif data.ndim == 1:
        x = _as_float(data)
    else:
        raise AudioError("audio must be 1-D or frames x channels, got shape %s" % (data.shape,))
    rate = int(rate)
    if rate <= 0:
        raise AudioError("sample rate must be positive, got %d" % rate)
    if x.size and rate != SAMPLE_RATE:
        g = gcd(SAMPLE_RATE, rate)
        x = resample_poly(x, SAMPLE_RATE // g, rate // g)
    x = np.nan_to_num(x, nan=0.0, posinf=1.0, neginf=-1.0)
    return np.clip(np.round(x * 32767.0), -32768, 32767).astype(np.int16)


def _as_float(data):
    if data.dtype == np.uint8:
        return (data.astype(np.float64) - 128.0) / 128.0
    if data.dtype == np.int16:
        return data.astype(np.float64) / 32768.0
    if data.dtype == np.int32:
        return data.astype(np.float64) / 2147483648.0
    if data.dtype == np.int64:
        return data.astype(np.float64) / 9223372036854775808.0
    if np.issubdtype(data.dtype, np.floating):
        return data.astype(np.float64)
    raise AudioError("unsupported sample type %s" % data.dtype)


def speech_seconds(samples):
    """Seconds of 20 ms frames at least SPEECH_MARGIN_DB above the audio's noise floor."""
    frame = SAMPLE_RATE // 50
    n = len(samples) // frame
    if n == 0:
        return 0.0
    energy = 10.0 * np.log10(np.mean(np.asarray(samples[: n * frame], np.float64).reshape(n, frame) ** 2, axis=1)
                             + 1.0)
    return float(np.sum(energy > np.percentile(energy, 10) + SPEECH_MARGIN_DB)) * frame / SAMPLE_RATE


def reduce_noise(samples, oversubtraction=None, floor=None):
    """Spectral subtraction against stationary noise (fans, motors, hiss): the noise power spectrum is the mean
    of the quietest NOISE_FRAMES_FRACTION of 32 ms frames; each bin keeps max(1 - a N / P, floor) of its
    power. Clean audio (a quiet noise floor) passes unchanged but for rounding. int16 in, int16 out."""
    from scipy.signal import istft, stft

    a = NOISE_OVERSUBTRACTION if oversubtraction is None else oversubtraction
    b = NOISE_FLOOR if floor is None else floor
    x = np.asarray(samples, np.float64).reshape(-1)
    if len(x) < 2048:
        return np.asarray(samples, np.int16).reshape(-1)
    _, _, spectrum = stft(x, SAMPLE_RATE, nperseg=512, noverlap=384)
    power = np.abs(spectrum) ** 2
    energy = power.sum(axis=0)
    quiet = energy <= np.percentile(energy, 100.0 * NOISE_FRAMES_FRACTION)
    noise = power[:, quiet].mean(axis=1, keepdims=True)
    gain = np.maximum(1.0 - a * noise / np.maximum(power, 1e-12), b)
    _, y = istft(spectrum * np.sqrt(gain), SAMPLE_RATE, nperseg=512, noverlap=384)
    y = y[: len(x)]
    if len(y) < len(x):
        y = np.concatenate([y, np.zeros(len(x) - len(y))])
    return np.clip(np.round(y), -32768, 32767).astype(np.int16)


# --- recognizer ------------------------------------------------------------------------------------------
class Recognizer:
    """Grammar-constrained recognizer with a confidence; thread-safe (one decode at a time)."""

    def __init__(self, kb=None, min_confidence=DEFAULT_MIN_CONFIDENCE, model_dir=None, decoder_options=None):
        import pocketsphinx

        model = model_dir or pocketsphinx.get_model_path()
        self.min_confidence = float(min_confidence)
        self._paths = dict(hmm=os.path.join(model, "en-us", "en-us"),
                           dict=os.path.join(model, "en-us", "cmudict-en-us.dict"))
        for p in self._paths.values():
            if not os.path.exists(p):
                raise FileNotFoundError("pocketsphinx model file missing: %s" % p)
        options = dict(DECODER_OPTIONS, **(decoder_options or {}))
        self._lock = threading.Lock()
        self._decoder = pocketsphinx.Decoder(lm=None, **self._paths, **options)
        self._phones = pocketsphinx.Decoder(lm=None, **self._paths, **dict(options, **PHONE_LOOP_OPTIONS))
        self._phones.add_fsg("phone_loop", self._phones.parse_jsgf(self._phone_loop_grammar(self._phones)))
        self._phones.activate_search("phone_loop")
        self._fsg = None
        self.grammar_text = ""
        self.grammar_key = None
        self.set_knowledge(kb)

    def _phone_loop_grammar(self, decoder):
        """A grammar of any phone sequence: one pseudo-word per phone of the dictionary."""
        phones = sorted({p for prons in command_grammar.dictionary(self._paths["dict"]).values()
                         for pron in prons for p in pron.split()}) or _ARPABET
        for i, phone in enumerate(phones):
            decoder.add_word("phone_" + phone.lower(), phone, i == len(phones) - 1)
        return ("#JSGF V1.0;\ngrammar phone_loop;\npublic <phones> = <phone>+;\n<phone> = %s;\n"
                % " | ".join("phone_" + p.lower() for p in phones))

    # grammar ---------------------------------------------------------------------------------------------
    def set_knowledge(self, kb):
        """Use the grammar of knowledge `kb` (None: no objects, no regions); rebuilt only when it changed.
        True when it was rebuilt."""
        text = command_grammar.build_grammar(kb, dictionary_words=command_grammar.dictionary(self._paths["dict"]))
        key = command_grammar.grammar_key_of_text(text)
        if key == self.grammar_key:
            return False
        with self._lock:
            fsg = self._decoder.parse_jsgf(text)  # ValueError on a grammar it cannot read
            name = "commands_" + key
            self._decoder.add_fsg(name, fsg)
            self._decoder.activate_search(name)
            if self.grammar_key is not None:
                try:
                    self._decoder.remove_search("commands_" + self.grammar_key)
                except (KeyError, RuntimeError):
                    pass
            self._fsg, self.grammar_text, self.grammar_key = fsg, text, key
        log.debug("speech grammar %s: %d words", key, len(command_grammar.vocabulary(kb)))
        return True

    def in_grammar(self, text):
        """True when `text` (lower-case words) is a complete sentence of the current grammar."""
        words = " ".join(str(text).lower().split())
        return bool(words) and self._fsg is not None and bool(self._fsg.accept(words))

    # recognition -----------------------------------------------------------------------------------------
    def recognize(self, audio):
        """Result for `audio`: WAV bytes, a WAV path or file object, or samples at 16 kHz (numpy: int16, or
        float in [-1, 1]; frames x channels are mixed down). Data that is not a WAV file raises AudioError;
        no bytes at all, silence or noise give an empty, not accepted result with confidence 0."""
        if isinstance(audio, np.ndarray):
            samples = audio if audio.dtype == np.int16 and audio.ndim == 1 else to_16k_mono(audio, SAMPLE_RATE)
        elif isinstance(audio, (bytes, bytearray, memoryview)) and len(audio) == 0:
            return Result()
        else:
            samples = read_wav(audio)
        samples = samples.reshape(-1)[: int(MAX_SECONDS * SAMPLE_RATE)]
        duration = len(samples) / SAMPLE_RATE
        if len(samples) < MIN_SPEECH_SECONDS * SAMPLE_RATE or int(np.abs(samples.astype(np.int32)).max()) < MIN_PEAK \
                or speech_seconds(samples) < MIN_SPEECH_SECONDS:
            return Result(duration=duration)
        padded = self._padded(reduce_noise(samples) if NOISE_OVERSUBTRACTION > 0 else samples)
        with self._lock:
            words = self._decode_words(self._decoder, padded)
            if not words:
                return Result(duration=duration)
            phones = self._decode_words(self._phones, padded)
        text = " ".join(w for w, _, _, _ in words if not _is_filler(w))
        if not text:
            return Result(duration=duration)
        details = _confidence_details(words, phones)
        confidence = details["confidence"]
        in_grammar = self.in_grammar(text)
        return Result(text, confidence, in_grammar and confidence >= self.min_confidence, in_grammar, duration,
                      details)

    @staticmethod
    def _padded(samples):
        """The samples with PAD_SECONDS of silence before and after, and dither (fixed seed: reproducible)."""
        pad = np.zeros(int(PAD_SECONDS * SAMPLE_RATE), np.float64)
        x = np.concatenate([pad, samples.astype(np.float64), pad])
        x += np.random.default_rng(12345).normal(0.0, DITHER, x.shape)
        return np.clip(np.round(x), -32768, 32767).astype(np.int16)

    @staticmethod
    def _decode_words(decoder, samples):
        """[(word, first frame, last frame, natural-log acoustic score)] of the best path; [] when none."""
        try:
            decoder.start_utt()
            decoder.process_raw(samples.tobytes(), no_search=False, full_utt=True)
            decoder.end_utt()
        except RuntimeError as exc:
            log.warning("decoding failed: %s", exc)
            return []
        if decoder.hyp() is None:
            return []
        out = []
        for s in decoder.seg() or []:
            word = s.word if s.word.startswith("(") else s.word.split("(")[0]  # "to(2)": alternative pronunciation
            out.append((word, s.start_frame, s.end_frame, _ln(s.ascore)))
        return out


def _ln(probability):
    """Natural log of a pocketsphinx segment score (given as a probability, possibly underflowed to 0)."""
    return (math.log(probability) if probability > 0.0 else -745.0) * SCORE_SHIFT


def _is_filler(word):
    """Silence, noise and null-transition segments: "<sil>", "[NOISE]", "+breath+", "(NULL)"."""
    return not word or word[0] in "<[+("


def _confidence_details(words, phones):
    """Per-word likelihood ratios of the grammar path against the phone loop, and the confidence."""
    n_frames = max([e for _, _, e, _ in words + phones] + [0]) + 1
    phone_per_frame = np.zeros(n_frames)
    for _, start, end, score in phones:
        if end >= start:
            phone_per_frame[start:end + 1] = score / (end - start + 1)
    ratios = []
    for word, start, end, score in words:
        if _is_filler(word) or end < start:
            continue
        frames = end - start + 1
        ratios.append((word, (score - phone_per_frame[start:end + 1].sum()) / frames, frames))
    if not ratios:
        return {"confidence": 0.0, "words": []}
    # A ratio above 0 means the phone loop missed a better path there: clipped, so that one long word that
    # swallowed noise cannot carry the rest. Mean over words, not frames, for the same reason.
    clipped = [min(r, 0.0) for _, r, _ in ratios]
    total_frames = sum(f for _, _, f in ratios)
    mean = sum(clipped) / len(clipped)
    worst = min(clipped)
    score = (1.0 - WORST_WORD_WEIGHT) * mean + WORST_WORD_WEIGHT * worst
    confidence = 1.0 / (1.0 + math.exp(-(score - CONFIDENCE_CENTER) / CONFIDENCE_SCALE))
    return {"confidence": round(confidence, 4), "mean_ratio": round(mean, 3), "worst_ratio": round(worst, 3),
            "speech_frames": total_frames, "words": [(w, round(r, 3)) for w, r, _ in ratios]}
