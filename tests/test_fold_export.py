"""FOLD export: the crease pattern as key frame, one folded form per animation frame, read back
by hand and by the npm packages `fold` and `rabbit-ear` at the versions of tests/npm's lockfile
(skipped without node, npm or a network that reaches the npm registry; any other install failure
fails)."""

import json
import os
import re
import shutil
import subprocess
import textwrap
from pathlib import Path

import numpy as np
import pytest

from origami_repl import fold_export
from origami_repl.document import Document, Settings
from origami_repl.errors import OrigamiError, WriteError
from origami_repl.fold_export import fold_document, write_fold
from origami_repl.paper.compound import CompoundSpec, Drive, compound_fold
from origami_repl.paper.folds import FoldSpec, basic_fold, turn_over
from origami_repl.paper.layers import overlapping_pairs
from origami_repl.paper.points import faces_holding, point_cross, point_mid
from origami_repl.paper.sheet import Sheet
from origami_repl.paper.split import split_faces
from origami_repl.timeline import frame_refs, positions_at

# Keys the FOLD spec defines that this exporter writes; anything else must be namespaced.
SPEC_KEYS = {
    "file_spec", "file_creator", "file_classes", "file_frames",
    "frame_title", "frame_classes", "frame_attributes", "frame_parent", "frame_inherit",
    "vertices_coords", "edges_vertices", "edges_assignment", "edges_foldAngle",
    "faces_vertices", "faceOrders",
}


def add(doc, step):
    return doc.with_(sheet=step.end, steps=doc.steps + (step,))


def fold(doc, spec, frames=9, text=None):
    return add(doc, basic_fold(doc.sheet, doc.points, spec, frames, text or f"{spec.kind} {spec.a} {spec.b}"))


def diag_ac(sense="valley", unfold=False, frames=9):
    return fold(Document.new(), FoldSpec("diag", "A", "C", sense=sense, unfold=unfold), frames)


def two_folds():
    """diag A C, then diag B D folding both layers of the triangle: face 3 (C D M) never moves."""
    return fold(diag_ac(), FoldSpec("diag", "B", "D"))


def squash_session():
    """The Figs. 6-8 session: three fold-and-unfolds, a fold in half, the solved squash, a flip."""
    doc = Document.new(corners=("A", "I", "G", "E"))
    p, s = dict(doc.points), doc.sheet
    for n, (a, b) in dict(F="AI", B="IG", H="GE", D="EA").items():
        p[n] = point_mid(s, p, n, a, b)
    p["C"] = point_cross(s, p, "C", "A", "G", "I", "E")
    doc = doc.with_(points=p)
    for spec in (
        FoldSpec("parallel", "H", "F", unfold=True),
        FoldSpec("diag", "A", "G", unfold=True),
        FoldSpec("diag", "E", "I", unfold=True),
        FoldSpec("parallel", "B", "D", move="E"),
    ):
        doc = fold(doc, spec, 5)
    squash = CompoundSpec((Drive(("B",), FoldSpec("diag", "B", "F")),), ("G",), ("A",))
    doc = add(doc, compound_fold(doc.sheet, doc.points, squash, 9, "compound B by diag B F solve G onto A"))
    return add(doc, turn_over(doc.sheet, 5))


def parallel_then_flap():
    """A parallel fold, a turn-over, then a flap fold of the top layer: splits made after
    earlier steps. (Valley: a mountain fold would turn that flap down through the layer under it.)"""
    doc = Document.new()
    p = dict(doc.points)
    p["E"] = point_mid(doc.sheet, p, "E", "A", "B")
    p["F"] = point_mid(doc.sheet, p, "F", "D", "C")
    doc = fold(doc.with_(points=p), FoldSpec("parallel", "E", "F"), 5)
    doc = add(doc, turn_over(doc.sheet, 5))
    return fold(doc, FoldSpec("diag", "C", "F", flap=True), 7)


def edge_index(data, i, j):
    return next(k for k, e in enumerate(data["edges_vertices"]) if set(e) == {i, j})


def coords(frame):
    return np.array(frame["vertices_coords"])


# ---- the key frame ----------------------------------------------------------------------------


