#!/usr/bin/env python3
"""Spoken command benchmark: the commands of src/nifti_dialogue/test/data/asr_commands.yaml synthesized with
espeak-ng (three voices, two speeds, native 22050 Hz so that resampling is exercised), every one clean and, for
one of the two speeds in turn, with white or pink noise at 10 dB SNR; recognized with the grammar of the file's
knowledge, then interpreted. Out-of-grammar sentences are synthesized clean in every voice and speed.

    source devel/setup.bash && .venv/bin/python tests/bench/dialogue_asr.py [--json PATH] [--out DIR]

Figures (flat keys, `run_asr_bench()` returns them):
  asr_sentence_accuracy      recognized text == command text after normalization (case, homophone spellings)
  asr_intent_accuracy        interpret(recognized) has the kind and task of interpret(command); a result the
                             recognizer did not accept counts as wrong (the robot asks to repeat)
  asr_clean_intent_accuracy, asr_noisy_intent_accuracy   the same on clean / noisy audio (targets 0.90 / 0.80)
  asr_full_intent_accuracy   ... and the same arguments too (object ids, regions, distances)
  asr_accepted_rate          results accepted; asr_accepted_intent_precision: accepted ones with the right intent
  asr_oog_rejection          out-of-grammar sentences (clean) not accepted
  asr_realtime_factor        recognition time / audio duration (per worker process, 2 workers)
  asr_commands, asr_utterances   distinct commands, recognized command utterances
  asr_intent_accuracy_<voice>_clean / _noisy   the same per voice
  asr_reference_mismatches   commands whose typed text the understanding does not read as the file expects
"Kind and task": the kind, and its task (task), its list of tasks (sequence), its control (control) or its
query type (query). SNR = 10 log10(P_speech / P_noise), powers over the whole clean utterance.
With --out DIR the WAV files and one JSON line per utterance (results.jsonl) are kept there.
"""
import argparse
import json
import multiprocessing
import re
import shutil
import subprocess
import sys
import tempfile
import time
import wave
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[2]
PKG_SRC = ROOT / "src" / "nifti_dialogue" / "src"
COMMANDS = ROOT / "src" / "nifti_dialogue" / "test" / "data" / "asr_commands.yaml"
try:
    import nifti_dialogue.recognizer  # noqa: F401
except ImportError:  # the source tree without the built workspace
    sys.path.insert(0, str(PKG_SRC))

from nifti_dialogue.kb import Knowledge  # noqa: E402
from nifti_dialogue.recognizer import Recognizer  # noqa: E402

VOICES = ("en-us", "en-gb", "en-us+m3")
SPEEDS = (140, 175)
SNR_DB = 10.0
WORKERS = 2
SYNTH_RATE = 22050  # espeak-ng's native rate
SPELLINGS = {"meters": "metres", "meter": "metre", "gray": "grey", "colour": "color", "centimeters": "centimetres"}


# --- audio ---------------------------------------------------------------------------------------------------
def synthesize(text, voice, speed, path):
    """espeak-ng speech of `text` into the WAV file `path` (22050 Hz mono int16)."""
    subprocess.run(["espeak-ng", "-v", voice, "-s", str(speed), "-w", str(path), text], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=30)


def read_pcm16(path):
    with wave.open(str(path), "rb") as w:
        return w.getframerate(), np.frombuffer(w.readframes(w.getnframes()), "<i2").astype(np.float64)


def write_pcm16(path, rate, samples):
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(np.clip(np.round(samples), -32768, 32767).astype("<i2").tobytes())


def noise(kind, n, rng):
    """Unit-power white or pink (1/f power) noise of n samples."""
    white = rng.standard_normal(n)
    if kind == "white":
        x = white
    else:
        spectrum = np.fft.rfft(white)
        f = np.arange(len(spectrum), dtype=np.float64)
        f[0] = 1.0
        x = np.fft.irfft(spectrum / np.sqrt(f), n)
    return x / np.sqrt(np.mean(x ** 2))


def add_noise(samples, kind, snr_db, rng):
    """`samples` plus `kind` noise scaled so that 10 log10(P_signal / P_noise) = snr_db."""
    p_signal = float(np.mean(samples ** 2))
    scale = np.sqrt(p_signal / (10.0 ** (snr_db / 10.0)))
    return samples + scale * noise(kind, len(samples), rng)


# --- text and intent -----------------------------------------------------------------------------------------
def normalize(text):
    words = re.findall(r"[a-z']+", str(text).lower())
    return " ".join(SPELLINGS.get(w, w) for w in words)


