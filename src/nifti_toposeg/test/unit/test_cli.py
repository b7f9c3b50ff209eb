"""segment_map command line round trip."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

from nifti_toposeg import segment
from nifti_toposeg.mapimage import grey_to_grid, load_label_image
from nifti_toposeg.synthetic import two_rooms

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "segment_map"


def write_map(path):
    grid = two_rooms()
    # Image rows go top-down: flip, and make the top half of the right room unknown grey.
    img = np.where(grid == 0, 255, 0).astype(np.uint8)[::-1].copy()
    img[:5, :] = 175
    Image.fromarray(img).save(path)
    return img


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=60)


def test_round_trip(tmp_path):
    img = write_map(tmp_path / "map.png")
    out = run(tmp_path / "map.png", "--resolution", "0.05", "--out", tmp_path / "labels.png", "--graph", tmp_path / "g.json")
    assert out.returncode == 0, out.stderr
    labels = load_label_image(str(tmp_path / "labels.png"))
    assert labels.shape == img.shape
    assert not labels[img != 255].any() and (labels[img == 255] > 0).all()
    # Same orientation as the input: equal to the core's labels flipped back to image order.
    core = segment(grey_to_grid(img), 0.05)
    assert np.array_equal(labels, core.labels[::-1])
    graph = json.loads((tmp_path / "g.json").read_text())
    assert len(graph["nodes"]) == 2 and len(graph["edges"]) == 1
    fixed = run(tmp_path / "map.png", "--resolution", "0.05", "--out", tmp_path / "l2.png", "--graph", tmp_path / "g2.json", "--k", "3")
    assert fixed.returncode == 0 and len(json.loads((tmp_path / "g2.json").read_text())["nodes"]) == 3


def test_errors(tmp_path):
    missing = run(tmp_path / "nope.png", "--resolution", "0.05", "--out", tmp_path / "l.png", "--graph", tmp_path / "g.json")
    assert missing.returncode != 0 and "not found" in missing.stderr
    (tmp_path / "bad.png").write_bytes(b"not a png")
    broken = run(tmp_path / "bad.png", "--resolution", "0.05", "--out", tmp_path / "l.png", "--graph", tmp_path / "g.json")
    assert broken.returncode != 0 and "cannot read" in broken.stderr
    write_map(tmp_path / "map.png")
    bad_res = run(tmp_path / "map.png", "--resolution", "nan", "--out", tmp_path / "l.png", "--graph", tmp_path / "g.json")
    assert bad_res.returncode != 0 and "resolution" in bad_res.stderr
    both = run(tmp_path / "map.png", "--resolution", "0.05", "--out", tmp_path / "l.png", "--graph", tmp_path / "g.json", "--k", "2", "--auto-k")
    assert both.returncode != 0