def test_key_frame_is_the_flat_crease_pattern_with_bd_a_valley_folded_to_180():
    doc = diag_ac()
    data = fold_document(doc)
    assert data["file_spec"] == 1.1 and data["file_creator"] == "origami-repl"
    assert data["file_classes"] == ["animation"]
    assert data["frame_classes"] == ["creasePattern"]
    assert "frame_title" in data
    assert sorted(data["edges_assignment"]) == ["B", "B", "B", "B", "V"]
    bd = edge_index(data, 1, 3)  # B and D
    assert data["edges_assignment"][bd] == "V"
    # The key frame's angles are the final state's (what Origami Simulator folds toward).
    assert data["edges_foldAngle"][bd] == 180.0
    assert [a for k, a in enumerate(data["edges_foldAngle"]) if k != bd] == [0.0] * 4
    assert np.array_equal(np.array(data["vertices_coords"]), doc.sheet.paper)  # 2-D, flat
    assert data["faces_vertices"] == [list(c) for c in doc.sheet.faces]


def split_after_diag_ac():
    """diag A C, then every layer split along x = 100 but not folded: splits the paper never felt."""
    doc = diag_ac()
    cut = split_faces(doc.sheet, np.array([100.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    return doc.with_(sheet=cut.sheet)


def test_key_frame_marks_splits_flat_and_keeps_an_unfolded_crease_with_angle_0():
    doc = split_after_diag_ac()
    final = doc.sheet
    assert final.vertex_count > doc.steps[-1].end.vertex_count  # the final mesh is finer
    data = fold_document(doc)
    kinds = dict(zip(map(tuple, data["edges_vertices"]), data["edges_assignment"]))
    for (a, b), kind in kinds.items():
        key = (min(a, b), max(a, b))
        if len(final.edge_faces[key]) == 1:
            assert kind == "B"
        elif key in final.creases:
            assert kind == final.creases[key] == "V"  # the halves of BD
        else:
            assert kind == "F"  # a split through a layer that was never folded
    assert sorted(set(kinds.values())) == ["B", "F", "V"]
    for kind, angle in zip(data["edges_assignment"], data["edges_foldAngle"]):
        assert angle == {"V": 180.0, "F": 0.0, "B": 0.0}[kind]

    undone = fold_document(diag_ac(unfold=True))
    bd = edge_index(undone, 1, 3)
    assert undone["edges_assignment"][bd] == "V" and undone["edges_foldAngle"][bd] == 0.0


# ---- the frames -------------------------------------------------------------------------------


@pytest.mark.parametrize("make", [diag_ac, two_folds, squash_session, parallel_then_flap, split_after_diag_ac])
def test_one_frame_per_image_numbered_as_the_timeline_does(make):
    doc = make()
    data = fold_document(doc)
    frames = data["file_frames"]
    assert len(frames) == doc.frame_count
    for frame, ref in zip(frames, frame_refs(doc)):
        assert frame["frame_parent"] == 0 and frame["frame_inherit"] is True
        assert frame["frame_classes"] == ["foldedForm"]
        assert (frame["origami_repl:step"], frame["origami_repl:frame"]) == (ref.step + 1, ref.j)
        assert frame["origami_repl:command"] == doc.steps[ref.step].text
        # The vertices the frame's own mesh has are exactly where the timeline draws them.
        mesh, pos, _ = positions_at(doc, ref)
        assert np.allclose(coords(frame)[: mesh.vertex_count].T, pos, rtol=0, atol=1e-12)
        assert len(frame["edges_foldAngle"]) == len(data["edges_vertices"])


@pytest.mark.parametrize("make", [diag_ac, two_folds, squash_session, parallel_then_flap, split_after_diag_ac])
def test_every_frame_keeps_every_edge_length_of_the_flat_sheet(make):
    data = fold_document(make())
    e = np.array(data["edges_vertices"])
    flat = np.array(data["vertices_coords"])
    length = np.linalg.norm(flat[e[:, 0]] - flat[e[:, 1]], axis=1)
    for frame in data["file_frames"]:
        x = coords(frame)
        assert x.shape == (len(flat), 3)
        now = np.linalg.norm(x[e[:, 0]] - x[e[:, 1]], axis=1)
        assert np.max(np.abs(now - length) / length) <= 1e-9


@pytest.mark.parametrize("sense, sign", [("valley", 1.0), ("mountain", -1.0)])
def test_fold_angle_is_90_in_the_middle_frame_and_180_at_the_end_signed_by_sense(sense, sign):
    data = fold_document(diag_ac(sense))
    bd = edge_index(data, 1, 3)
    angles = [f["edges_foldAngle"][bd] for f in data["file_frames"]]
    assert np.allclose(angles, sign * np.linspace(0, 180, 9), rtol=0, atol=1e-9)
    assert angles[4] == pytest.approx(sign * 90.0, abs=1e-9)
    assert angles[-1] == sign * 180.0
    assert data["file_frames"][4]["edges_assignment"][bd] == ("V" if sign > 0 else "M")
    assert data["file_frames"][0]["edges_assignment"][bd] == "F"  # not folded yet


@pytest.mark.parametrize("make", [two_folds, squash_session, parallel_then_flap])
def test_frame_angles_agree_with_the_engine_and_never_jump_across_the_seam(make):
    doc = make()
    data = fold_document(doc)
    index = {tuple(sorted(e)): k for k, e in enumerate(data["edges_vertices"])}
    frames = data["file_frames"]
    for frame, ref in zip(frames, frame_refs(doc)):
        mesh, pos, _ = positions_at(doc, ref)
        for e, a in mesh.fold_angles(pos).items():
            if e in index and abs(abs(a) - 180.0) > 1e-6:  # at +-180 the engine's sign is rounding
                assert frame["edges_foldAngle"][index[e]] == pytest.approx(a, abs=1e-7)
    angles = np.array([f["edges_foldAngle"] for f in frames])
    assert np.all(np.abs(angles) <= 180.0)
    # A folded-flat crease keeps the sign it was folded with: frame to frame, no 360-degree flip.
    assert np.max(np.abs(np.diff(angles, axis=0))) < 180.0


def test_squash_creases_folded_flat_take_the_sign_they_were_folded_with():
    doc = squash_session()
    data = fold_document(doc)
    names = {"C": None, "H": None, "G": None}
    for n in names:
        uv = doc.points[n].uv
        names[n] = int(np.argmin(np.linalg.norm(doc.sheet.paper - uv, axis=1)))
    frames = data["file_frames"]
    for a, b, sign in (("C", "H", -1.0), ("C", "G", 1.0)):
        k = edge_index(data, names[a], names[b])
        first = next(n for n, f in enumerate(frames) if f["origami_repl:step"] == 5)
        squash = frames[first - 1 :]  # from the key the squash starts at (shared with step 4)
        track = np.array([f["edges_foldAngle"][k] for f in squash])
        assert track[0] == 0.0 and track[-1] == sign * 180.0  # the squash's end; the flip keeps it
        assert np.all(sign * track >= 0.0)
        assert data["edges_foldAngle"][k] == sign * 180.0


def test_fold_and_unfold_passes_through_180_with_its_own_sign():
    for sense, sign in (("valley", 1.0), ("mountain", -1.0)):
        data = fold_document(diag_ac(sense, unfold=True))
        bd = edge_index(data, 1, 3)
        angles = [f["edges_foldAngle"][bd] for f in data["file_frames"]]
        assert angles[4] == sign * 180.0  # layers tie mid-step; continuity decides
        assert angles[0] == angles[-1] == 0.0


# ---- stacking order ---------------------------------------------------------------------------


@pytest.mark.parametrize("sense", ["valley", "mountain"])
def test_face_orders_at_the_end_of_diag_a_c_name_the_flap_and_read_along_gs_normal(sense):
    doc = diag_ac(sense)
    data = fold_document(doc)
    frames = data["file_frames"]
    assert all("faceOrders" not in f for f in frames[:-1])  # nothing lies on anything mid-fold
    (f, g, s), = frames[-1]["faceOrders"]
    end = doc.sheet
    assert {f, g} == {0, 1}
    flap = next(k for k, c in enumerate(end.faces) if 0 in c)  # the face holding A
    world = end.layer * end.face_normals[:, 2]  # larger is nearer the viewer
    f_above = world[f] > world[g]
    assert f_above == ((f == flap) == (sense == "valley"))  # valley: the flap lies on top
    # FOLD: +1 when f lies on the side g's normal points to.
    assert s == (1 if f_above else -1) * int(np.sign(end.face_normals[g, 2]))
    # The engine's own pair, read along f's normal, differs by the faces' facing.
    (ef, eg, es), = overlapping_pairs(end)
    assert (ef, eg) == (f, g) and es == -s


@pytest.mark.parametrize("make", [two_folds, squash_session, parallel_then_flap, split_after_diag_ac])
def test_face_orders_at_every_step_end_are_the_engines_pairs_read_along_gs_normal(make):
    doc = make()
    final = doc.sheet
    frames = fold_document(doc)["file_frames"]
    ends = [n for n, ref in enumerate(frame_refs(doc)) if ref.j == doc.steps[ref.step].frames]
    for n, step in zip(ends, doc.steps):
        # The step's end layers on the final mesh: each final face takes the face it lies in.
        parent = [faces_holding(step.end, final.paper[list(c)].mean(axis=0))[0] for c in final.faces]
        placed = Sheet(final.size, final.paper, coords(frames[n]).T, final.faces, step.end.layer[parent], final.creases)
        normals = placed.face_normals
        expected = {(f, g): s * int(np.sign(normals[f] @ normals[g])) for f, g, s in overlapping_pairs(placed)}
        got = {(f, g): s for f, g, s in frames[n].get("faceOrders", [])}
        assert got == expected


def test_stacked_layers_keep_their_order_while_they_turn_together():
    doc = two_folds()
    data = fold_document(doc)
    frames = data["file_frames"]
    first_end = {(f, g): s for f, g, s in frames[8]["faceOrders"]}
    assert set(first_end) == {(0, 2), (1, 3)}  # after diag A C: each flap half on its half
    for frame in frames[9:16]:  # the triangle folds in half: both stacks stay stacked
        assert {(f, g): s for f, g, s in frame["faceOrders"]} == first_end
        assert "selfTouching" in frame["frame_attributes"]
    last = frames[16]["faceOrders"]
    assert len(last) == 6  # four layers on each other
    x = coords(frames[16])
    assert np.allclose(x[:, 2], 0.0, atol=1e-9)


def test_frames_computed_in_blocks_are_the_frames_computed_at_once(monkeypatch):
    doc = squash_session()
    whole = json.dumps(fold_document(doc))
    monkeypatch.setattr(fold_export, "_FRAME_BLOCK", 1)  # one frame per block
    assert json.dumps(fold_document(doc)) == whole


# ---- interpolation modes ----------------------------------------------------------------------


def test_interp_comes_from_the_settings_unless_given():
    doc = diag_ac()
    linear_doc = doc.with_(settings=Settings(interp="linear"))
    by_setting = fold_document(linear_doc)
    by_argument = fold_document(doc, "linear")
    assert by_setting["origami_repl:interp"] == by_argument["origami_repl:interp"] == "linear"
    assert json.dumps(by_setting["file_frames"]) == json.dumps(by_argument["file_frames"])
    step = doc.steps[0]
    expected = step.all_frames("linear")
    for frame, pos in zip(by_argument["file_frames"], expected):
        assert np.allclose(coords(frame).T, pos, atol=1e-12)
    # Linear interpolation squashes the flap through a segment mid-step; still no NaN anywhere.
    json.dumps(by_argument, allow_nan=False)
    with pytest.raises(OrigamiError, match="unknown interpolation"):
        fold_document(doc, "cubic")


def test_a_document_without_steps_is_one_flat_frame():
    doc = Document.new()
    data = fold_document(doc)
    assert data["edges_assignment"] == ["B"] * 4
    (frame,) = data["file_frames"]
    assert doc.frame_count == 1
    assert np.allclose(coords(frame), np.hstack([doc.sheet.paper, np.zeros((4, 1))]))
    assert "2D" in frame["frame_attributes"]


# ---- the file ---------------------------------------------------------------------------------


def _keys(obj):
    yield from (k for k in obj if k != "file_frames")
    for frame in obj.get("file_frames", []):
        yield from frame


def test_json_round_trip_and_every_custom_key_has_a_colon():
    for doc in (diag_ac(), squash_session()):
        data = fold_document(doc)
        text = json.dumps(data, allow_nan=False)
        assert json.loads(text) == data
        for key in _keys(data):
            assert key in SPEC_KEYS or ":" in key, key
        assert any(k.startswith("origami_repl:") for k in data)
        assert all(f["frame_classes"] == ["foldedForm"] for f in data["file_frames"])


def test_write_fold_writes_the_document_and_refuses_to_overwrite(tmp_path):
    doc = two_folds()
    target = tmp_path / "model.fold"
    assert write_fold(doc, target) == target
    assert json.loads(target.read_text(encoding="utf-8")) == json.loads(json.dumps(fold_document(doc)))
    before = target.read_bytes()
    with pytest.raises(OrigamiError, match="model.fold"):
        write_fold(diag_ac(), target)
    assert target.read_bytes() == before
    write_fold(diag_ac(), target, overwrite=True)
    assert len(json.loads(target.read_text())["file_frames"]) == 9
    assert os.listdir(tmp_path) == ["model.fold"]


@pytest.mark.parametrize("exc", [KeyboardInterrupt, OSError])
def test_interrupted_write_leaves_no_temporary_file_and_the_old_file_unchanged(tmp_path, monkeypatch, exc):
    def boom(*args, **kwargs):
        raise exc("interrupted")

    monkeypatch.setattr(fold_export.json, "dump", boom)
    # A disk's failure is said of the file asked for (WriteError); Ctrl-C stays itself.
    expected = WriteError if exc is OSError else exc
    with pytest.raises(expected):
        write_fold(diag_ac(), tmp_path / "new.fold")
    assert os.listdir(tmp_path) == []
    old = tmp_path / "old.fold"
    old.write_text("{}")
    with pytest.raises(expected):
        write_fold(diag_ac(), old, overwrite=True)
    assert os.listdir(tmp_path) == ["old.fold"] and old.read_text() == "{}"


# ---- read back by the npm packages `fold` and `rabbit-ear` --------------------------------------

NODE_CHECK = textwrap.dedent(
    r"""
    // Loads a FOLD file with the `fold` and `rabbit-ear` packages and checks it; prints OK.
    const fs = require("fs");
    const FOLD = require("fold");
    const ear = require("rabbit-ear");
    const [file, rootArg] = process.argv.slice(2);
    const root = parseInt(rootArg, 10);  // a face that never moves in the animation
    const data = JSON.parse(fs.readFileSync(file, "utf8"));
    const fail = (msg) => { console.log("FAIL " + msg); process.exit(1); };
    const key = {};
    for (const k of Object.keys(data)) if (!k.startsWith("file_")) key[k] = data[k];
    // frame_inherit: a frame is its parent's properties overridden by its own.
    const frameOf = (fr) => Object.assign(JSON.parse(JSON.stringify(key)), fr);
    const maxDiff = (a, b) => Math.max(...a.map((p, i) => Math.max(...p.map((v, k) => Math.abs(v - (b[i][k] || 0))))));
    const frames = data.file_frames;
    const last = frames[frames.length - 1];

    // fold: faces and edges agree (throws on a face side that is not an edge) ...
    const cp = JSON.parse(JSON.stringify(key));
    cp.faces_edges = [];
    FOLD.convert.edges_vertices_to_edges_faces_edges(cp);
    if (cp.faces_edges.length !== key.faces_vertices.length) fail("faces_edges");
    cp.edges_faces.forEach((fs2, e) => {
      const n = fs2.filter((f) => f !== null).length;
      if (n !== (key.edges_assignment[e] === "B" ? 1 : 2)) fail("edges_faces of edge " + e);
    });
    if (FOLD.filter.numFaces(cp) !== key.faces_vertices.length) fail("numFaces");
    // ... and its flat folder, reflecting across every crease, lands where the last frame is.
    const flatError = FOLD.convert.flatFoldedGeometry(cp, root);
    if (flatError > 1e-9) fail("flatFoldedGeometry error " + flatError);
    if (maxDiff(cp.vertices_flatFoldCoords, last.vertices_coords) > 1e-9) fail("flat fold differs");

    // Every frame: edge lengths, and fold angles recomputed with fold's geometry from the
    // frame's coordinates (left face's normal pointing at the right face = valley, positive).
    const G = FOLD.geom;
    for (const [n, fr] of frames.entries()) {
      const f = frameOf(fr);
      f.faces_edges = [];
      FOLD.convert.edges_vertices_to_edges_faces_edges(f);
      const X = f.vertices_coords;
      f.edges_vertices.forEach(([u, v], e) => {
        const flat = G.dist(key.vertices_coords[u], key.vertices_coords[v]);
        if (Math.abs(G.dist(X[u], X[v]) - flat) > 1e-9 * flat) fail("length frame " + n);
        const [L, R] = f.edges_faces[e];
        if (L === null || R === null) return;
        const pts = (face) => f.faces_vertices[face].map((i) => X[i]);
        const nL = G.polygonNormal(pts(L)), nR = G.polygonNormal(pts(R));
        const mag = Math.atan2(G.mag(G.cross(nL, nR)), G.dot(nL, nR)) * 180 / Math.PI;
        const side = G.dot(nL, G.sub(G.centroid(pts(R)), X[u]));
        const ours = fr.edges_foldAngle[e];
        if (Math.abs(Math.abs(ours) - mag) > 1e-6) fail(`angle size frame ${n} edge ${e}: ${ours} vs ${mag}`);
        if (mag > 1e-6 && 180 - mag > 1e-6 && Math.sign(side) !== Math.sign(ours)) fail(`angle sign frame ${n} edge ${e}`);
      });
    }

    // rabbit-ear: fold the crease pattern by each frame's edges_foldAngle; it must land on that
    // frame's coordinates (the key frame's own angles give the last frame).
    const byKey = ear.graph(JSON.parse(JSON.stringify(key))).folded(root);
    if (maxDiff(byKey.vertices_coords, last.vertices_coords) > 1e-6) fail("rabbit-ear key frame fold");
    for (const [n, fr] of frames.entries()) {
      const g = ear.graph(Object.assign(JSON.parse(JSON.stringify(key)), { edges_foldAngle: fr.edges_foldAngle }));
      if (maxDiff(g.folded(root).vertices_coords, fr.vertices_coords) > 1e-6) fail("rabbit-ear fold frame " + n);
    }
    // rabbit-ear's layer solver on the flat-folded pattern. This release reports each pair
    // along the solver's stacking axis; FOLD reads it along g's normal, so convert by g's
    // winding as rabbit-ear's later solverSolutionToFaceOrders does.
    const folded = ear.graph(JSON.parse(JSON.stringify(key))).flatFolded(root);
    const winding = ear.graph.makeFacesWinding(folded);
    const solution = ear.layer.solver(folded);
    if (!solution) fail("no layer solution");
    const norm = ([f, g, s]) => {
      const same = winding[f] === winding[g];
      return f < g ? `${f} ${g} ${s}` : `${g} ${f} ${same ? -s : s}`;
    };
    const solved = solution.faceOrders().map(([f, g, s]) => norm([f, g, winding[g] ? s : -s])).sort();
    const exported = (last.faceOrders || []).map(norm).sort();
    if (JSON.stringify(solved) !== JSON.stringify(exported)) fail(`faceOrders ${solved} vs ${exported}`);
    console.log(JSON.stringify({ frames: frames.length, orders: exported.length, flatError }));
    console.log("OK");
    """
)


NPM = Path(__file__).resolve().parent / "npm"  # package.json and package-lock.json: exact versions
# npm's codes for a registry it cannot reach (DNS, refused, reset, timed out, no route).
NETWORK_CODES = {"ENOTFOUND", "EAI_AGAIN", "ECONNREFUSED", "ECONNRESET", "ETIMEDOUT", "ESOCKETTIMEDOUT",
                 "ENETUNREACH", "ENETDOWN", "EHOSTUNREACH", "EHOSTDOWN"}


def npm_failure(stderr: str) -> str | None:
    """The network error code npm reports in `stderr`, or None if it failed for another reason."""
    codes = set(re.findall(r"^npm (?:error|ERR!) (?:code|errno) (E[A-Z_]+)", stderr, re.M))
    codes |= set(re.findall(r"reason: (?:getaddrinfo |connect |read |)(E[A-Z_]+)", stderr))
    found = sorted(codes & NETWORK_CODES)
    return found[0] if found else None


def install_npm_packages(npm: str, where: Path) -> None:
    """`npm ci` of tests/npm's lockfile into `where`; skips when the registry cannot be reached,
    fails for anything else (a bad lockfile, a package gone from the registry, ...)."""
    for name in ("package.json", "package-lock.json"):
        shutil.copy(NPM / name, where / name)
    command = [npm, "ci", "--no-audit", "--no-fund", "--prefer-offline", "--fetch-retries=1",
               "--fetch-timeout=30000"]
    try:
        done = subprocess.run(command, cwd=where, capture_output=True, text=True, timeout=600)
    except subprocess.TimeoutExpired:
        pytest.fail("npm ci of tests/npm/package-lock.json took over 600 s, with npm's own fetch timeout at 30 s")
    if done.returncode != 0:
        code = npm_failure(done.stderr)
        if code is not None:
            pytest.skip(f"npm could not reach its registry ({code}) to install fold and rabbit-ear")
        pytest.fail(f"npm ci of tests/npm/package-lock.json failed:\n{done.stderr.strip()[:1500]}")


@pytest.fixture(scope="session")
def npm_modules(tmp_path_factory):
    """A folder with `fold` and `rabbit-ear` installed at tests/npm's versions (once per test
    session), or a skip that says what is missing."""
    node, npm = shutil.which("node"), shutil.which("npm")
    if not node or not npm:
        missing = " and ".join(n for n, p in (("node", node), ("npm", npm)) if not p)
        pytest.skip(f"{missing} not found: needed to read the file back with the fold and rabbit-ear packages")
    where = tmp_path_factory.mktemp("npm")
    install_npm_packages(npm, where)
    script = where / "check.js"
    script.write_text(NODE_CHECK, encoding="utf-8")
    return node, where, script


def test_the_npm_packages_are_pinned_exactly():
    """Each package the check reads FOLD files with is at one version, the lockfile's."""
    wanted = json.loads((NPM / "package.json").read_text(encoding="utf-8"))["dependencies"]
    locked = json.loads((NPM / "package-lock.json").read_text(encoding="utf-8"))["packages"]
    assert set(wanted) == {"fold", "rabbit-ear"}
    for name, version in wanted.items():
        assert re.fullmatch(r"\d+\.\d+\.\d+", version), (name, version)
        assert locked[f"node_modules/{name}"]["version"] == version
    assert all(p.get("integrity", "").startswith("sha512-") for k, p in locked.items() if k)


@pytest.mark.parametrize("stderr, code", [
    ("npm error code ECONNREFUSED\nnpm error syscall connect\n", "ECONNREFUSED"),
    ("npm ERR! code ENOTFOUND\nnpm ERR! errno ENOTFOUND\n", "ENOTFOUND"),
    ("npm error code EAI_AGAIN\n", "EAI_AGAIN"),
    ("npm error network request to https://the-registry.invalid/fold failed, reason: connect ETIMEDOUT 1.2.3.4:443", "ETIMEDOUT"),
    ("npm error code E404\nnpm error 404 Not Found - GET https://the-registry.invalid/fold - Not found\n", None),
    ("npm error code EUSAGE\nnpm error `npm ci` can only install with an existing package-lock.json\n", None),
    ("npm error code EINTEGRITY\n", None),
])
def test_only_an_unreachable_registry_skips_the_npm_check(stderr, code):
    assert npm_failure(stderr) == code


@pytest.mark.parametrize("make, root", [(diag_ac, 1), (two_folds, 3)])
def test_fold_and_rabbit_ear_load_the_file_and_fold_it_the_same_way(npm_modules, tmp_path, make, root):
    node, where, script = npm_modules
    doc = make()
    # The root face must stay put in every frame for the libraries' folds to line up with ours.
    flat = np.hstack([doc.sheet.paper, np.zeros((doc.sheet.vertex_count, 1))])
    ids = list(doc.sheet.faces[root])
    data = fold_document(doc)
    assert all(np.allclose(coords(f)[ids], flat[ids], atol=1e-9) for f in data["file_frames"])
    path = write_fold(doc, tmp_path / "model.fold")
    done = subprocess.run([node, str(script), str(path), str(root)], cwd=where, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and done.stdout.strip().endswith("OK"), done.stdout + done.stderr


def test_fold_and_unfold_mid_step_has_face_orders():
    """Mid-way through `diag A C unfold` the flap lies on the sheet: the frame says which is on top."""
    from origami_repl import Origami
    from origami_repl.fold_export import fold_document

    o = Origami().run("diag A C unfold")
    data = fold_document(o.document)
    frames = data["file_frames"]
    mid = frames[len(frames) // 2]
    assert mid.get("faceOrders"), "the folded middle frame should order the flap and the sheet"
    (f, g, s), = mid["faceOrders"]
    # The flap lies on the front of the sheet, and the sheet on the (turned) front of the flap.
    assert {f, g} == {0, 1} and s == 1