def intent_of(result, with_arguments=False):
    """(kind, task ...) of an interpretation (an Interpretation or its JSON dict)."""
    r = result.to_json() if hasattr(result, "to_json") else dict(result)
    kind = r.get("kind")
    if kind == "sequence":
        steps = r.get("tasks") or []
        key = tuple((t.get("task"), tuple(t.get("arguments") or ())) if with_arguments else t.get("task")
                    for t in steps)
    elif kind == "control":
        key = r.get("control")
    elif kind == "query":
        key = r.get("query")
    else:
        key = r.get("task")
    if with_arguments and kind in ("task", "control"):
        key = (key, tuple(r.get("arguments") or ()))
    return kind, key


def load_commands(path=COMMANDS):
    with open(path) as f:
        data = yaml.safe_load(f)
    commands = data["commands"]
    texts = [c["text"] for c in commands]
    if len(set(texts)) != len(texts):
        raise ValueError("%s: duplicate commands" % path)
    return data["knowledge"], commands, list(data.get("out_of_grammar") or [])


def _interpreter():
    try:
        from nifti_dialogue.understanding import interpret
    except ImportError as exc:
        raise SystemExit("nifti_dialogue.understanding is needed for the intent figures (%s)" % exc)
    return interpret


# --- workers -------------------------------------------------------------------------------------------------
_RECOGNIZER = None


def _init_worker(knowledge):
    global _RECOGNIZER
    _RECOGNIZER = Recognizer(Knowledge.from_json(knowledge))


def _synthesize_job(job):
    clean = job["dir"] / ("%s_clean.wav" % job["name"])
    synthesize(job["text"], job["voice"], job["speed"], clean)
    rate, x = read_pcm16(clean)
    out = [dict(job, condition="clean", wav=str(clean), seconds=len(x) / rate)]
    if job["noisy"]:
        rng = np.random.default_rng(job["seed"])
        kind = "white" if job["seed"] % 2 == 0 else "pink"
        noisy = job["dir"] / ("%s_%s.wav" % (job["name"], kind))
        write_pcm16(noisy, rate, add_noise(x, kind, SNR_DB, rng))
        out.append(dict(job, condition="noisy", noise=kind, wav=str(noisy), seconds=len(x) / rate))
    return out


def _recognize_job(item):
    start = time.perf_counter()
    result = _RECOGNIZER.recognize(item["wav"])
    elapsed = time.perf_counter() - start
    return dict(item, dir=None, recognized=result.text, confidence=result.confidence, accepted=result.accepted,
                in_grammar=result.in_grammar, seconds_processing=elapsed,
                mean_ratio=result.details.get("mean_ratio"), worst_ratio=result.details.get("worst_ratio"))


