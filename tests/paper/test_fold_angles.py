"""Fold angles of every edge at once (Sheet.fold_angles) are signed_fold_angle edge by edge, the
FOLD format's signed angle (valley positive), to the last bit: the named folds and collapses
read them to decide what turns and by how much, so a rounding difference would move frames."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.language.interpreter import Interpreter
from origami_repl.paper.sheet import signed_fold_angle

ROOT = Path(__file__).resolve().parents[2]
SESSIONS = sorted((ROOT / "sessions").glob("*.ori"))


def one_by_one(sheet, pos):
    return {e: signed_fold_angle(pos, sheet.faces[fs[0]], sheet.faces[fs[1]], e)
            for e, fs in sheet.edge_faces.items() if len(fs) == 2}


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_all_edges_at_once_equal_each_edge_alone(session):
    doc = Interpreter(base_dir=session.parent).load_file(session)
    for step in doc.steps:
        frames = step.all_frames()
        for sheet, pos in ((step.start, step.start.positions), (step.end, step.end.positions),
                           (step.start, frames[len(frames) // 2])):
            want = one_by_one(sheet, pos)
            got = sheet.fold_angles(None if pos is sheet.positions else pos)
            assert got.keys() == want.keys()
            assert all(got[e] == want[e] for e in want), step.text


def test_a_half_fold_reads_90_degrees_and_the_flat_fold_its_sense_from_the_layers():
    """Fig. 5's diagonal fold: at 90 degrees the crease reads +90 (valley); folded flat it reads
    +-180 by rounding, and settled_fold_angles gives +180 (the valley the layers show).
    The dicts handed out are the caller's own: changing one leaves the sheet's angles alone."""
    o = Origami().run("diag A C 90")
    sheet = o.document.sheet
    (e,) = [e for e, fs in sheet.edge_faces.items() if len(fs) == 2]
    assert sheet.fold_angles()[e] == pytest.approx(90.0, abs=1e-9)
    flat = Origami().run("diag A C").document.sheet
    (e,) = [e for e, fs in flat.edge_faces.items() if len(fs) == 2]
    assert abs(flat.fold_angles()[e]) == pytest.approx(180.0, abs=1e-9)
    settled = flat.settled_fold_angles()
    assert settled[e] == 180.0
    settled[e] = 0.0
    angles = flat.fold_angles()
    angles[e] = 0.0
    assert flat.settled_fold_angles()[e] == 180.0 and abs(flat.fold_angles()[e]) > 179.0
    assert flat.edge_kind(e) == "V"


@pytest.mark.parametrize("session", ["bird_base.ori", "crane.ori", "rabbit_ear.ori"])
def test_sheets_sharing_a_faces_tuple_share_its_edges_and_no_other_sheets_do(session):
    # A sheet's edge_faces, cycles and fold-angle plan come from a cache keyed by its faces tuple
    # (sheet._of_faces): every state of a session must read exactly what its own faces give.
    from origami_repl.paper import sheet as sheet_mod

    doc = Interpreter(base_dir=ROOT / "sessions").load_file(ROOT / "sessions" / session)
    for step in doc.steps:
        for sheet in (step.start, step.end):
            want: dict = {}
            for f, cyc in enumerate(sheet.faces):
                for a, b in zip(cyc, cyc[1:] + cyc[:1]):
                    want.setdefault((min(a, b), max(a, b)), []).append(f)
            assert sheet.edge_faces == {e: tuple(fs) for e, fs in want.items()}, step.text
            for got, ref in zip(sheet.cycles, sheet_mod.face_cycles(sheet.faces)):
                np.testing.assert_array_equal(got, ref)
    # Equal faces in a different tuple get their own entry; the same tuple, the same one.
    faces = ((0, 1, 2), (0, 2, 3))
    copy = tuple(tuple(c) for c in [list(c) for c in faces])
    assert copy == faces and copy is not faces
    assert sheet_mod._of_faces(faces) is sheet_mod._of_faces(faces)
    assert sheet_mod._of_faces(copy) is not sheet_mod._of_faces(faces)
