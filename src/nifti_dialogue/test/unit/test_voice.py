"""The voice with the real espeak-ng and sox: loudness, fixed gain, text as data, the utterance archive."""
import json
import re
import shutil
import subprocess
import wave

import pytest

from nifti_dialogue.voice import (MAX_TEXT_CHARS, AudioArchive, check_settings, clean_text, play, slug,
                                  sound_card_available, synthesize, utterance_name, wav_peak_dbfs)

SENTENCE = "I found a red car in region 4, two metres east of the container."


def test_tools_are_installed():
    """espeak-ng and sox are exec_depends (tools/debian-packages.txt): the voice is nothing without them."""
    assert shutil.which("espeak-ng") and shutil.which("sox")


def sox_stats(path):
    """`sox FILE -n stats` as {name: value} (e.g. "Pk lev dB", "Flat factor", "Length s")."""
    out = subprocess.run(["sox", str(path), "-n", "stats"], stderr=subprocess.PIPE, stdout=subprocess.PIPE,
                         check=True).stderr.decode()
    stats = {}
    for line in out.splitlines():
        m = re.match(r"^(\S.*?)\s{2,}(-?[\d.]+|-?inf)\s*$", line)
        if m:
            stats[m.group(1)] = float(m.group(2))
    return stats


def raw_espeak(text, path, amplitude):
    subprocess.run(["espeak-ng", "-v", "en-us", "-s", "160", "-a", str(amplitude), "-w", str(path), text], check=True)
    return path


def test_default_is_loud_within_one_db_of_full_scale(tmp_path):
    path, peak, duration = synthesize(SENTENCE, tmp_path / "loud.wav")
    stats = sox_stats(path)
    assert -1.0 <= stats["Pk lev dB"] <= 0.0
    assert peak == pytest.approx(stats["Pk lev dB"], abs=0.02) == pytest.approx(-0.5, abs=0.02)
    assert stats["Flat factor"] == 0.0  # no clipped runs
    assert duration == pytest.approx(stats["Length s"], abs=0.01)
    assert duration > 2.0  # the whole sentence was spoken


def test_quiet_espeak_is_normalized_up(tmp_path):
    raw = raw_espeak(SENTENCE, tmp_path / "raw.wav", amplitude=40)
    assert sox_stats(raw)["Pk lev dB"] < -6.0
    path, _, _ = synthesize(SENTENCE, tmp_path / "up.wav", amplitude=40)
    assert -1.0 <= sox_stats(path)["Pk lev dB"] <= 0.0


def test_fixed_gain_is_applied_and_lower(tmp_path):
    raw = raw_espeak(SENTENCE, tmp_path / "raw.wav", amplitude=100)
    raw_peak = sox_stats(raw)["Pk lev dB"]
    path, peak, _ = synthesize(SENTENCE, tmp_path / "gain.wav", amplitude=100, gain_db=-12.0)
    measured = sox_stats(path)["Pk lev dB"]
    assert measured == pytest.approx(raw_peak - 12.0, abs=0.05)
    assert measured < -10.0 and peak == pytest.approx(measured, abs=0.02)


def test_fixed_gain_does_not_clip(tmp_path):
    path, peak, _ = synthesize(SENTENCE, tmp_path / "hot.wav", amplitude=100, gain_db=30.0)
    stats = sox_stats(path)
    assert -0.1 <= stats["Pk lev dB"] <= 0.0
    assert stats["Flat factor"] == 0.0
    with wave.open(str(path)) as w:
        frames = w.readframes(w.getnframes())
    samples = memoryview(frames).cast("h")
    assert sum(1 for s in samples if abs(s) >= 32767) <= 4  # the peak itself, not a flattened wave


def test_peak_target_and_sample_rate(tmp_path):
    path, peak, _ = synthesize("Correction: the red car is in region 5.", tmp_path / "r.wav", peak_dbfs=-3.0,
                               sample_rate=16000)
    with wave.open(str(path)) as w:
        assert w.getframerate() == 16000
    assert sox_stats(path)["Pk lev dB"] == pytest.approx(-3.0, abs=0.05)
    assert sox_stats(path)["Flat factor"] == 0.0


def test_wav_peak_matches_sox(tmp_path):
    raw = raw_espeak("Done.", tmp_path / "raw.wav", amplitude=70)
    assert wav_peak_dbfs(raw) == pytest.approx(sox_stats(raw)["Pk lev dB"], abs=0.02)


