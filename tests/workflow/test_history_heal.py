"""Issue 22, item 4: a damaged history pointer or snapshot is named in one line, set aside (moved,
never deleted) and rebuilt from the folders; the report section never raises on it."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from report import history as RH  # noqa: E402

VALIDATION = ("claim_id,vehicle,role,kind,quantity,condition,unit,value,tolerance,reproduced,status,note,variant\n"
              "V1,vertigo,validation,quantitative,q,c,1,1.0,0.1,1.05,pass,,default\n")


def _snapshot(folder: Path, seq: int, sha: str = "ab" * 6):
    sid = f"{seq:04d}_{sha}"
    d = folder / sid
    d.mkdir(parents=True)
    for name, obj in (("config.json", {"x": seq}), ("summary.json", {}), ("artifacts.json", {}),
                      ("meta.json", {"id": sid, "sequence": seq, "config_sha256": sha * 5, "commit": "c"})):
        (d / name).write_text(json.dumps(obj))
    (d / "validation.csv").write_text(VALIDATION)
    return sid


@pytest.fixture
def hist(tmp_path):
    folder = tmp_path / "history"
    ids = [_snapshot(folder, 1), _snapshot(folder, 2)]
    (folder / "latest.json").write_text(json.dumps({"latest": ids[1], "previous": ids[0], "ids": ids}))
    return folder, ids


@pytest.mark.parametrize("text,expect", [
    ('{"latest": "0002_ab', "is not valid JSON"),
    ('["0002"]', "is not of the form"),
    ('{"latest": "0009_abababababab", "previous": null, "ids": []}', "whose folder is missing"),
])
def test_damaged_pointer_is_set_aside(hist, text, expect):
    folder, ids = hist
    (folder / "latest.json").write_text(text)
    notes = RH.heal(folder, folder / "latest.json")
    assert len(notes) == 1 and expect in notes[0] and "set aside" in notes[0]
    assert not (folder / "latest.json").exists()
    assert (folder / "damaged/latest.json").read_text() == text          # moved, never deleted
    assert RH.history_ids(folder) == ids


def test_section_survives_a_damaged_pointer(hist):
    folder, ids = hist
    (folder / "latest.json").write_text("{trunc")
    ctx = RH.context({"pointer": str(folder / "latest.json")})
    assert ctx["recorded"] and ctx["new_id"] == ids[1] and ctx["old_id"] == ids[0]
    assert "is not valid JSON" in ctx["note"] and "newest readable snapshots" in ctx["note"]


def test_truncated_meta_of_the_last_snapshot(hist):
    folder, ids = hist
    (folder / ids[1] / "meta.json").write_text('{"id": "00')
    ctx = RH.context({"pointer": str(folder / "latest.json")})          # the report: named, not raised
    assert ctx["recorded"] and ctx["new_id"] == ids[0] and ctx["first_run"]
    assert "note" in ctx
    notes = RH.heal(folder, folder / "latest.json")                      # the next snapshot job
    assert any(f"snapshot {ids[1]} set aside" in n for n in notes)
    assert (folder / "damaged" / ids[1] / "meta.json").is_file()
    assert RH.history_ids(folder) == [ids[0]]


def test_stray_temp_folder_of_a_killed_snapshot_is_removed(hist):
    folder, _ = hist
    tmp = folder / ".0003_abababababab.123.tmp"
    tmp.mkdir()
    (tmp / "config.json").write_text("{}")
    notes = RH.heal(folder)
    assert not tmp.exists() and "interrupted snapshot" in notes[0]


def test_healthy_history_untouched(hist):
    folder, _ = hist
    assert RH.heal(folder, folder / "latest.json") == []
    assert not (folder / "damaged").exists()


def test_set_aside_never_overwrites(tmp_path):
    a = tmp_path / "latest.json"
    for i in range(3):
        a.write_text(str(i))
        RH.set_aside(a, tmp_path)
    got = sorted(p.read_text() for p in (tmp_path / "damaged").iterdir())
    assert got == ["0", "1", "2"]


def test_band_changes_lists_moved_and_new_bands():
    import pandas as pd

    from vtolstudy.claims import history as H

    base = {"vehicle": "vertigo", "quantity": "q", "unit": "1", "value": 1.0, "variant": "default"}
    old = pd.DataFrame([{**base, "claim_id": "A", "q025": 0.9, "q975": 1.1},
                        {**base, "claim_id": "B", "q025": 0.5, "q975": 0.6},
                        {**base, "claim_id": "C", "q025": float("nan"), "q975": float("nan")}])
    new = pd.DataFrame([{**base, "claim_id": "A", "q025": 0.9, "q975": 1.1},
                        {**base, "claim_id": "B", "q025": 0.4, "q975": 0.6},
                        {**base, "claim_id": "C", "q025": 0.1, "q975": 0.2}])
    b = H.band_changes(old, new)
    assert b["claim_id"].tolist() == ["B", "C"]
    assert b.iloc[0]["old_q025"] == 0.5 and b.iloc[0]["new_q025"] == 0.4
    assert H.band_changes(old.drop(columns=["q025", "q975"]), new.drop(columns=["q025", "q975"])).empty
