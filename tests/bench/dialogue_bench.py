#!/usr/bin/env python3
"""Dialogue understanding and speech recognition, measured on the package's labelled sets.

    .venv/bin/python tests/bench/dialogue_bench.py [--json PATH] [--no-asr] [--failures]

Understanding: every case of src/nifti_dialogue/test/data/dialogue_cases.yaml (written and tuned on) and
of dialogue_heldout.yaml (written from the issue by someone who never saw the interpreter, never tuned on);
intent = kind and task/control/query name right, grounding = objects, regions, points and distances right
among the cases whose intent is right (see nifti_dialogue.evaluation). Targets: intent and grounding at
least 0.95, interpretation under 20 ms a turn. Speech: tests/bench/dialogue_asr.py (espeak-ng commands,
three voices, two speeds, clean and at 10 dB SNR, through the grammar recognizer).
Flat JSON keys: intent_accuracy, grounding_accuracy, interpret_ms_mean, interpret_ms_p95, cases,
heldout_intent_accuracy, heldout_grounding_accuracy, heldout_cases, and the asr_* keys of dialogue_asr.py.
"""
import argparse
import json
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "src" / "nifti_dialogue" / "test" / "data"
sys.path.insert(0, str(ROOT / "src" / "nifti_dialogue" / "src"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from nifti_dialogue.evaluation import load_set, score_set  # noqa: E402


def show_failures(name, score):
    for f in score.failures:
        case = f["case"]
        said = case.get("utterance") if "utterance" in case else " / ".join(t.get("utterance", "") for t in case["turns"])
        print(f"  [{name}] {case['kb']}: {said!r}\n      want {case['expect']}\n      got  "
              f"{ {k: v for k, v in f['got'].items() if k not in ('utterance',)} }")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--json")
    ap.add_argument("--no-asr", action="store_true", help="only the text understanding")
    ap.add_argument("--failures", action="store_true", help="print the cases that failed (dev set only)")
    a = ap.parse_args()
    out = {}
    dev = score_set(*load_set(DATA / "dialogue_cases.yaml"))
    held = score_set(*load_set(DATA / "dialogue_heldout.yaml"))
    ms = sorted(dev.ms + held.ms)
    out.update(intent_accuracy=round(dev.intent_accuracy, 4), grounding_accuracy=round(dev.grounding_accuracy, 4),
               cases=dev.cases, interpret_ms_mean=round(statistics.fmean(ms), 3),
               interpret_ms_p95=round(ms[int(0.95 * (len(ms) - 1))], 3),
               heldout_intent_accuracy=round(held.intent_accuracy, 4),
               heldout_grounding_accuracy=round(held.grounding_accuracy, 4), heldout_cases=held.cases)
    if a.failures:
        show_failures("dev", dev)
    if not a.no_asr:
        from dialogue_asr import run_asr_bench
        out.update(run_asr_bench())
    for key in sorted(out):
        print(f"{key}: {out[key]}")
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=1, sort_keys=True))


if __name__ == "__main__":
    main()