def test_text_starting_with_dashes_is_spoken_not_an_option(tmp_path):
    evil = tmp_path / "evil.wav"
    for text in (f"-w {evil} hello there", "--help", "-v de hallo", "--version please"):
        path, peak, duration = synthesize(text, tmp_path / "dash.wav")
        assert duration > 0.4, text  # speech, not espeak-ng's help or version text (which writes no WAV)
        assert -1.0 <= peak <= 0.0
    assert not evil.exists()


def test_control_characters_are_data(tmp_path):
    nasty = "hello\x00 world\x1b[31m\x07\r\nsecond\u202e line\x7f"
    assert clean_text(nasty) == "hello world [31m second line"
    _, _, with_controls = synthesize(nasty, tmp_path / "c.wav")
    _, _, plain = synthesize("hello world [31m second line", tmp_path / "p.wav")
    assert with_controls == pytest.approx(plain, abs=0.05)


@pytest.mark.parametrize("text", ["", "   ", "\x00\x01\x02", "...", "\n\t"])
def test_nothing_to_say_is_refused_without_a_file(tmp_path, text):
    with pytest.raises(ValueError):
        synthesize(text, tmp_path / "empty.wav")
    assert list(tmp_path.iterdir()) == []


def test_long_text_is_capped():
    long = " ".join(["word"] * 1000)
    capped = clean_text(long)
    assert len(capped) <= MAX_TEXT_CHARS and capped.endswith("word")


@pytest.mark.parametrize("settings", [dict(voice="-w /tmp/x"), dict(voice="en us"), dict(speed=5),
                                      dict(amplitude=500), dict(peak_dbfs=3.0), dict(gain_db=float("inf")),
                                      dict(sample_rate=100)])
def test_bad_settings_are_refused(settings):
    with pytest.raises(ValueError):
        check_settings(**settings)


def test_other_voice(tmp_path):
    _, peak, duration = synthesize("The container is in region 2.", tmp_path / "gb.wav", voice="en-gb", speed=200)
    assert duration > 0.5 and -1.0 <= peak <= 0.0


def test_play_without_a_sound_card_returns_false(tmp_path):
    if sound_card_available():
        pytest.skip("this machine has a sound card")
    path, _, _ = synthesize("Testing.", tmp_path / "t.wav")
    assert play(path) is False
    assert play(path, device="plughw:0,0") is False


def test_file_names():
    assert slug("I found a red car in region 4, two metres east") == "i-found-a-red-car"
    assert slug("Über: ça -- marche!") == "uber-ca-marche"
    assert slug("?!") == "empty"
    assert utterance_name(1234.5678, "report", "OK, I will go.") == "0000001234.568_report_ok-i-will-go.wav"
    assert utterance_name(5, "Clarification", "../../etc/passwd") == "0000000005.000_clarification_etc-passwd.wav"


def test_archive_writes_wavs_and_log(tmp_path):
    archive = AudioArchive(tmp_path / "voice", voice="en-us", speed=160, amplitude=200)
    first = archive.record("OK, I will go behind the red car.", "answer", 12.25)
    second = archive.record("OK, I will go behind the red car.", "answer", 12.25)  # same name: kept apart
    archive.record("-rf \x1b[2J everything", "error", 13.0)
    entries = [json.loads(line) for line in (tmp_path / "voice" / "utterances.jsonl").read_text().splitlines()]
    assert entries == archive.entries() and len(entries) == 3
    assert first["wav"] == "0000000012.250_answer_ok-i-will-go-behind.wav"
    assert second["wav"] == "0000000012.250_answer_ok-i-will-go-behind_2.wav"
    assert entries[2]["text"] == "-rf [2J everything" and entries[2]["kind"] == "error"
    for entry in entries:
        assert set(entry) >= {"wav", "text", "kind", "stamp", "peak_dbfs"}
        wav = tmp_path / "voice" / entry["wav"]
        assert -1.0 <= sox_stats(wav)["Pk lev dB"] <= 0.0
        assert entry["peak_dbfs"] == pytest.approx(sox_stats(wav)["Pk lev dB"], abs=0.02)
    with pytest.raises(ValueError):
        archive.record("", "report", 14.0)
    assert len(archive.entries()) == 3