# --- the bench -----------------------------------------------------------------------------------------------
def run_asr_bench(out_dir=None, voices=VOICES, speeds=SPEEDS, commands_path=COMMANDS, workers=WORKERS,
                  verbose=False):
    """Run the benchmark; the figures as a flat dict (module docstring). WAVs and per-utterance results are
    kept in out_dir when given."""
    if shutil.which("espeak-ng") is None:
        raise SystemExit("espeak-ng is not installed (apt-get install espeak-ng)")
    interpret = _interpreter()
    knowledge, commands, out_of_grammar = load_commands(commands_path)
    kb = Knowledge.from_json(knowledge)
    keep = out_dir is not None
    work = Path(out_dir) if keep else Path(tempfile.mkdtemp(prefix="dialogue_asr_"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        jobs = []
        for i, c in enumerate(commands):
            for v, voice in enumerate(voices):
                for s, speed in enumerate(speeds):
                    # noisy copies of one speed per voice and command, in turn: every voice and speed is
                    # heard in noise, at half the cost
                    jobs.append(dict(name="c%02d_%s_%d" % (i, re.sub(r"\W", "", voice), speed), text=c["text"],
                                     command=i, voice=voice, speed=speed, noisy=(i + v) % len(speeds) == s,
                                     oog=False, seed=len(jobs), dir=work))
        for i, text in enumerate(out_of_grammar):
            for voice in voices:
                for speed in speeds:
                    jobs.append(dict(name="o%02d_%s_%d" % (i, re.sub(r"\W", "", voice), speed), text=text,
                                     command=None, voice=voice, speed=speed, noisy=False, oog=True,
                                     seed=len(jobs), dir=work))
        ctx = multiprocessing.get_context("fork")
        with ctx.Pool(workers, initializer=_init_worker, initargs=(knowledge,)) as pool:
            items = [u for batch in pool.map(_synthesize_job, jobs) for u in batch]
            results = pool.map(_recognize_job, items, chunksize=4)
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)

    expected = [interpret(c["text"], kb, point=c.get("point")) for c in commands]
    rows = []
    for r in results:
        if r["oog"]:
            rows.append(r)
            continue
        c = commands[r["command"]]
        heard = interpret(r["recognized"], kb, point=c.get("point"))
        r["sentence_ok"] = normalize(r["recognized"]) == normalize(c["text"])
        r["intent_ok"] = bool(r["accepted"]) and intent_of(heard) == intent_of(expected[r["command"]])
        r["full_ok"] = bool(r["accepted"]) and intent_of(heard, True) == intent_of(expected[r["command"]], True)
        r["heard_intent"] = list(intent_of(heard))
        rows.append(r)
    if keep:
        with open(work / "results.jsonl", "w") as f:
            for r in rows:
                f.write(json.dumps({k: v for k, v in r.items() if k != "dir"}) + "\n")
    if verbose:
        for r in rows:
            if not r["oog"] and not r["intent_ok"] or r["oog"] and r["accepted"]:
                print("%-6s %-5s %-9s %-5s conf %.2f %-40r <- %r" % (
                    "OOG" if r["oog"] else "", r["condition"], r["voice"], r["speed"], r["confidence"],
                    r["recognized"], r["text"]), file=sys.stderr)
    return figures(rows, commands, expected)


def figures(rows, commands, expected):
    cmd = [r for r in rows if not r["oog"]]
    clean = [r for r in cmd if r["condition"] == "clean"]
    noisy = [r for r in cmd if r["condition"] == "noisy"]
    oog = [r for r in rows if r["oog"]]
    accepted = [r for r in cmd if r["accepted"]]
    audio = sum(r["seconds"] for r in rows)

    def rate(subset, key):
        return round(sum(bool(r[key]) for r in subset) / len(subset), 4) if subset else None

    out = {
        "asr_sentence_accuracy": rate(cmd, "sentence_ok"),
        "asr_intent_accuracy": rate(cmd, "intent_ok"),
        "asr_clean_intent_accuracy": rate(clean, "intent_ok"),
        "asr_noisy_intent_accuracy": rate(noisy, "intent_ok"),
        "asr_clean_sentence_accuracy": rate(clean, "sentence_ok"),
        "asr_noisy_sentence_accuracy": rate(noisy, "sentence_ok"),
        "asr_full_intent_accuracy": rate(cmd, "full_ok"),
        "asr_accepted_rate": rate(cmd, "accepted"),
        "asr_accepted_intent_precision": rate(accepted, "intent_ok"),
        "asr_oog_rejection": round(1.0 - rate(oog, "accepted"), 4) if oog else None,
        "asr_realtime_factor": round(sum(r["seconds_processing"] for r in rows) / audio, 4) if audio else None,
        "asr_commands": len(commands),
        "asr_utterances": len(cmd),
        "asr_voices": ",".join(sorted({r["voice"] for r in rows})),
        "asr_speeds": ",".join(str(v) for v in sorted({r["speed"] for r in rows})),
        "asr_snr_db": SNR_DB,
        "asr_audio_seconds": round(audio, 1),
    }
    for voice in sorted({r["voice"] for r in cmd}):
        key = "asr_intent_accuracy_" + re.sub(r"\W+", "_", voice)
        out[key + "_clean"] = rate([r for r in clean if r["voice"] == voice], "intent_ok")
        out[key + "_noisy"] = rate([r for r in noisy if r["voice"] == voice], "intent_ok")
    # Commands whose typed text the understanding reads differently from the file's expectation.
    mismatched = []
    for c, e in zip(commands, expected):
        kind, key = intent_of(e)
        want = c.get("task") or c.get("control")
        if kind != c["kind"] or (want is not None and key != want):
            mismatched.append(c["text"])
    out["asr_reference_mismatches"] = len(mismatched)
    out["asr_reference_mismatch_texts"] = " | ".join(mismatched)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", help="write the figures to this file")
    ap.add_argument("--out", help="keep the WAV files and results.jsonl in this folder")
    ap.add_argument("--voices", default=",".join(VOICES), help="espeak-ng voices, comma-separated")
    ap.add_argument("--speeds", default=",".join(map(str, SPEEDS)), help="words per minute, comma-separated")
    ap.add_argument("--commands", default=str(COMMANDS), help="the commands YAML")
    ap.add_argument("--verbose", action="store_true", help="print every wrong utterance to stderr")
    args = ap.parse_args(argv)
    start = time.time()
    out = run_asr_bench(args.out, tuple(args.voices.split(",")), tuple(int(s) for s in args.speeds.split(",")),
                        args.commands, verbose=args.verbose)
    out["asr_bench_seconds"] = round(time.time() - start, 1)
    print(json.dumps(out, indent=2))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
